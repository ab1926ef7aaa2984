#include "imutrace/ui/signal_charts.hpp"

#include <QAction>
#include <QAreaSeries>
#include <QChart>
#include <QCoreApplication>
#include <QFileInfo>
#include <QGraphicsLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLegendMarker>
#include <QLineSeries>
#include <QMenu>
#include <QPainter>
#include <QPdfWriter>
#include <QResizeEvent>
#include <QScatterSeries>
#include <QScrollArea>
#include <QSplitter>
#include <QSvgGenerator>
#include <QTableWidget>
#include <QTimer>
#include <QToolBar>
#include <QToolButton>
#include <QVBoxLayout>
#include <QValueAxis>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "imutrace/phases/phase_edits.hpp"
#include "imutrace/ui/decimation.hpp"
#include "imutrace/ui/plot_clipping.hpp"
#include "imutrace/ui/trial_document.hpp"

namespace imutrace::ui {

struct SignalCharts::Chart {
  const Plot* plot = nullptr;
  QChart* chart = nullptr;
  TimeChartView* view = nullptr;
  QValueAxis* x = nullptr;
  QValueAxis* y = nullptr;
  std::vector<QLineSeries*> lines;                                ///< as plot->lines
  std::vector<std::pair<QLineSeries*, QLineSeries*>> band_edges;  ///< lower, upper, as plot->bands
  QScatterSeries* accepted = nullptr;
  QScatterSeries* rejected = nullptr;
};

namespace {

constexpr int kMinimumChartHeight = 150;
const QMargins kChartMargins(4, 2, 4, 2);
const std::vector<QString> kShownAtFirst{"accelerometer", "gyroscope", "velocity", "position"};

QString number(double v) {
  return QString::number(v, 'g', 6);
}

/// Ticks at multiples of 1, 2 or 5 × 10ⁿ, the step nearest (in ratio) to `ticks` intervals.
void niceTicks(QValueAxis* axis, double low, double high, int ticks) {
  const double raw = (high - low) / ticks;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double r = raw / magnitude;  // in [1, 10): nearest of 1, 2, 5, 10 by the geometric midpoints
  const double step = (r < std::sqrt(2.0) ? 1 : r < std::sqrt(10.0) ? 2 : r < std::sqrt(50.0) ? 5 : 10) * magnitude;
  axis->setTickType(QValueAxis::TicksDynamic);
  axis->setTickAnchor(0);
  axis->setTickInterval(step);
  axis->setRange(low, high);
}

/// Statistics of a line between two times, and its values there (interpolated).
struct LineStats {
  double at_a = 0, at_b = 0, mean = 0, sd = 0, minimum = 0, maximum = 0;
};

double valueAt(const PlotLine& l, double t) {
  const auto it = std::lower_bound(l.t_s.begin(), l.t_s.end(), t);
  if (it == l.t_s.begin()) return l.y.front();
  if (it == l.t_s.end()) return l.y.back();
  const std::size_t k = static_cast<std::size_t>(it - l.t_s.begin());
  return l.y[k - 1] + (t - l.t_s[k - 1]) / (l.t_s[k] - l.t_s[k - 1]) * (l.y[k] - l.y[k - 1]);
}

LineStats statsOf(const PlotLine& l, double a, double b) {
  LineStats s{valueAt(l, a), valueAt(l, b)};
  const auto first = std::lower_bound(l.t_s.begin(), l.t_s.end(), std::min(a, b));
  const auto last = std::upper_bound(l.t_s.begin(), l.t_s.end(), std::max(a, b));
  double sum = 0, sum2 = 0;
  s.minimum = std::numeric_limits<double>::infinity();
  s.maximum = -s.minimum;
  std::size_t n = 0;
  for (auto it = first; it != last; ++it, ++n) {
    const double v = l.y[static_cast<std::size_t>(it - l.t_s.begin())];
    sum += v, sum2 += v * v;
    s.minimum = std::min(s.minimum, v), s.maximum = std::max(s.maximum, v);
  }
  if (n == 0) return s;
  s.mean = sum / static_cast<double>(n);
  s.sd = n > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * s.mean) / static_cast<double>(n - 1))) : 0.0;
  return s;
}

}  // namespace

