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
  for (qsizetype i = 0; i + 1 < points.size(); ++i) {
    const QPointF a = points[i], b = points[i + 1];
    const auto part = segmentWithin(a, b, area);
    if (!part) continue;
    const QPointF from = a + part->first * (b - a), to = a + part->second * (b - a);
    // A segment entering the area, or the first one, starts a run.
    if (runs.empty() || part->first > 0 || runs.back().back() != from) runs.push_back({from});
    runs.back().push_back(to);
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
