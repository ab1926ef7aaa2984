#include "imutrace/ui/axis_ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace imutrace::ui {

AxisTicks axisTicks(double low, double high) {
  if (!std::isfinite(low) || !std::isfinite(high)) return {};  // 0 and 1: the caller's data is wrong
  const double span = std::max(high - low, 1e-12);
  const double tolerance = 0.05 * span;
  const int smallest = static_cast<int>(std::floor(std::log10(span / 3)));
  AxisTicks best;
  double best_misfit = std::numeric_limits<double>::infinity();
  for (int exponent = smallest; exponent <= smallest + 2; ++exponent) {
    for (const double mantissa : {1.0, 2.0, 2.5, 5.0}) {
      AxisTicks t;
      t.step = mantissa * std::pow(10.0, exponent);
      t.first = std::floor((low + tolerance) / t.step) * t.step;
      const double last = std::ceil((high - tolerance) / t.step) * t.step;
      t.count = static_cast<int>(std::lround((last - t.first) / t.step)) + 1;
      t.decimals = std::max(0, -exponent + (mantissa == 2.5 ? 1 : 0));
      const double misfit = std::abs(last - t.first - span);
      if (t.count >= 2 && t.count <= 4 && misfit < best_misfit - 1e-9 * span) best = t, best_misfit = misfit;
    }
  }
  return best;
}

std::vector<std::string> axisTickLabels(const AxisTicks& ticks, std::string_view unit) {
  std::vector<std::string> out;
  for (int k = 0; k < ticks.count; ++k) {
    double value = ticks.first + k * ticks.step;
    if (std::abs(value) < 1e-6 * ticks.step) value = 0;
    char text[48];
    std::snprintf(text, sizeof text, "%.*f %.*s", ticks.decimals, value, static_cast<int>(unit.size()), unit.data());
    out.emplace_back(text);
  }
  return out;
}

}  // namespace imutrace::ui