SignalCharts::SignalCharts(TrialDocument* document, QWidget* parent) : QWidget(parent), document_(document) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(2, 2, 2, 2);
  toolbar_ = new QToolBar(this);
  toolbar_->addAction("Reset zoom", this, &SignalCharts::resetTimeRange);
  toolbar_->addAction("Clear cursors", this, [this] {
    setCursorA(std::nullopt);
    setCursorB(std::nullopt);
  });
  // The charts' toggles in a menu: a toolbar row of them would set the window's least width.
  auto* choose = new QToolButton(toolbar_);
  choose->setText("Charts");
  choose->setToolTip("Show or hide each of the trial's charts");
  choose->setPopupMode(QToolButton::InstantPopup);
  charts_menu_ = new QMenu(choose);
  choose->setMenu(charts_menu_);
  toolbar_->addWidget(choose);
  layout->addWidget(toolbar_);
  stale_ = new QLabel(
      "<span style='color:#b00000'>Processing failed (the Results panel says why): these charts show the last "
      "good result, of the inputs before the failed change.</span>",
      this);
  stale_->setWordWrap(true);
  stale_->setVisible(false);
  layout->addWidget(stale_);
  auto* vertical = new QSplitter(Qt::Vertical, this);
  // The stack scrolls when its charts do not fit: it never makes the window taller.
  auto* stack = new QScrollArea(vertical);
  stack->setWidgetResizable(true);
  stack->setFrameShape(QFrame::NoFrame);
  splitter_ = new QSplitter(Qt::Vertical);
  splitter_->setChildrenCollapsible(false);
  stack->setWidget(splitter_);
  auto* bottom = new QWidget(vertical);
  auto* bottom_layout = new QVBoxLayout(bottom);
  bottom_layout->setContentsMargins(0, 0, 0, 0);
  cursor_label_ = new QLabel(bottom);
  cursor_label_->setObjectName("cursor-readout");
  cursor_label_->setWordWrap(true);
  readout_ = new QTableWidget(0, 8, bottom);
  readout_->setHorizontalHeaderLabels({"Line", "At A", "At B", "B − A", "Mean", "σ", "Min", "Max"});
  readout_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  readout_->verticalHeader()->hide();
  readout_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  bottom_layout->addWidget(cursor_label_);
  bottom_layout->addWidget(readout_);
  vertical->addWidget(stack);
  vertical->addWidget(bottom);
  vertical->setStretchFactor(0, 5);
  vertical->setStretchFactor(1, 1);
  vertical->setSizes({500, 100});  // the charts first; the read-out is dragged taller when wanted
  layout->addWidget(vertical, 1);

  connect(document_, &TrialDocument::trialChanged, this, [this] {
    cursors_ = {};
    whole_range_pending_ = true;
    rebuild();
  });
  connect(document_, &TrialDocument::resultChanged, this, &SignalCharts::showResult);
  connect(document_, &TrialDocument::phasesChanged, this, [this] {
    for (auto& c : charts_) c->view->viewport()->update();
  });
}

SignalCharts::~SignalCharts() {
  // The views go after this object's members: none of their signals may reach it then.
  for (const auto& c : charts_) c->view->disconnect(this);
}

std::vector<QString> SignalCharts::availablePlots() const {
  std::vector<QString> out;
  for (const Plot& p : plots()) out.push_back(p.id);
  return out;
}

std::vector<QString> SignalCharts::shownPlots() const {
  std::vector<QString> out;
  for (const auto& c : charts_) out.push_back(c->plot->id);
  return out;
}

const Plot* SignalCharts::plot(const QString& id) const {
  for (const Plot& p : plots())
    if (p.id == id) return &p;
  return nullptr;
}

