#pragma once
// What the benchmarks read from a simulation's truth and how they judge consistency.

#include <cmath>
#include <string_view>
#include <utility>

#include "imutrace/sim/simulator.hpp"

namespace imutrace::test {

/// The time of the simulation's event `name` (NaN when it has none).
inline double eventTime(const sim::Simulation& s, std::string_view name) {
  for (const auto& e : s.events) {
    if (e.name == name) return e.time_s;
  }
  return NAN;
}

/// The 95 % bounds of the mean of `runs` NEES values of `dof` degrees of freedom each: χ² of
/// runs·dof quantiles by the Wilson–Hilferty approximation (accurate to ~1 % here), over runs.
inline std::pair<double, double> neesMeanBounds(int dof, std::size_t runs) {
  const double n = static_cast<double>(runs), total = dof * n, a = 2.0 / (9.0 * total);
  const auto quantile = [&](double z) { return total * std::pow(1 - a + z * std::sqrt(a), 3); };
  return {quantile(-1.959964) / n, quantile(1.959964) / n};
}

}  // namespace imutrace::test
