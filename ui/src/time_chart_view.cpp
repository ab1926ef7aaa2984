#include "imutrace/ui/time_chart_view.hpp"

#include <QContextMenuEvent>
#include <QFontMetricsF>
#include <QLegend>
#include <QMouseEvent>
#include <QValueAxis>
#include <QWheelEvent>
#include <algorithm>
#include <array>
#include <cmath>

#include "imutrace/ui/chart_data.hpp"

namespace imutrace::ui {
namespace {

constexpr double kGrabPixels = 5;   ///< how near a boundary a press grabs it
constexpr double kClickPixels = 3;  ///< a press and release closer than this are a click
constexpr double kWheelZoom = 0.8;  ///< range factor per wheel step

}  // namespace

QColor phaseColor(PhaseKind kind) {
  switch (kind) {
    case PhaseKind::PriorStatic:
      return {46, 139, 87, 45};  // sea green
    case PhaseKind::Dynamic:
      return {70, 130, 180, 30};  // steel blue
    case PhaseKind::FreeFall:
      return {255, 140, 0, 60};  // orange
    case PhaseKind::Impact:
      return {220, 20, 60, 70};  // crimson
    case PhaseKind::PosteriorStatic:
      return {128, 128, 0, 45};  // olive
    case PhaseKind::Handling:
      return {128, 128, 128, 45};  // grey
  }
  return {0, 0, 0, 30};
}

TimeChartView::TimeChartView(QChart* chart, const std::vector<Phase>* phases, const ChartCursors* cursors,
                             QWidget* parent)
    : QChartView(chart, parent), phases_(phases), cursors_(cursors) {
  setRenderHint(QPainter::Antialiasing);
  setRubberBand(QChartView::NoRubberBand);
  setMouseTracking(true);
}

double TimeChartView::timeAt(double x) const {
  const QPointF scene = mapToScene(QPoint(static_cast<int>(x), 0));
  return chart()->mapToValue(chart()->mapFromScene(scene)).x();
}

double TimeChartView::xOf(double time_s) const {
  const QPointF in_chart = chart()->mapToPosition(QPointF(time_s, 0));
  return mapFromScene(chart()->mapToScene(in_chart)).x();
}

std::pair<double, double> TimeChartView::visibleRange() const {
  const auto axes = chart()->axes(Qt::Horizontal);
  if (axes.isEmpty()) return {0, 1};
  const auto* axis = static_cast<const QValueAxis*>(axes.front());
  return {axis->min(), axis->max()};
}

QFont TimeChartView::annotationFont() const {
  const auto axes = chart()->axes(Qt::Horizontal);
  QFont f = axes.isEmpty() ? font() : axes.front()->labelsFont();
  if (f.pixelSize() <= 0)
    f.setPixelSize(std::max(1, static_cast<int>(std::lround(f.pointSizeF() * logicalDpiY() / 72.0))));
  return f;
}

std::vector<TimeChartView::PlacedLabel> TimeChartView::placeMarkerLabels() const {
  std::vector<PlacedLabel> placed;
  if (markers_ == nullptr) return placed;
  const QRectF plot = chart()->mapToScene(chart()->plotArea()).boundingRect();
  const QFontMetricsF metrics(annotationFont());
  constexpr double kMarkerRadius = 4, kGap = 2;
  std::vector<QRectF> taken;  // the markers' own dots, then the labels placed
  std::vector<QPointF> at;
  for (const PlotMarker& m : *markers_) {
    at.push_back(chart()->mapToScene(chart()->mapToPosition(QPointF(m.t_s, m.y))));
    taken.emplace_back(at.back() - QPointF(kMarkerRadius, kMarkerRadius), QSizeF(2, 2) * kMarkerRadius);
  }
  for (std::size_t i = 0; i < markers_->size(); ++i) {
    if (!plot.contains(at[i]) || (*markers_)[i].label.isEmpty()) continue;
    const QSizeF size = metrics.size(Qt::TextSingleLine, (*markers_)[i].label);
    const double w = size.width(), h = size.height(), d = kMarkerRadius + kGap;
    // Above right, below right, above left, below left, then one line further out each way.
    const std::array<QPointF, 8> corners{QPointF(d, -d - h),          QPointF(d, d),          QPointF(-d - w, -d - h),
                                         QPointF(-d - w, d),          QPointF(d, -d - 2 * h), QPointF(d, d + h),
                                         QPointF(-d - w, -d - 2 * h), QPointF(-d - w, d + h)};
    for (const QPointF& corner : corners) {
      const QRectF r(at[i] + corner, size);
      const bool free = plot.contains(r) &&
                        std::none_of(taken.begin(), taken.end(), [&](const QRectF& t) { return t.intersects(r); });
      if (!free) continue;
      placed.push_back({i, r});
      taken.push_back(r);
      break;
    }
  }
  return placed;
}

std::optional<double> TimeChartView::boundaryNear(double x) const {
  std::optional<double> best;
  double best_distance = kGrabPixels;
  for (const Phase& p : *phases_) {
    for (const double edge : {p.start_s, p.end_s}) {
      const double d = std::abs(xOf(edge) - x);
      if (d <= best_distance) best = edge, best_distance = d;
    }
  }
  return best;
}

void TimeChartView::drawForeground(QPainter* painter, const QRectF& rect) {
  QChartView::drawForeground(painter, rect);
  // Painted in scene coordinates: the plot area's.
  const QRectF plot = chart()->mapToScene(chart()->plotArea()).boundingRect();
  const auto sceneX = [&](double t) { return chart()->mapToScene(chart()->mapToPosition(QPointF(t, 0))).x(); };
  painter->save();
  painter->setClipRect(plot);
  // Cut to the plot area here too: an SVG (Qt 6.4's writer) ignores the clip.
  for (const Phase& p : *phases_) {
    const double x0 = std::max(sceneX(p.start_s), plot.left()), x1 = std::min(sceneX(p.end_s), plot.right());
    if (x1 <= x0) continue;
    painter->fillRect(QRectF(QPointF(x0, plot.top()), QPointF(x1, plot.bottom())), phaseColor(p.kind));
    if (sceneX(p.start_s) < plot.left()) continue;  // its start is off the plot
    QColor edge = phaseColor(p.kind);
    edge.setAlpha(160);
    painter->setPen(QPen(edge, 1, Qt::DashLine));
    painter->drawLine(QPointF(x0, plot.top()), QPointF(x0, plot.bottom()));
  }
  painter->setFont(annotationFont());
  const double line_height = QFontMetricsF(painter->font()).height();
  const auto cursorLine = [&](const std::optional<double>& t, const QColor& color, const QString& label) {
    if (!t || !cursors_shown_) return;
    const double x = sceneX(*t);
    if (x < plot.left() || x > plot.right()) return;
    painter->setPen(QPen(color, 1.5));
    painter->drawLine(QPointF(x, plot.top()), QPointF(x, plot.bottom()));
    painter->drawText(QPointF(x + 3, plot.top() + line_height), label);
  };
  cursorLine(cursors_->a_s, QColor(200, 0, 0), "A");
  cursorLine(cursors_->b_s, QColor(0, 0, 200), "B");
  if (cursors_->time_s)
    cursorLine(cursors_->time_s, QColor(40, 40, 40), QString::number(*cursors_->time_s, 'f', 3) + " s");
  painter->setPen(QColor(60, 60, 60));
  for (const PlacedLabel& l : placeMarkerLabels())
    painter->drawText(l.rect, Qt::AlignLeft | Qt::AlignVCenter, (*markers_)[l.marker].label);
  if (drag_ == Drag::Zoom) {
    const double x0 = mapToScene(QPoint(static_cast<int>(press_x_), 0)).x();
    const double x1 = mapToScene(QPoint(static_cast<int>(current_x_), 0)).x();
    painter->fillRect(QRectF(QPointF(std::min(x0, x1), plot.top()), QPointF(std::max(x0, x1), plot.bottom())),
                      QColor(0, 0, 0, 40));
  }
  painter->restore();
}

bool TimeChartView::onLegend(const QPointF& view_position) const {
  const QLegend* legend = chart()->legend();
  return legend->isVisible() &&
         legend->mapRectToScene(legend->boundingRect()).contains(mapToScene(view_position.toPoint()));
}

void TimeChartView::mousePressEvent(QMouseEvent* event) {
  if (onLegend(event->position())) {  // a legend entry hides or shows its line: not a time
    QChartView::mousePressEvent(event);
    return;
  }
  press_x_ = current_x_ = event->position().x();
  press_range_ = visibleRange();
  const bool pan = event->button() == Qt::MiddleButton ||
                   (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ShiftModifier));
  if (pan) {
    drag_ = Drag::Pan;
  } else if (event->button() == Qt::LeftButton) {
    const auto boundary = boundaryNear(press_x_);
    drag_ = boundary ? Drag::Boundary : Drag::Zoom;
    if (boundary) boundary_from_s_ = *boundary;
  } else {
    QChartView::mousePressEvent(event);
    return;
  }
  event->accept();
}

