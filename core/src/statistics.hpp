#pragma once
// Order statistics shared by the estimators (they take a copy: nth_element reorders).

#include <algorithm>
#include <vector>

namespace imutrace::detail {

/// The element of rank q·(n − 1), for q in [0, 1]; 0 for an empty set.
inline double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto at = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), at, v.end());
  return *at;
}

/// The upper median (rank n/2).
inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace imutrace::detail