void SignalCharts::updateToolbar() {
  // A toggle for every plot the trial has (the streams vary: fusion outputs, pressure, ...),
  // hidden for those it has not; a plot seen for the first time is shown when it is one of the
  // usual four, the board's attitude, or, without an accelerometer, one of the trial's first.
  const bool raw = plot("accelerometer") != nullptr;
  int extra = 0;
  for (const Plot& p : plots()) {
    if (!shown_.contains(p.id)) {
      const bool usual = std::find(kShownAtFirst.begin(), kShownAtFirst.end(), p.id) != kShownAtFirst.end();
      shown_[p.id] = usual || p.id == "attitude-difference" || (!raw && extra < 3);
    }
    extra += std::find(plotIds().begin(), plotIds().end(), p.id) == plotIds().end() ? 1 : 0;
    if (charts_menu_->findChild<QAction*>("show-" + p.id) != nullptr) continue;
    QAction* a = charts_menu_->addAction(p.title);
    a->setObjectName("show-" + p.id);
    a->setCheckable(true);
    a->setChecked(shown_[p.id]);
    a->setToolTip("Show the chart: " + p.title);
    connect(a, &QAction::toggled, this, [this, id = p.id](bool on) { setPlotShown(id, on); });
  }
  for (QAction* a : charts_menu_->actions()) {
    if (a->objectName().startsWith("show-")) a->setVisible(plot(a->objectName().mid(5)) != nullptr);
  }
}

void SignalCharts::setPlotShown(const QString& id, bool shown) {
  if (shown_[id] == shown) return;
  shown_[id] = shown;
  if (auto* a = charts_menu_->findChild<QAction*>("show-" + id)) a->setChecked(shown);
  rebuild();
}

const std::vector<Plot>& SignalCharts::plots() const {
  static const std::vector<Plot> none;
  return plots_ ? *plots_ : none;
}

void SignalCharts::showResult() {
  stale_->setVisible(document_->staleResult() != nullptr);
  const std::shared_ptr<const std::vector<Plot>> fresh = document_->plots();
  if (!fresh) {
    plots_ = nullptr;
    buildCharts();
    return;
  }
  // (A reference, not `fresh ? *fresh : {}`: that conditional would copy an hour's plots.)
  const std::vector<Plot>& plots = *fresh;
  // The same charts with the same lines (a new result of the same trial): new data in place,
  // which is far cheaper than new charts.
  const auto same_shape = [&](const Plot& a, const Plot& b) {
    return a.id == b.id && a.lines.size() == b.lines.size() && a.bands.size() == b.bands.size() &&
           a.markers.empty() == b.markers.empty();
  };
  const std::vector<Plot>& shown = this->plots();
  if (plots.size() != shown.size() || !std::equal(plots.begin(), plots.end(), shown.begin(), same_shape)) {
    plots_ = fresh;
    buildCharts();
    return;
  }
  // Same shape, same order: a chart's plot keeps its index.
  std::vector<std::size_t> index_of_chart;
  for (const auto& c : charts_) index_of_chart.push_back(static_cast<std::size_t>(c->plot - shown.data()));
  plots_ = fresh;
  for (std::size_t i = 0; i < charts_.size(); ++i) {
    Chart* c = charts_[i].get();
    const auto it = plots_->begin() + static_cast<std::ptrdiff_t>(index_of_chart[i]);
    c->plot = &*it;
    c->view->setMarkers(&it->markers);
    if (c->accepted) {
      c->accepted->clear();
      c->rejected->clear();
      for (const PlotMarker& m : it->markers) (m.accepted ? c->accepted : c->rejected)->append(m.t_s, m.y);
    }
  }
  refreshAll();
}

void SignalCharts::rebuild() {
  plots_ = document_->plots();
  buildCharts();
}