void TimeChartView::mouseMoveEvent(QMouseEvent* event) {
  current_x_ = event->position().x();
  switch (drag_) {
    case Drag::None:
      setCursor(boundaryNear(current_x_) ? Qt::SizeHorCursor : Qt::ArrowCursor);
      break;
    case Drag::Zoom:
      viewport()->update();
      break;
    case Drag::Pan: {
      const double width = std::max(1.0, static_cast<double>(chart()->plotArea().width()));
      const double shift = (press_x_ - current_x_) / width * (press_range_.second - press_range_.first);
      emit rangeRequested(press_range_.first + shift, press_range_.second + shift);
      break;
    }
    case Drag::Boundary:
      emit boundaryDragged(boundary_from_s_, timeAt(current_x_), false);
      break;
  }
  event->accept();
}

void TimeChartView::mouseReleaseEvent(QMouseEvent* event) {
  const Drag drag = std::exchange(drag_, Drag::None);
  const bool click = std::abs(event->position().x() - press_x_) < kClickPixels;
  if (drag == Drag::Zoom) {
    if (click) {
      emit timeClicked(timeAt(press_x_));
    } else {
      const double t0 = timeAt(press_x_), t1 = timeAt(event->position().x());
      emit rangeRequested(std::min(t0, t1), std::max(t0, t1));
    }
    viewport()->update();
  } else if (drag == Drag::Boundary && !click) {
    emit boundaryDragged(boundary_from_s_, timeAt(event->position().x()), true);
  } else if (drag == Drag::None) {
    QChartView::mouseReleaseEvent(event);
    return;
  }
  event->accept();
}

void TimeChartView::wheelEvent(QWheelEvent* event) {
  const auto [t0, t1] = visibleRange();
  const double at = timeAt(event->position().x());
  const double steps = event->angleDelta().y() / 120.0;
  const double factor = std::pow(kWheelZoom, steps);
  emit rangeRequested(at - (at - t0) * factor, at + (t1 - at) * factor);
  event->accept();
}

void TimeChartView::resizeEvent(QResizeEvent* event) {
  QChartView::resizeEvent(event);
  emit resized();
}

void TimeChartView::contextMenuEvent(QContextMenuEvent* event) {
  emit contextMenuRequested(timeAt(event->pos().x()), event->globalPos());
  event->accept();
}

}  // namespace imutrace::ui
