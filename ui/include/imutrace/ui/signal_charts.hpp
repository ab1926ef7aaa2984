#pragma once
// The Signals panel: the trial's plots (chart_data.hpp) stacked on one time axis, each a
// TimeChartView with the phases as bands. Zoom, pan and reset act on all of them; A/B cursors
// with a read-out of every shown line (values at A and B, their difference, and the mean,
// σ, minimum and maximum between them); phase boundaries dragged on a chart, and the context
// menu's split, remove and relabel, become undoable edits of the document. Lines are decimated
// for display only; exports draw at the target's own resolution.

#include <QWidget>
#include <map>
#include <memory>
#include <vector>

#include "imutrace/ui/chart_data.hpp"
#include "imutrace/ui/time_chart_view.hpp"

class QChart;
class QSplitter;
class QTableWidget;
class QLabel;
class QMenu;
class QToolBar;
class QValueAxis;
class QXYSeries;

namespace imutrace::ui {

class TrialDocument;

class SignalCharts : public QWidget {
  Q_OBJECT
 public:
  explicit SignalCharts(TrialDocument* document, QWidget* parent = nullptr);
  ~SignalCharts() override;

  [[nodiscard]] std::vector<QString> shownPlots() const;
  [[nodiscard]] std::vector<QString> availablePlots() const;
  void setPlotShown(const QString& id, bool shown);
  [[nodiscard]] const Plot* plot(const QString& id) const;

  void setTimeRange(double t0_s, double t1_s);
  [[nodiscard]] std::pair<double, double> timeRange() const { return range_; }
  void resetTimeRange();

  [[nodiscard]] const ChartCursors& cursors() const { return cursors_; }
  void setCursorA(std::optional<double> t_s);
  void setCursorB(std::optional<double> t_s);
  void setTimeCursor(double t_s);

  /// Draws plot `id` into `path` (.png, .svg or .pdf by its suffix): `pixels` is the PNG's size
  /// (and, at `dpi`, the physical size of all three); the cursors only `with_cursors`. The
  /// message of what failed, or empty.
  QString exportPlot(const QString& id, const QString& path, QSize pixels, int dpi, bool with_cursors = false) const;

  /// The chart view of a shown plot (tests: its plot area, its labels), or none.
  [[nodiscard]] const TimeChartView* view(const QString& id) const;

  /// The read-out table (tests).
  [[nodiscard]] const QTableWidget* readout() const { return readout_; }

 signals:
  void timeCursorChanged(double t_s);
  void statusMessage(const QString& message);

 private:
  struct Chart;
  [[nodiscard]] const std::vector<Plot>& plots() const;
  /// New data for the charts: in place when the plots keep their shape, else rebuild().
  void showResult();
  /// New plots and new charts for those shown.
  void rebuild();
  /// New charts for the plots shown.
  void buildCharts();
  /// A toggle for every plot the trial has.
  void updateToolbar();
  void refreshLines(Chart& chart, int columns) const;
  void refreshAll();
  /// Gives every chart the same plot-area left and right edges, so that time lines up down the
  /// stack: each chart's margins take up the difference of its axis labels' widths.
  void alignPlotAreas();
  /// The same once the events in hand (every view's resize) are handled.
  void alignPlotAreasSoon();
  void updateReadout();
  /// The line above the read-out: A, B, Δt and the time cursor.
  void updateCursorLabel();
  void onBoundaryDragged(double from_s, double to_s, bool finished);
  void showContextMenu(const QString& id, double t_s, const QPoint& global);

  TrialDocument* document_;
  QToolBar* toolbar_ = nullptr;
  QMenu* charts_menu_ = nullptr;  ///< a checkable action per plot the trial has
  QSplitter* splitter_ = nullptr;
  QTableWidget* readout_ = nullptr;
  QLabel* cursor_label_ = nullptr;
  QLabel* stale_ = nullptr;  ///< shown while the charts hold the last good result of a failed run
  std::shared_ptr<const std::vector<Plot>> plots_;  ///< the document's, made with its result
  std::vector<std::unique_ptr<Chart>> charts_;
  std::map<QString, bool> shown_;  ///< the user's choice, kept across trials
  ChartCursors cursors_;
  std::pair<double, double> range_{0, 1}, full_range_{0, 1};
  bool whole_range_pending_ = false;  ///< a new trial: show all of it once its charts have data
  std::vector<Phase> drag_start_phases_;
  int drag_serial_ = 0;
  bool align_pending_ = false;
  mutable bool exporting_ = false;  ///< a chart is laid out at an export's size: not aligned meanwhile
};

}  // namespace imutrace::ui