void SignalCharts::buildCharts() {
  // Out of the list before they go: a view deleted resizes the others, which realigns the list.
  for (const auto& c : std::exchange(charts_, {})) delete c->view;
  updateToolbar();
  double t_first = std::numeric_limits<double>::infinity(), t_last = -t_first;
  for (const Plot& plot : plots()) {
    for (const PlotLine& l : plot.lines) {
      if (l.t_s.empty()) continue;
      t_first = std::min(t_first, l.t_s.front()), t_last = std::max(t_last, l.t_s.back());
    }
    if (!shown_[plot.id]) continue;
    auto c = std::make_unique<Chart>();
    c->plot = &plot;
    c->chart = new QChart;
    c->chart->setTitle(plot.title);
    c->chart->setMargins(kChartMargins);
    // A row above the plot: beside it a legend takes the stack's width unevenly and is cut in
    // a short chart's height.
    c->chart->legend()->setAlignment(Qt::AlignTop);
    c->chart->setAnimationOptions(QChart::NoAnimation);
    c->x = new QValueAxis;
    c->x->setTitleText("time (s)");
    c->y = new QValueAxis;
    c->y->setTitleText(plot.unit);
    c->y->setLabelFormat("%.4g");
    c->x->setLabelFormat("%.4g");
    QFont small = c->chart->font();
    small.setPointSizeF(7.5);
    for (QValueAxis* axis : {c->x, c->y}) {
      axis->setLabelsFont(small);
      axis->setTitleFont(small);
      axis->setTickCount(5);
    }
    c->chart->legend()->setFont(small);
    QFont title = small;
    title.setPointSizeF(8.5);
    title.setBold(true);
    c->chart->setTitleFont(title);
    c->chart->addAxis(c->x, Qt::AlignBottom);
    c->chart->addAxis(c->y, Qt::AlignLeft);
    const auto attach = [&](QAbstractSeries* s) {
      c->chart->addSeries(s);
      s->attachAxis(c->x);
      s->attachAxis(c->y);
    };
    for (const PlotBand& band : plot.bands) {
      // An area series does not own its edges: the chart does, so they go with it.
      auto* lower = new QLineSeries(c->chart);
      auto* upper = new QLineSeries(c->chart);
      auto* area = new QAreaSeries(upper, lower);
      area->setName(band.name);
      area->setColor(band.color);
      area->setBorderColor(Qt::transparent);
      attach(area);
      // The band has its line's colour: its legend entry would only crowd out the lines'.
      for (QLegendMarker* m : c->chart->legend()->markers(area)) m->setVisible(false);
      c->band_edges.emplace_back(lower, upper);
    }
    for (const PlotLine& line : plot.lines) {
      auto* s = new QLineSeries;
      s->setName(line.name);
      s->setPen(QPen(line.color, 1, line.style));
      attach(s);
      c->lines.push_back(s);
    }
    if (!plot.markers.empty()) {
      c->accepted = new QScatterSeries;
      c->accepted->setName("pass used");
      c->accepted->setMarkerSize(7);
      c->accepted->setColor(QColor(200, 0, 120));
      c->rejected = new QScatterSeries;
      c->rejected->setName("pass not used");
      c->rejected->setMarkerSize(7);
      c->rejected->setColor(Qt::white);
      c->rejected->setBorderColor(QColor(200, 0, 120));
      attach(c->accepted);
      attach(c->rejected);
      for (const PlotMarker& m : plot.markers) (m.accepted ? c->accepted : c->rejected)->append(m.t_s, m.y);
    }
    // A legend entry hides or shows its line.
    for (QLegendMarker* marker : c->chart->legend()->markers()) {
      connect(marker, &QLegendMarker::clicked, this, [this, marker, chart = c.get()] {
        marker->series()->setVisible(!marker->series()->isVisible());
        marker->setVisible(true);
        QFont f = marker->font();
        f.setStrikeOut(!marker->series()->isVisible());
        marker->setFont(f);
        refreshLines(*chart, static_cast<int>(chart->chart->plotArea().width()));
        updateReadout();
      });
    }
    c->view = new TimeChartView(c->chart, &document_->phases(), &cursors_, splitter_);
    c->view->setMarkers(&plot.markers);
    c->view->setMinimumHeight(kMinimumChartHeight);
    connect(c->view, &TimeChartView::rangeRequested, this, &SignalCharts::setTimeRange);
    connect(c->view, &TimeChartView::resized, this, &SignalCharts::alignPlotAreasSoon);
    connect(c->view, &TimeChartView::timeClicked, this, &SignalCharts::setTimeCursor);
    connect(c->view, &TimeChartView::boundaryDragged, this, &SignalCharts::onBoundaryDragged);
    connect(c->view, &TimeChartView::contextMenuRequested, this,
            [this, id = plot.id](double t, const QPoint& at) { showContextMenu(id, t, at); });
    splitter_->addWidget(c->view);
    charts_.push_back(std::move(c));
  }
  // One time axis for the stack: its title under the last chart only (exports have their own),
  // which is that much taller (else Qt elides its tick labels).
  constexpr int kTimeTitleHeight = 20;
  for (const auto& c : charts_) {
    c->x->setTitleVisible(c == charts_.back());
    c->view->setMinimumHeight(kMinimumChartHeight + (c == charts_.back() ? kTimeTitleHeight : 0));
  }
  if (t_first < t_last) {
    full_range_ = {t_first, t_last};
    // A new trial's first charts show all of it.
    if (std::exchange(whole_range_pending_, false)) range_ = full_range_;
  }
  setTimeRange(range_.first, range_.second);
}

