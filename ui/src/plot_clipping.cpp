#include "imutrace/ui/plot_clipping.hpp"

#include <algorithm>
#include <optional>
#include <utility>

namespace imutrace::ui {
namespace {

/// The part of segment a→b within `area`, as fractions [u0, u1] along it; none if it misses.
std::optional<std::pair<double, double>> segmentWithin(const QPointF& a, const QPointF& b, const QRectF& area) {
  double u0 = 0, u1 = 1;
  const QPointF d = b - a;
  // Each edge as p·u ≤ q: left, right, bottom (low y), top (high y).
  const double p[4] = {-d.x(), d.x(), -d.y(), d.y()};
  const double q[4] = {a.x() - area.left(), area.right() - a.x(), a.y() - area.top(), area.bottom() - a.y()};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0) {
      if (q[i] < 0) return std::nullopt;  // parallel to the edge, outside it
      continue;
    }
    const double u = q[i] / p[i];
    if (p[i] < 0) {
      u0 = std::max(u0, u);
    } else {
      u1 = std::min(u1, u);
    }
    if (u0 > u1) return std::nullopt;
  }
  return std::pair{u0, u1};
}

}  // namespace

std::vector<QList<QPointF>> runsWithin(const QList<QPointF>& points, const QRectF& area) {
  std::vector<QList<QPointF>> runs;
  if (points.size() == 1 && area.contains(points.front())) runs.push_back(points);
  bool open = false;  // the last run ends at points[i], inside: the next segment goes on with it
  for (qsizetype i = 0; i + 1 < points.size(); ++i) {
    const QPointF a = points[i], b = points[i + 1];
    const auto part = segmentWithin(a, b, area);
    if (!part) {
      open = false;
      continue;
    }
    const auto [u0, u1] = *part;
    // Kept exact where the segment is inside at an end, so a run goes on by its points.
    if (!open || u0 > 0) runs.push_back({u0 > 0 ? a + u0 * (b - a) : a});
    runs.back().push_back(u1 < 1 ? a + u1 * (b - a) : b);
    open = u1 >= 1;
  }
  return runs;
}

QList<QPointF> clampedInto(const QList<QPointF>& points, const QRectF& area) {
  QList<QPointF> out;
  out.reserve(points.size());
  for (const QPointF& p : points) {
    out.push_back({std::clamp(p.x(), area.left(), area.right()), std::clamp(p.y(), area.top(), area.bottom())});
  }
  return out;
}

}  // namespace imutrace::ui
