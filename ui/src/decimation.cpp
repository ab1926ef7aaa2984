#include "imutrace/ui/decimation.hpp"

#include <algorithm>
#include <cmath>

namespace imutrace::ui {

QList<QPointF> decimateForDisplay(const std::vector<double>& t, const std::vector<double>& y, double t0, double t1,
                                  int columns) {
  QList<QPointF> out;
  if (t.empty() || t1 <= t0 || columns <= 0) return out;
  // One sample beyond each end of the range.
  const auto begin_it = std::lower_bound(t.begin(), t.end(), t0);
  const auto end_it = std::upper_bound(t.begin(), t.end(), t1);
  const std::size_t first = begin_it == t.begin() ? 0 : static_cast<std::size_t>(begin_it - t.begin()) - 1;
  const std::size_t last = std::min(t.size(), static_cast<std::size_t>(end_it - t.begin()) + 1);
  const std::size_t count = last - first;
  const std::size_t per_column = 4;
  if (count <= per_column * static_cast<std::size_t>(columns)) {
    out.reserve(static_cast<qsizetype>(count));
    for (std::size_t k = first; k < last; ++k) out.append({t[k], y[k]});
    return out;
  }
  out.reserve(static_cast<qsizetype>(per_column * static_cast<std::size_t>(columns) + 2));
  const double column_s = (t1 - t0) / columns;
  std::size_t k = first;
  while (k < last) {
    // The column of sample k; the samples before t0 and after t1 form their own columns.
    const double c = std::floor((t[k] - t0) / column_s);
    std::size_t end = k + 1;
    std::size_t lo = k, hi = k;
    while (end < last && std::floor((t[end] - t0) / column_s) == c) {
      if (y[end] < y[lo]) lo = end;
      if (y[end] > y[hi]) hi = end;
      ++end;
    }
    // First, extremes in time order, last; without repeats.
    std::size_t picks[4] = {k, std::min(lo, hi), std::max(lo, hi), end - 1};
    std::size_t previous = last;
    for (std::size_t p : picks) {
      if (p == previous) continue;
      out.append({t[p], y[p]});
      previous = p;
    }
    k = end;
  }
  return out;
}

}  // namespace imutrace::ui