void SignalCharts::setTimeRange(double t0_s, double t1_s) {
  constexpr double kNarrowest_s = 0.01;
  const double width = std::clamp(t1_s - t0_s, kNarrowest_s, full_range_.second - full_range_.first);
  const double start = std::clamp(t0_s, full_range_.first, full_range_.second - width);
  range_ = {start, start + width};
  refreshAll();
}

void SignalCharts::resetTimeRange() {
  setTimeRange(full_range_.first, full_range_.second);
}

void SignalCharts::refreshAll() {
  for (auto& c : charts_) {
    niceTicks(c->x, range_.first, range_.second, 5);
    refreshLines(*c, std::max(200, c->view->width()));
  }
  alignPlotAreas();
  updateReadout();
}

void SignalCharts::alignPlotAreasSoon() {
  // Every view of the stack reports its resize: one alignment after them all.
  if (std::exchange(align_pending_, true)) return;
  QTimer::singleShot(0, this, [this] {
    align_pending_ = false;
    alignPlotAreas();
  });
}

void SignalCharts::alignPlotAreas() {
  if (exporting_) return;
  std::vector<std::pair<double, double>> natural;  // each chart's left edge and right gap
  double left = 0, right = 0;
  for (auto& c : charts_) {
    c->chart->setMargins(kChartMargins);
    c->chart->layout()->activate();
    const QRectF area = c->chart->plotArea();
    natural.emplace_back(area.left(), c->chart->size().width() - area.right());
    left = std::max(left, natural.back().first), right = std::max(right, natural.back().second);
  }
  for (std::size_t i = 0; i < charts_.size(); ++i) {
    Chart& c = *charts_[i];
    c.chart->setMargins(kChartMargins + QMargins(static_cast<int>(std::lround(left - natural[i].first)), 0,
                                                 static_cast<int>(std::lround(right - natural[i].second)), 0));
    c.chart->layout()->activate();
  }
}

const TimeChartView* SignalCharts::view(const QString& id) const {
  const auto it = std::find_if(charts_.begin(), charts_.end(), [&](const auto& c) { return c->plot->id == id; });
  return it == charts_.end() ? nullptr : (*it)->view;
}

void SignalCharts::refreshLines(Chart& c, int columns) const {
  const Plot& plot = *c.plot;
  double low = std::numeric_limits<double>::infinity(), high = -low;
  const auto fit = [&](const QList<QPointF>& points) {
    for (const QPointF& p : points) {
      if (p.x() < range_.first || p.x() > range_.second) continue;
      low = std::min(low, p.y()), high = std::max(high, p.y());
    }
  };
  // The y range fits the solid lines shown (the estimate), not the base algorithm's drift.
  const bool any_solid =
      std::any_of(plot.lines.begin(), plot.lines.end(), [](const PlotLine& l) { return l.style == Qt::SolidLine; });
  for (std::size_t i = 0; i < plot.lines.size(); ++i) {
    const PlotLine& l = plot.lines[i];
    const QList<QPointF> points = decimateForDisplay(l.t_s, l.y, range_.first, range_.second, columns);
    c.lines[i]->replace(points);
    if (c.lines[i]->isVisible() && (l.style == Qt::SolidLine || !any_solid)) fit(points);
  }
  for (std::size_t i = 0; i < plot.bands.size(); ++i) {
    const PlotBand& b = plot.bands[i];
    c.band_edges[i].first->replace(decimateForDisplay(b.t_s, b.lower, range_.first, range_.second, columns));
    c.band_edges[i].second->replace(decimateForDisplay(b.t_s, b.upper, range_.first, range_.second, columns));
  }
  if (!(low <= high)) low = -1, high = 1;
  const double margin = std::max(1e-9, 0.05 * (high - low));
  niceTicks(c.y, low - margin, high + margin, 3);
}

