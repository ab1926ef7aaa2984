#pragma once
// The labelled ticks of a 3D view's axis: a few round values (1, 2, 2.5 or 5 × 10ⁿ apart) that
// enclose a range, written with their unit.

#include <string>
#include <string_view>
#include <vector>

namespace imutrace::ui {

struct AxisTicks {
  double first = 0, step = 1;
  int count = 2;     ///< two to four
  int decimals = 0;  ///< as many as the step needs
  [[nodiscard]] double last() const { return first + (count - 1) * step; }
};

/// Two to four ticks (VTK spaces custom labels evenly only when they are fewer than its own
/// ticks, of which there are at least five), the first and last enclosing [low, high] as closely
/// as such steps can, within 5 % of the span (a landing 6 mm above the pipe's axis does not add
/// half a metre of axis).
[[nodiscard]] AxisTicks axisTicks(double low, double high);

/// "−0.25 m", "0.00 m", …: never "−0".
[[nodiscard]] std::vector<std::string> axisTickLabels(const AxisTicks& ticks, std::string_view unit);

}  // namespace imutrace::ui
