#pragma once
// Points of a long time series for drawing at a given width: per pixel column the first, the
// smallest, the largest and the last sample, so a one-hour 100 Hz trial draws as fast as a short
// one and every spike stays visible. Only for display: exports of data use every sample.

#include <QList>
#include <QPointF>
#include <vector>

namespace imutrace::ui {

/// The samples of (t, y) within [t0, t1] reduced to at most four per column (of `columns` over
/// the range), in time order, plus the nearest sample beyond each end so lines reach the edges.
/// Series with no more samples than 4·columns come back whole (within the range).
[[nodiscard]] QList<QPointF> decimateForDisplay(const std::vector<double>& t, const std::vector<double>& y, double t0,
                                                double t1, int columns);

}  // namespace imutrace::ui