void SignalCharts::setCursorA(std::optional<double> t_s) {
  cursors_.a_s = t_s;
  updateReadout();
}

void SignalCharts::setCursorB(std::optional<double> t_s) {
  cursors_.b_s = t_s;
  updateReadout();
}

void SignalCharts::setTimeCursor(double t_s) {
  cursors_.time_s = t_s;
  updateCursorLabel();  // the statistics do not depend on it
  for (auto& c : charts_) c->view->viewport()->update();
  emit timeCursorChanged(t_s);
}

void SignalCharts::updateCursorLabel() {
  const double a = cursors_.a_s.value_or(range_.first), b = cursors_.b_s.value_or(range_.second);
  cursor_label_->setText(
      QString("A = %1 s, B = %2 s, Δt = %3 s%4%5")
          .arg(number(a), number(b), number(b - a))
          .arg(cursors_.a_s || cursors_.b_s ? "" : " (the visible range: set A and B from a chart's menu)")
          .arg(cursors_.time_s ? QString("; time cursor at %1 s").arg(number(*cursors_.time_s)) : QString()));
}

void SignalCharts::updateReadout() {
  updateCursorLabel();
  const double a = cursors_.a_s.value_or(range_.first), b = cursors_.b_s.value_or(range_.second);
  readout_->setRowCount(0);
  for (const auto& c : charts_) {
    for (std::size_t i = 0; i < c->plot->lines.size(); ++i) {
      if (!c->lines[i]->isVisible()) continue;
      const PlotLine& l = c->plot->lines[i];
      const LineStats s = statsOf(l, a, b);
      const int row = readout_->rowCount();
      readout_->insertRow(row);
      const QStringList cells{QString("%1 %2 (%3)").arg(c->plot->id, l.name, c->plot->unit),
                              number(s.at_a),
                              number(s.at_b),
                              number(s.at_b - s.at_a),
                              number(s.mean),
                              number(s.sd),
                              number(s.minimum),
                              number(s.maximum)};
      for (int col = 0; col < cells.size(); ++col) readout_->setItem(row, col, new QTableWidgetItem(cells[col]));
    }
  }
  for (auto& c : charts_) c->view->viewport()->update();
}

void SignalCharts::onBoundaryDragged(double from_s, double to_s, bool finished) {
  const Trial* trial = document_->trial();
  if (trial == nullptr) return;
  if (drag_start_phases_.empty()) {
    drag_start_phases_ = document_->phases();
    ++drag_serial_;
  }
  auto moved = moveBoundary(*trial, drag_start_phases_, from_s, to_s);
  if (!moved) {
    emit statusMessage(QString::fromStdString(moved.error().message));
  } else {
    // One undo step per drag: the moves of a drag share a merge id.
    constexpr int kDragMergeBase = 1000;
    document_->setManualPhases(*moved, "Move phase boundary", kDragMergeBase + drag_serial_);
  }
  if (finished) drag_start_phases_.clear();
}

