#pragma once
// One chart of the workbench's stack over trial time: draws the phases as coloured bands with
// their boundaries, the A/B cursors, the time cursor and the rubber band over the chart, and
// turns the mouse into requests (the stack keeps every chart on one time range):
//   wheel                 zoom in time about the pointer
//   left drag             zoom to the dragged time range (a click puts the time cursor there)
//   left drag on a phase boundary (within a few pixels)   move the boundary
//   middle or shift+left drag                             pan
//   right click           context menu at that time
// The time cursor carries its time; magnet labels are placed where they overlap nothing.

#include <QChartView>
#include <optional>
#include <vector>

#include "imutrace/phases/phases.hpp"
#include "imutrace/ui/chart_data.hpp"

namespace imutrace::ui {

/// The cursors shared by all charts (trial time, s).
struct ChartCursors {
  std::optional<double> a_s, b_s;
  std::optional<double> time_s;  ///< the instant the 3D view's IMU glyph shows
};

/// The band colour of a phase kind (translucent), the same on every chart and in the phase table.
[[nodiscard]] QColor phaseColor(PhaseKind kind);

class TimeChartView : public QChartView {
  Q_OBJECT
 public:
  /// `phases` and `cursors` are read at every paint (the document's and the stack's).
  TimeChartView(QChart* chart, const std::vector<Phase>* phases, const ChartCursors* cursors,
                QWidget* parent = nullptr);

  /// Markers whose labels are drawn beside them (magnet passes with their distances).
  void setMarkers(const std::vector<PlotMarker>* markers) { markers_ = markers; }

  /// Off for exports: the A/B and time cursors are not drawn (the phases are).
  void setCursorsShown(bool shown) { cursors_shown_ = shown; }

  /// Where the markers' labels go, in scene coordinates, and which marker each is of: beside its
  /// marker, in the plot area, clear of the other labels and markers; a label with no free place
  /// is left out (zooming in gives it room).
  struct PlacedLabel {
    std::size_t marker = 0;
    QRectF rect;
  };
  [[nodiscard]] std::vector<PlacedLabel> placeMarkerLabels() const;

  /// The trial time under a widget x coordinate, and back.
  [[nodiscard]] double timeAt(double x) const;
  [[nodiscard]] double xOf(double time_s) const;

 signals:
  void rangeRequested(double t0_s, double t1_s);
  void timeClicked(double time_s);
  /// While dragging (`finished` false) and on release (true).
  void boundaryDragged(double from_s, double to_s, bool finished);
  void contextMenuRequested(double time_s, const QPoint& global_position);
  void resized();

 protected:
  void drawForeground(QPainter* painter, const QRectF& rect) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void contextMenuEvent(QContextMenuEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  enum class Drag { None, Zoom, Pan, Boundary };
  [[nodiscard]] std::optional<double> boundaryNear(double x) const;
  /// Whether a point of the view lies on the chart's legend, whose entries take their clicks.
  [[nodiscard]] bool onLegend(const QPointF& view_position) const;
  [[nodiscard]] std::pair<double, double> visibleRange() const;
  /// The font of the labels drawn over the chart: the axes', in pixels of the widget (a font in
  /// points would grow again with an export's DPI on top of its scaling).
  [[nodiscard]] QFont annotationFont() const;

  const std::vector<Phase>* phases_;
  const ChartCursors* cursors_;
  const std::vector<PlotMarker>* markers_ = nullptr;
  bool cursors_shown_ = true;
  Drag drag_ = Drag::None;
  double press_x_ = 0, current_x_ = 0;
  double boundary_from_s_ = 0;                   ///< the boundary as it was when the drag began
  std::pair<double, double> press_range_{0, 0};  ///< for panning
};

}  // namespace imutrace::ui
