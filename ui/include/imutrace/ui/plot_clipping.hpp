#pragma once
// A chart's lines cut to its plot area in the data, for writers that ignore a painter's clip:
// Qt 6.4's SVG writer draws a zoomed chart's lines across its axes and labels.

#include <QList>
#include <QPointF>
#include <QRectF>
#include <vector>

namespace imutrace::ui {

/// The runs of the polyline `points` that lie within `area` (axis units, edges included): each
/// segment is cut where it crosses the area's edge (Liang–Barsky), and a run ends where the line
/// leaves the area.
[[nodiscard]] std::vector<QList<QPointF>> runsWithin(const QList<QPointF>& points, const QRectF& area);

/// `points` moved into `area`: a band's edge held at the plot's border fills it as a clip would.
[[nodiscard]] QList<QPointF> clampedInto(const QList<QPointF>& points, const QRectF& area);

}  // namespace imutrace::ui