void SignalCharts::showContextMenu(const QString& id, double t_s, const QPoint& global) {
  const Trial* trial = document_->trial();
  if (trial == nullptr) return;
  QMenu menu(this);
  menu.addAction(QString("Cursor A at %1 s").arg(number(t_s)), this, [this, t_s] { setCursorA(t_s); });
  menu.addAction(QString("Cursor B at %1 s").arg(number(t_s)), this, [this, t_s] { setCursorB(t_s); });
  menu.addAction("Time cursor here", this, [this, t_s] { setTimeCursor(t_s); });
  menu.addSeparator();
  const std::vector<Phase>& phases = document_->phases();
  const auto here =
      std::find_if(phases.begin(), phases.end(), [&](const Phase& p) { return t_s >= p.start_s && t_s < p.end_s; });
  const auto edit = [this](Expected<std::vector<Phase>> edited, const QString& what) {
    if (!edited) {
      emit statusMessage(QString::fromStdString(edited.error().message));
      return;
    }
    document_->setManualPhases(std::move(*edited), what);
  };
  menu.addAction("Split phase here", this, [=, this] { edit(splitPhase(*trial, phases, t_s), "Split phase"); });
  if (here != phases.end()) {
    const std::size_t index = static_cast<std::size_t>(here - phases.begin());
    menu.addAction(QString("Remove this %1 phase").arg(QString::fromStdString(std::string(phaseKindName(here->kind)))),
                   this, [=, this] { edit(removePhase(*trial, phases, index), "Remove phase"); });
    QMenu* kind = menu.addMenu("Make this phase");
    for (int k = 0; k <= static_cast<int>(PhaseKind::Handling); ++k) {
      const auto pk = static_cast<PhaseKind>(k);
      kind->addAction(QString::fromStdString(std::string(phaseKindName(pk))), this,
                      [=, this] { edit(setPhaseKind(*trial, phases, index, pk), "Relabel phase"); });
    }
  }
  menu.addAction("Phases back to detection", document_, &TrialDocument::resetPhases);
  menu.addSeparator();
  menu.addAction("Reset zoom", this, &SignalCharts::resetTimeRange);
  menu.addAction(QString("Hide the %1 chart").arg(id), this, [this, id] { setPlotShown(id, false); });
  menu.exec(global);
}

namespace {

/// What cutToPlotArea changed beyond what refreshLines draws again: the later runs of lines that
/// leave the area and come back, as series of their own, and the markers as they were.
struct CutForExport {
  std::vector<QLineSeries*> runs;
  std::vector<std::pair<QScatterSeries*, QList<QPointF>>> markers;
};

/// Cuts the chart's lines, bands and markers to its axes' ranges in their data, for an SVG (Qt
/// 6.4's writer ignores the plot area's clip, and drew a zoomed chart's lines across its axes).
CutForExport cutToPlotArea(QChart* chart, QValueAxis* x, QValueAxis* y, const std::vector<QLineSeries*>& lines,
                           const std::vector<std::pair<QLineSeries*, QLineSeries*>>& band_edges,
                           const std::vector<QScatterSeries*>& markers) {
  const QRectF area(QPointF(x->min(), y->min()), QPointF(x->max(), y->max()));
  CutForExport cut;
  for (QLineSeries* line : lines) {
    if (!line->isVisible()) continue;
    const std::vector<QList<QPointF>> runs = runsWithin(line->points(), area);
    line->replace(runs.empty() ? QList<QPointF>{} : runs.front());
    for (std::size_t i = 1; i < runs.size(); ++i) {
      auto* run = new QLineSeries;
      run->setPen(line->pen());
      run->replace(runs[i]);
      chart->addSeries(run);
      run->attachAxis(x);
      run->attachAxis(y);
      for (QLegendMarker* m : chart->legend()->markers(run)) m->setVisible(false);
      cut.runs.push_back(run);
    }
  }
  for (const auto& [lower, upper] : band_edges) {
    lower->replace(clampedInto(lower->points(), area));
    upper->replace(clampedInto(upper->points(), area));
  }
  for (QScatterSeries* m : markers) {
    if (m == nullptr) continue;
    cut.markers.emplace_back(m, m->points());
    QList<QPointF> inside;
    for (const QPointF& p : m->points())
      if (area.contains(p)) inside.push_back(p);
    m->replace(inside);
  }
  return cut;
}

/// Undoes what refreshLines does not.
void restore(QChart* chart, const CutForExport& cut) {
  for (QLineSeries* run : cut.runs) {
    chart->removeSeries(run);
    delete run;
  }
  for (const auto& [series, points] : cut.markers) series->replace(points);
}

}  // namespace

QString SignalCharts::exportPlot(const QString& id, const QString& path, QSize pixels, int dpi,
                                 bool with_cursors) const {
  const auto it = std::find_if(charts_.begin(), charts_.end(), [&](const auto& c) { return c->plot->id == id; });
  if (it == charts_.end()) return id + ": no such chart shown";
  if (pixels.width() < 100 || pixels.height() < 60 || dpi < 30) return "export: size or DPI too small";
  Chart& c = **it;
  // The chart is laid out at the target's size in points (1/96 inch on screen): fonts and lines
  // keep their size whatever the resolution, and lines are decimated for the target's columns.
  constexpr double kScreenDpi = 96;
  const double scale = dpi / kScreenDpi;
  const QSize logical(static_cast<int>(pixels.width() / scale), static_cast<int>(pixels.height() / scale));
  const QSize on_screen = c.view->size();
  const auto resizeNow = [&c](const QSize& to) {
    const QSize from = c.view->size();
    c.view->resize(to);
    // A hidden view (a closed dock) defers its resize event: the chart must be laid out now.
    QResizeEvent event(to, from);
    QCoreApplication::sendEvent(c.view, &event);
  };
  // On its own: the margins that align it with the stack's other charts are not wanted here
  // (they come back with its screen size).
  exporting_ = true;
  c.chart->setMargins(kChartMargins);
  const bool time_title = c.x->isTitleVisible();
  c.x->setTitleVisible(true);
  c.view->setCursorsShown(with_cursors);
  resizeNow(logical);
  refreshLines(c, pixels.width());
  const QString suffix = QFileInfo(path).suffix().toLower();
  const auto draw = [&](QPainter& painter, const QRectF& target) { c.view->render(&painter, target, c.view->rect()); };
  QString error;
  if (suffix == "png") {
    QImage image(pixels, QImage::Format_ARGB32);
    image.fill(Qt::white);
    image.setDotsPerMeterX(static_cast<int>(dpi / 0.0254));
    image.setDotsPerMeterY(static_cast<int>(dpi / 0.0254));
    QPainter painter(&image);
    draw(painter, QRectF(QPointF(0, 0), QSizeF(pixels)));
    painter.end();
    if (!image.save(path)) error = path + ": cannot write the PNG";
  } else if (suffix == "svg") {
    QSvgGenerator svg;
    svg.setFileName(path);
    svg.setSize(logical);
    svg.setViewBox(QRect(QPoint(0, 0), logical));
    svg.setResolution(static_cast<int>(kScreenDpi));
    svg.setTitle(c.plot->title);
    const CutForExport cut = cutToPlotArea(c.chart, c.x, c.y, c.lines, c.band_edges, {c.accepted, c.rejected});
    QPainter painter;
    if (!painter.begin(&svg)) {
      error = path + ": cannot write the SVG";
    } else {
      draw(painter, QRectF(QPointF(0, 0), QSizeF(logical)));
    }
    painter.end();
    restore(c.chart, cut);
  } else if (suffix == "pdf") {
    QPdfWriter pdf(path);
    pdf.setTitle(c.plot->title);
    pdf.setCreator("imutrace");
    pdf.setResolution(dpi);
    pdf.setPageMargins(QMarginsF(0, 0, 0, 0));
    pdf.setPageSize(
        QPageSize(QSizeF(pixels.width() * 25.4 / dpi, pixels.height() * 25.4 / dpi), QPageSize::Millimeter));
    QPainter painter;
    if (!painter.begin(&pdf)) {
      error = path + ": cannot write the PDF";
    } else {
      draw(painter, QRectF(painter.viewport()));
    }
  } else {
    error = path + ": export to .png, .svg or .pdf";
  }
  c.view->setCursorsShown(true);
  c.x->setTitleVisible(time_title);
  exporting_ = false;
  resizeNow(on_screen);
  refreshLines(c, std::max(200, on_screen.width()));
  return error;
}

}  // namespace imutrace::ui
