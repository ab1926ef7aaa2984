// The workbench on the bundled simulated pipe trial, offscreen: processing in the background,
// phases edited (and undone) and used by processing, a slider that changes the result, exports
// in every format, save and autosave recovery. The 3D view is test_vtk_view's (it needs GL).
#include <QAbstractSeries>
#include <QApplication>
#include <QChart>
#include <QCheckBox>
#include <QDir>
#include <QDockWidget>
#include <QHeaderView>
#include <QImage>
#include <QLabel>
#include <QLegend>
#include <QLineEdit>
#include <QMenu>
#include <QPainter>
#include <QPdfWriter>
#include <QPushButton>
#include <QSettings>
#include <QSignalSpy>
#include <QSlider>
#include <QStandardPaths>
#include <QStatusBar>
#include <QSvgRenderer>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QWheelEvent>
#include <QXYSeries>
#include <QXmlStreamReader>
#include <filesystem>
#include <fstream>
#include <set>

#include "imutrace/conventions.hpp"
#include "imutrace/io/simulation_files.hpp"
#include "imutrace/io/trial_file.hpp"
#include "imutrace/nav/device_models.hpp"
#include "imutrace/phases/phase_edits.hpp"
#include "imutrace/sim/simulator.hpp"
#include "imutrace/ui/calibration_panel.hpp"
#include "imutrace/ui/decimation.hpp"
#include "imutrace/ui/filter_panel.hpp"
#include "imutrace/ui/main_window.hpp"
#include "imutrace/ui/phase_panel.hpp"
#include "imutrace/ui/plot_clipping.hpp"
#include "imutrace/ui/results_panel.hpp"
#include "imutrace/ui/signal_charts.hpp"
#include "imutrace/ui/study_panel.hpp"
#include "imutrace/ui/trial_document.hpp"
#include "workbench_support.hpp"

using namespace imutrace;
using imutrace::ui::MainWindow;

namespace {

/// A copy of the sample, so saving never touches the repository's files.
QString sampleCopy(const QTemporaryDir& dir) {
  const std::filesystem::path from = std::filesystem::path(IMUTRACE_SAMPLES_DIR) / "simulated-pipe";
  std::filesystem::copy(from, dir.path().toStdString(), std::filesystem::copy_options::recursive);
  return dir.filePath("trial.json");
}

const Phase& phaseOf(const std::vector<Phase>& phases, PhaseKind kind) {
  for (const Phase& p : phases)
    if (p.kind == kind) return p;
  qFatal("no such phase");
}

enum class Shown { No, Yes };

/// The workbench on a copy of the sample (its folder removed at the end).
struct Workbench {
  QTemporaryDir dir;
  MainWindow window;
  explicit Workbench(Shown shown) {
    window.setInteractive(false);
    if (shown == Shown::Yes) {
      window.resize(1600, 1000);
      window.show();
    }
    if (const QString error = test::openAndWait(window, {sampleCopy(dir)}); !error.isEmpty())
      qFatal("%s", qPrintable(error));
  }
};

int lines(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return -1;
  return static_cast<int>(f.readAll().count('\n'));
}

}  // namespace

class TestWorkbench : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

  void aLineIsCutToThePlotAreaWhereItLeavesIt() {
    const QRectF area(QPointF(0, 0), QPointF(10, 1));  // x 0..10, y 0..1
    // Out through the top at x = 2.5, back in at 7.5, to the end: two runs, cut at the edge.
    const QList<QPointF> arch{{0, 0.5}, {5, 1.5}, {10, 0.5}};
    const auto runs = ui::runsWithin(arch, area);
    QCOMPARE(runs.size(), std::size_t{2});
    QCOMPARE(runs[0], (QList<QPointF>{{0, 0.5}, {2.5, 1}}));
    QCOMPARE(runs[1], (QList<QPointF>{{7.5, 1}, {10, 0.5}}));
    // Wholly outside: nothing; wholly inside: itself, one run.
    QVERIFY(ui::runsWithin({{1, 2}, {9, 3}}, area).empty());
    const QList<QPointF> inside{{9.56, 0.95}, {0.57, 0.08}, {3, 0.9}};  // one run, its own points
    QCOMPARE(ui::runsWithin(inside, area), (std::vector<QList<QPointF>>{inside}));
    // Across the area from below left to above right: the part between the edges.
    QCOMPARE(ui::runsWithin({{-5, -0.5}, {15, 1.5}}, area), (std::vector<QList<QPointF>>{{{0, 0}, {10, 1}}}));
    // A band's edge is held at the border.
    QCOMPARE(ui::clampedInto({{-1, 2}, {5, -3}}, area), (QList<QPointF>{{0, 1}, {5, 0}}));
  }

  void decimationKeepsEveryExtremeInFewPoints() {
    // One hour at 100 Hz, a spike in the middle: 1000 columns draw it in at most 4002 points.
    std::vector<double> t(360'000), y(t.size());
    for (std::size_t k = 0; k < t.size(); ++k) t[k] = 0.01 * static_cast<double>(k), y[k] = std::sin(t[k]);
    y[180'001] = 50;
    y[90'000] = -7;
    const QList<QPointF> points = ui::decimateForDisplay(t, y, 0, 3600, 1000);
    QVERIFY(points.size() <= 4002);
    QVERIFY(points.size() > 2000);
    double high = -1e9, low = 1e9;
    for (const QPointF& p : points) high = std::max(high, p.y()), low = std::min(low, p.y());
    QCOMPARE(high, 50.0);
    QCOMPARE(low, -7.0);
    for (qsizetype i = 1; i < points.size(); ++i) QVERIFY(points[i].x() > points[i - 1].x());
    // A short range comes back whole, with one sample beyond each end.
    const QList<QPointF> whole = ui::decimateForDisplay(t, y, 10, 11, 1000);
    QCOMPARE(whole.size(), 103);
    QCOMPARE(whole.front().x(), 9.99);
  }

  void opensTheSampleProcessesItAndChartsIt() {
    Workbench bench(Shown::Yes);
    MainWindow& window = bench.window;
    test::waitForProcessing(window.document());
    const auto result = window.document().result();
    QVERIFY2(result, qPrintable(window.document().processingError()));
    QVERIFY(result->estimate.has_value());
    const std::vector<QString> available = window.charts().availablePlots();
    QCOMPARE(available.size(), std::size_t{7});  // the three sensors, magnets, acceleration, velocity, position
    const ui::Plot* position = window.charts().plot("position");
    QVERIFY(position != nullptr);
    QCOMPARE(position->bands.size(), std::size_t{3});
    QCOMPARE(window.charts().plot("velocity")->bands.size(), std::size_t{3});
    // A band is the estimate ± its σ.
    const std::size_t k = result->final_sample;
    QCOMPARE(position->bands[1].upper[k] - position->lines[1].y[k], result->estimate->sigma_position_m[k].y());
    // The chart's data are the estimate's, every sample to the trial's end.
    QCOMPARE(position->lines[1].y.size(), result->final_sample + 1);
    QCOMPARE(position->lines[1].y.back(), result->estimate->states[result->final_sample].p_global_m.y());
    const ui::Plot* magnets = window.charts().plot("magnets");
    QVERIFY(magnets != nullptr && !magnets->markers.empty());
  }

  void theStackedChartsShareTheirPlotAreasEdgesAndLegendsFit() {
    Workbench bench(Shown::Yes);
    MainWindow& window = bench.window;
    test::waitForProcessing(window.document());
    ui::SignalCharts& charts = window.charts();
    charts.setPlotShown("magnets", true);
    charts.setPlotShown("acceleration", true);
    QCoreApplication::processEvents();
    // The spread, in pixels of the views, of the plot areas' left and right edges down the stack.
    const auto spread = [&] {
      double left_low = 1e9, left_high = -1e9, right_low = 1e9, right_high = -1e9;
      for (const QString& id : charts.shownPlots()) {
        const ui::TimeChartView* v = charts.view(id);
        const QRectF area = v->chart()->plotArea();
        const double left = v->mapFromScene(v->chart()->mapToScene(area.topLeft())).x();
        const double right = v->mapFromScene(v->chart()->mapToScene(area.topRight())).x();
        left_low = std::min(left_low, left), left_high = std::max(left_high, left);
        right_low = std::min(right_low, right), right_high = std::max(right_high, right);
      }
      return std::max(left_high - left_low, right_high - right_low);
    };
    QCOMPARE(charts.shownPlots().size(), std::size_t{6});
    QVERIFY2(spread() <= 1.0, qPrintable(QString::number(spread())));
    // Their axis labels differ in width (accelerations in tens, positions in thousandths): the
    // margins took up the difference.
    std::set<int> margins;
    for (const QString& id : charts.shownPlots()) margins.insert(charts.view(id)->chart()->margins().left());
    QVERIFY(margins.size() > 1);
    charts.setTimeRange(8.2, 8.9);  // new ticks, new label widths
    QVERIFY2(spread() <= 1.0, qPrintable(QString::number(spread())));
    window.resize(1100, 700);
    QCoreApplication::processEvents();
    QVERIFY2(spread() <= 1.0, qPrintable(QString::number(spread())));
    // Every legend has the size its entries ask for, above its plot area.
    for (const QString& id : charts.shownPlots()) {
      const QChart* chart = charts.view(id)->chart();
      const QLegend* legend = chart->legend();
      const QSizeF wanted = legend->effectiveSizeHint(Qt::PreferredSize);
      QVERIFY2(legend->geometry().width() >= wanted.width() - 1 && legend->geometry().height() >= wanted.height() - 1,
               qPrintable(QString("%1: %2 of %3").arg(id).arg(legend->geometry().width()).arg(wanted.width())));
      QVERIFY2(legend->geometry().bottom() <= chart->plotArea().top() + 1, qPrintable(id));
    }
  }

  void magnetLabelsNeverOverlapAndTheTimeCursorSaysItsTime() {
    Workbench bench(Shown::Yes);
    MainWindow& window = bench.window;
    test::waitForProcessing(window.document());
    ui::SignalCharts& charts = window.charts();
    charts.setPlotShown("magnets", true);
    QCoreApplication::processEvents();
    const ui::TimeChartView* view = charts.view("magnets");
    const std::vector<ui::PlotMarker>& markers = charts.plot("magnets")->markers;
    const auto check = [&] {
      const auto placed = view->placeMarkerLabels();
      const QRectF plot = view->chart()->mapToScene(view->chart()->plotArea()).boundingRect();
      for (std::size_t i = 0; i < placed.size(); ++i) {
        if (!plot.contains(placed[i].rect)) return -1;
        for (std::size_t j = i + 1; j < placed.size(); ++j)
          if (placed[i].rect.intersects(placed[j].rect)) return -1;
      }
      return static_cast<int>(placed.size());
    };
    const int whole = check();
    charts.setTimeRange(markers.front().t_s - 0.05, markers.back().t_s + 0.05);
    const int zoomed = check();
    qInfo("%zu passes; labels placed: %d over the whole trial, %d zoomed onto the passes", markers.size(), whole,
          zoomed);
    QVERIFY(whole >= 0 && zoomed >= 0);  // none overlaps another or leaves the plot
    QVERIFY(zoomed >= whole && zoomed >= 1);
    charts.setTimeCursor(8.7);
    auto* readout = charts.findChild<QLabel*>("cursor-readout");
    QVERIFY(readout != nullptr);
    QVERIFY2(readout->text().contains("time cursor at 8.7 s"), qPrintable(readout->text()));
  }

  void exportsLeaveTheCursorsOutUnlessAsked() {
    QTemporaryDir out;
    Workbench bench(Shown::Yes);
    MainWindow& window = bench.window;
    test::waitForProcessing(window.document());
    ui::SignalCharts& charts = window.charts();
    const auto exported = [&](const QString& name, bool with_cursors) {
      const QString path = out.filePath(name + ".png");
      const QString error = charts.exportPlot("position", path, QSize(1200, 500), 150, with_cursors);
      return error.isEmpty() ? QImage(path) : QImage();
    };
    const QImage none = exported("none", false);
    QVERIFY(!none.isNull());
    charts.setTimeCursor(9.0);
    charts.setCursorA(8.0);
    QVERIFY(exported("left-out", false) == none);
    QVERIFY(exported("asked-for", true) != none);
  }

  void theDefaultsAreADevicesDatasheet() {
    Workbench bench(Shown::No);
    MainWindow& window = bench.window;
    ui::TrialDocument& doc = window.document();
    auto* defaults = window.filterPanel().findChild<QPushButton*>("defaults");
    QVERIFY(defaults != nullptr && defaults->menu() != nullptr);
    const QList<QAction*> devices = defaults->menu()->actions();
    QCOMPARE(devices.size(), static_cast<qsizetype>(nav::deviceModels().size()));
    QCOMPARE(devices.at(1)->text(), QString("InvenSense MPU-6050"));
    devices.at(1)->trigger();
    QCOMPARE(doc.edits().settings.uncalibrated_accel_matrix_sigma, 0.03);
    QCOMPARE(doc.undoStack()->undoText(), QString("Filter settings: the InvenSense MPU-6050's datasheet"));
    devices.at(0)->trigger();
    QCOMPARE(doc.edits().settings.uncalibrated_accel_matrix_sigma,
             nav::FilterSettings{}.uncalibrated_accel_matrix_sigma);
  }

  void aValueTypedOutOfRangeSaysWhyAndShowsTheOneInEffect() {
    // A validator kept "-5" (then "5", or an unfinished "1e") in the box without a word, another
    // value in effect. Typed as a user types them.
    Workbench bench(Shown::No);
    MainWindow& window = bench.window;
    QLineEdit* box = window.filterPanel().valueBox("accel_noise_density_mps2_per_rthz");
    QVERIFY(box != nullptr);
    const QString in_effect = box->text();
    for (const QString& typed : {QString("-5"), QString("5"), QString("1e")}) {
      box->selectAll();
      QTest::keyClicks(box, typed);
      QTest::keyClick(box, Qt::Key_Return);
      QCOMPARE(box->text(), in_effect);
      const QString said = window.statusBar()->currentMessage();
      QVERIFY2(said.contains("kept"), qPrintable(said));
      if (typed != "1e") QVERIFY2(said.contains("expected a value in [1e-05, 0.1]"), qPrintable(said));
    }
    QVERIFY(!window.document().isModified());
    box->selectAll();
    QTest::keyClicks(box, "0.01");
    QTest::keyClick(box, Qt::Key_Return);
    QCOMPARE(window.document().edits().settings.accel_noise_density_mps2_per_rthz, 0.01);
  }

  void aPhaseEndTypedBeforeItsStartSaysWhereItWent() {
    // Clamped to the shortest phase without a word, the boundary was not where it was typed.
    Workbench bench(Shown::No);
    MainWindow& window = bench.window;
    auto* panel = window.findChild<ui::PhasePanel*>();
    auto* table = panel->findChild<QTableWidget*>();
    QSignalSpy said(panel, &ui::PhasePanel::statusMessage);
    const std::vector<Phase>& phases = window.document().phases();
    int row = 0;
    while (phases[static_cast<std::size_t>(row)].kind != PhaseKind::Dynamic) ++row;
    const double start_s = phases[static_cast<std::size_t>(row)].start_s;
    table->item(row, 2)->setText(QString::number(start_s - 1.0));
    QVERIFY(said.wait(1000));  // the edit is queued
    const QString message = said.takeFirst().at(0).toString();
    QVERIFY2(message.startsWith("the boundary went to"), qPrintable(message));
    QVERIFY(std::abs(window.document().phases()[static_cast<std::size_t>(row)].end_s - (start_s + kShortestPhase_s)) <
            1e-9);
    // So short a motion breaks the filter; undone, its message leaves the status bar with it.
    test::waitForProcessing(window.document());
    const QString failure = window.document().processingError();
    QVERIFY(!failure.isEmpty());
    QCOMPARE(window.statusBar()->currentMessage(), failure);
    window.document().undoStack()->undo();
    test::waitForProcessing(window.document());
    QVERIFY(window.document().processingError().isEmpty());
    QVERIFY(window.statusBar()->currentMessage() != failure);
  }

  void undoTextsAndSwitchesSpeakWords() {
    Workbench bench(Shown::No);
    MainWindow& window = bench.window;
    ui::TrialDocument& doc = window.document();
    QSlider* slider = window.filterPanel().slider("zero_velocity_sigma_mps");
    slider->setValue(slider->value() + 50);
    QCOMPARE(doc.undoStack()->undoText(), QString("Change zero-velocity σ"));
    auto* magnets = window.filterPanel().findChild<QCheckBox*>("switch-use_magnets");
    QVERIFY(magnets != nullptr);
    const bool was = magnets->isChecked();
    magnets->setChecked(!was);
    QCOMPARE(doc.undoStack()->undoText(), QString(was ? "Switch off: magnet fixes" : "Switch on: magnet fixes"));
    // A distance of 0 to 1 m is a slider, not a switch; no label reads like a file's 0/1.
    QVERIFY(window.filterPanel().slider("magnet_offset_m") != nullptr);
    QVERIFY(window.filterPanel().findChild<QCheckBox*>("switch-magnet_offset_m") == nullptr);
    for (const QLabel* label : window.filterPanel().findChildren<QLabel*>())
      QVERIFY2(!label->text().contains("0/1"), qPrintable(label->text()));
  }

  void aQuaternionOnlyRecordingPlotsItsQuaternionAndSaysWhyItIsNotProcessed() {
    // A board streaming only its fusion's quaternion: nothing to integrate, everything to see.
    QTemporaryDir dir;
    const auto simulation = sim::simulate("rail-straight", 21, {{"fusion", 1}, {"round_trip", 0}});
    QVERIFY(simulation.ok() && !sim::writeSimulation(*simulation, dir.path().toStdString()));
    const QStringList quaternion = QDir(dir.path()).entryList({"*Quaternion*.csv"});
    QCOMPARE(quaternion.size(), 1);
    MainWindow window;
    window.setInteractive(false);
    QCOMPARE(test::openAndWait(window, {dir.filePath(quaternion.front())}), QString());
    test::waitForProcessing(window.document());
    QVERIFY(window.document().result() == nullptr);
    QVERIFY2(window.document().processingError().contains("accelerometer"),
             qPrintable(window.document().processingError()));
    const ui::Plot* plot = window.charts().plot("quaternion");
    QVERIFY(plot != nullptr);
    QCOMPARE(plot->lines.size(), std::size_t{4});
    QCOMPARE(plot->lines.front().name, QString("w"));
    QCOMPARE(plot->lines.front().y.size(), simulation->truth.size());
    QVERIFY(std::find(window.charts().shownPlots().begin(), window.charts().shownPlots().end(),
                      QString("quaternion")) != window.charts().shownPlots().end());
  }

  void aFusionRecordingShowsTheBoardsSolutionBesideTheFilters() {
    QTemporaryDir dir;
    const auto simulation = sim::simulate("rail-straight", 22, {{"fusion", 1}, {"round_trip", 0}});
    QVERIFY(simulation.ok() && !sim::writeSimulation(*simulation, dir.path().toStdString()));
    MainWindow window;
    window.setInteractive(false);
    QCOMPARE(test::openAndWait(window, {dir.filePath("trial.json")}), QString());
    test::waitForProcessing(window.document());
    const auto result = window.document().result();
    QVERIFY2(result && result->estimate && result->device_fusion, qPrintable(window.document().processingError()));
    const ui::Plot* position = window.charts().plot("position");
    const auto fusion_lines = std::count_if(position->lines.begin(), position->lines.end(),
                                            [](const ui::PlotLine& l) { return l.name.endsWith(" fusion"); });
    QCOMPARE(fusion_lines, 3);
    QCOMPARE(position->bands.size(), std::size_t{3});  // the estimate's σ; the board's has none
    const ui::Plot* attitude = window.charts().plot("attitude-difference");
    QVERIFY(attitude != nullptr && attitude->lines.size() == 2);
    QVERIFY(window.charts().plot("linear-acceleration") != nullptr);
    QVERIFY(window.charts().plot("corrected-acceleration") != nullptr);
  }

  void aReferenceRunIsProcessedOncePerTrialFile() {
    // The magnets' places from a reference run (a whole trial to process) are found at the first
    // run and kept: a slider's move reprocesses the trial, not its reference run, which here is
    // deleted after the first run.
    QTemporaryDir dir;
    const std::filesystem::path root = dir.path().toStdString();
    const auto reference = sim::simulate("rail-straight", 51, {{"round_trip", 0}});
    const auto trial = sim::simulate("rail-straight", 52, {{"round_trip", 0}});
    QVERIFY(reference.ok() && trial.ok());
    QVERIFY(!sim::writeSimulation(*reference, (root / "reference").string()));
    QVERIFY(!sim::writeSimulation(*trial, (root / "trial").string()));
    auto file = loadTrialFile((root / "trial" / "trial.json").string());
    QVERIFY(file.ok());
    file->landmark_distances_m.clear();
    file->reference_run = ReferenceRun{root / "reference" / "trial.json", reference->parameters.at("speed_mps"), 0.0};
    QVERIFY(!saveTrialFile(*file, file->location));
    MainWindow window;
    window.setInteractive(false);
    QCOMPARE(test::openAndWait(window, {QString::fromStdString(file->location.string())}), QString());
    ui::TrialDocument& doc = window.document();
    test::waitForProcessing(doc);
    const auto fromReference = [&] {
      const auto result = doc.result();
      return result && std::any_of(result->notes.begin(), result->notes.end(), [](const std::string& n) {
               return n.find("landmarks from the reference run") != std::string::npos;
             });
    };
    QVERIFY2(fromReference(), qPrintable(doc.processingError()));
    const auto before = doc.result();
    std::filesystem::remove_all(root / "reference");
    QSlider* slider = window.filterPanel().slider("magnet_sigma_m");
    slider->setValue(slider->value() + 5);
    test::waitForProcessing(doc);
    QVERIFY2(doc.result() != before && fromReference(), qPrintable(doc.processingError()));
  }

  void aFailedRunIsShownAsAFailureBesideTheLastGoodResult() {
    Workbench bench(Shown::No);
    MainWindow& window = bench.window;
    ui::TrialDocument& doc = window.document();
    test::waitForProcessing(doc);
    const auto good = doc.result();
    QVERIFY(good);
    // No prior static phase: nothing to align the attitude with, processing fails.
    auto relabelled = setPhaseKind(*doc.trial(), doc.phases(), 0, PhaseKind::Dynamic);
    QVERIFY(relabelled.ok());
    doc.setManualPhases(*relabelled, "Relabel phase");
    test::waitForProcessing(doc);
    QVERIFY(doc.result() == nullptr);
    QVERIFY(!doc.processingError().isEmpty());
    QCOMPARE(doc.staleResult(), good);
    const QString text = window.resultsPanel().text();
    QVERIFY2(text.startsWith("Processing failed: " + doc.processingError()), qPrintable(text));
    QVERIFY(text.contains("The last good result"));
    // The charts keep the last good result's lines rather than going blank.
    QVERIFY(window.charts().plot("position") != nullptr);
    doc.undoStack()->undo();
    test::waitForProcessing(doc);
    QVERIFY(doc.result() != nullptr && doc.staleResult() == nullptr);
    QVERIFY(!window.resultsPanel().text().contains("failed"));
    // Each row names its unit first: a narrow panel cuts the table's right side.
    QVERIFY(window.resultsPanel().text().contains("Final position (mm)"));
  }

  void aStretchAfterTheTrialsEndDoesNotSetTheChartsScale() {
    // The sit-to-stand sample with its first pause set by hand as the rest at the trial's end:
    // two minutes of handling after it, which the estimate does not follow.
    MainWindow window;
    QVERIFY(
        test::openAndWait(window, {QString(IMUTRACE_SAMPLES_DIR) + "/classyglass-sit-to-stand/trial.json"}).isEmpty());
    ui::TrialDocument& doc = window.document();
    test::waitForProcessing(doc);
    std::vector<Phase> phases(4);
    const PhaseKind kinds[] = {PhaseKind::PriorStatic, PhaseKind::Dynamic, PhaseKind::PosteriorStatic,
                               PhaseKind::Handling};
    const double bounds[] = {0.0, 1.42, 3.35, 8.3, doc.trial()->specificForce()->time_s.back()};
    for (std::size_t i = 0; i < phases.size(); ++i) {
      phases[i].kind = kinds[i];
      phases[i].start_s = bounds[i];
      phases[i].end_s = bounds[i + 1];
    }
    doc.setManualPhases(phases, "Set phases");
    test::waitForProcessing(doc);
    const auto result = doc.result();
    QVERIFY2(result, qPrintable(doc.processingError()));
    QVERIFY(result->final_sample + 100 < result->baseline.size());
    const ui::Plot* position = window.charts().plot("position");
    QVERIFY(position != nullptr);
    for (const ui::PlotLine& line : position->lines) {
      QCOMPARE(line.t_s.back(), result->baseline.time_s[result->final_sample]);
      for (const double y : line.y) QVERIFY2(std::abs(y) < 50, qPrintable(line.name));
    }
  }

  void aMovedBoundaryIsWhatProcessingUsesAndUndoRestoresIt() {
    Workbench bench(Shown::No);
    MainWindow& window = bench.window;
    ui::TrialDocument& doc = window.document();
    test::waitForProcessing(doc);
    const auto before = doc.result();
    QVERIFY(before);
    const Phase prior = phaseOf(before->phases, PhaseKind::PriorStatic);
    // Two seconds of rest become motion: its heading comes from where the IMU starts to move.
    auto moved = moveBoundary(*doc.trial(), doc.phases(), prior.end_s, prior.end_s - 2.0);
    QVERIFY(moved.ok());
    doc.setManualPhases(*moved, "Move phase boundary");
    QVERIFY(doc.isModified());
    test::waitForProcessing(doc);
    const auto after = doc.result();
    QVERIFY2(after && after != before, qPrintable(doc.processingError()));
    const Phase moved_prior = phaseOf(after->phases, PhaseKind::PriorStatic);
    QCOMPARE(moved_prior.end_s, prior.end_s - 2.0);
    // The heading still comes from where the IMU starts to move.
    QVERIFY(before->heading_correction_rad && after->heading_correction_rad);
    QVERIFY2(
        std::abs(*after->heading_correction_rad - *before->heading_correction_rad) < 0.2 * kDegree_rad,
        qPrintable(
            QString("%1 against %2 rad").arg(*after->heading_correction_rad).arg(*before->heading_correction_rad)));
    QVERIFY(moved_prior.manual);
    QVERIFY(after->motion_start_sample < before->motion_start_sample);
    // The phase table shows the moved phase as set by hand.
    doc.undoStack()->undo();
    QVERIFY(!doc.isModified());
    test::waitForProcessing(doc);
    const auto undone = doc.result();
    QCOMPARE(phaseOf(undone->phases, PhaseKind::PriorStatic).end_s, prior.end_s);
    QCOMPARE(undone->motion_start_sample, before->motion_start_sample);
    QCOMPARE(undone->final_position_m->value, before->final_position_m->value);
  }

  void aBoundaryDraggedOnAChartIsOneUndoStep() {
    Workbench bench(Shown::Yes);
    MainWindow& window = bench.window;
    ui::TrialDocument& doc = window.document();
    test::waitForProcessing(doc);
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    auto* view = window.charts().findChild<ui::TimeChartView*>();
    QVERIFY(view != nullptr);
    QTRY_VERIFY(view->width() > 300);  // the charts made with the result are laid out
    const double boundary = phaseOf(doc.phases(), PhaseKind::PriorStatic).end_s;
    const int y = view->height() / 2;
    const int x = static_cast<int>(std::lround(view->xOf(boundary)));
    QTest::mousePress(view->viewport(), Qt::LeftButton, {}, QPoint(x, y));
    for (int dx = 5; dx <= 40; dx += 5) QTest::mouseMove(view->viewport(), QPoint(x - dx, y));
    QTest::mouseRelease(view->viewport(), Qt::LeftButton, {}, QPoint(x - 40, y));
    const double moved_to = phaseOf(doc.phases(), PhaseKind::PriorStatic).end_s;
    QVERIFY2(moved_to < boundary - 0.1, qPrintable(QString("%1 -> %2").arg(boundary).arg(moved_to)));
    QCOMPARE(std::abs(moved_to - view->timeAt(x - 40)) < 0.05, true);
    QCOMPARE(doc.undoStack()->count(), 1);  // the moves merged
    doc.undoStack()->undo();
    QCOMPARE(phaseOf(doc.phases(), PhaseKind::PriorStatic).end_s, boundary);
  }

  void aLegendEntryHidesItsLineAndLeavesTheTimeCursor() {
    Workbench bench(Shown::Yes);
    MainWindow& window = bench.window;
    test::waitForProcessing(window.document());
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    ui::SignalCharts& charts = window.charts();
    auto* view = const_cast<ui::TimeChartView*>(charts.view("accelerometer"));
    QVERIFY(view != nullptr);
    QTRY_VERIFY(view->width() > 300);
    QSignalSpy cursor(&charts, &ui::SignalCharts::timeCursorChanged);
    const QLegend* legend = view->chart()->legend();
    const QRect on_view = view->mapFromScene(legend->mapRectToScene(legend->boundingRect())).boundingRect();
    // Across the legend's row until a line hides.
    const auto hidden = [&] {
      const auto series = view->chart()->series();
      return std::count_if(series.begin(), series.end(), [](const QAbstractSeries* s) { return !s->isVisible(); });
    };
    const auto before = hidden();
    for (int x = on_view.left() + 2; x < on_view.right() && hidden() == before; x += 4)
      QTest::mouseClick(view->viewport(), Qt::LeftButton, {}, QPoint(x, on_view.center().y()));
    QCOMPARE(hidden(), before + 1);
    QCOMPARE(cursor.count(), 0);
  }

  void aSliderChangesTheResult() {
    Workbench bench(Shown::No);
    MainWindow& window = bench.window;
    ui::TrialDocument& doc = window.document();
    test::waitForProcessing(doc);
    const auto before = doc.result();
    QSlider* slider = window.filterPanel().slider("exit_sigma_m");
    QVERIFY(slider != nullptr);
    QVERIFY(window.filterPanel().slider("use_exit") == nullptr);  // a switch
    slider->setValue(slider->maximum());                          // 1 m: the exit says almost nothing
    QCOMPARE(doc.edits().settings.exit_sigma_m, 1.0);
    test::waitForProcessing(doc);
    const auto after = doc.result();
    QVERIFY(after != before);
    QCOMPARE(after->settings.exit_sigma_m, 1.0);
    // With its exit fix weakened the exit's position along the pipe is less certain (the magnet
    // passes before it still hold it), and moves.
    QVERIFY(after->exit_position_m->value.y() != before->exit_position_m->value.y());
    QVERIFY2(
        after->exit_position_m->sigma.y() > 1.03 * before->exit_position_m->sigma.y(),
        qPrintable(QString("%1 vs %2").arg(after->exit_position_m->sigma.y()).arg(before->exit_position_m->sigma.y())));
    doc.setSolution(ui::Solution::Baseline);
    test::waitForProcessing(doc);
    QVERIFY(!doc.result()->estimate.has_value());
    // The wheel turned to scroll the panel passes over a slider without focus.
    QSlider* passed = window.filterPanel().slider("zero_velocity_sigma_mps");
    const int at = passed->value();
    QWheelEvent wheel(QPointF(5, 5), passed->mapToGlobal(QPointF(5, 5)), {}, QPoint(0, 120), Qt::NoButton,
                      Qt::NoModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(passed, &wheel);
    QVERIFY(!passed->hasFocus());
    QCOMPARE(passed->value(), at);
  }

  void processingAndImportCanBeCancelled() {
    QTemporaryDir dir;
    ui::TrialDocument doc;
    QVERIFY(doc.open({sampleCopy(dir)}).isEmpty());
    test::waitForProcessing(doc);
    const auto before = doc.result();
    QVERIFY(before);
    nav::FilterSettings s = doc.edits().settings;
    s.magnet_sigma_m = 0.01;
    doc.setSettings(s, "Set magnet_sigma_m");
    QVERIFY(doc.isProcessing());
    doc.cancelProcessing();
    QVERIFY(!doc.isProcessing());
    test::waitForProcessing(doc);
    QCOMPARE(doc.result(), before);  // the previous inputs' result stays, said to be so
    QVERIFY(doc.processingError().startsWith("processing cancelled"));
    s.magnet_sigma_m = 0.003;
    doc.setSettings(s, "Set magnet_sigma_m");  // the next edit processes again
    test::waitForProcessing(doc);
    QVERIFY(doc.result() != before && doc.processingError().isEmpty());
    QCOMPARE(doc.result()->settings.magnet_sigma_m, 0.003);

    // A cancelled import keeps the trial; its result, when it comes, is dropped.
    const std::string name = doc.trial()->name;
    QSignalSpy opened(&doc, &ui::TrialDocument::opened);
    doc.openInBackground({QString(IMUTRACE_SAMPLES_DIR) + "/classyglass-sit-to-stand/trial.json"});
    QVERIFY(doc.isOpening());
    doc.cancelOpen();
    QCOMPARE(opened.count(), 1);
    QCOMPARE(opened.front().front().toString(), QString("import cancelled"));
    QTest::qWait(500);
    QCOMPARE(opened.count(), 1);
    QCOMPARE(doc.trial()->name, name);
  }

  void aCalibrationFittedInThePanelIsShownSavedAndApplied() {
    QSettings().remove("calibration");  // what an earlier run of this test remembered
    QTemporaryDir recording;
    // The sample's device (resources/samples/simulated-pipe/README.md): another's calibration would
    // make its rest read a gravity the filter refuses.
    auto simulation = sim::simulate("calibration", 1001, {{"sensor_seed", 1}});
    QVERIFY(simulation.ok());
    QVERIFY(!sim::writeSimulation(*simulation, recording.path().toStdString()));
    Workbench bench(Shown::No);
    MainWindow& window = bench.window;
    const QTemporaryDir& dir = bench.dir;
    auto* panel = window.findChild<ui::CalibrationPanel*>();
    QVERIFY(panel != nullptr);
    // The sample's own calibration is applied: its poses are listed with their residuals.
    QVERIFY(panel->poseTable()->rowCount() >= 14);
    // The lab's figures, as the CLI's --gravity and --field-uT take them, go into the fit and
    // are remembered for the next session's panel.
    QCOMPARE(ui::CalibrationPanel(&window.document()).fitOptions().gravity_mps2, CalibrationOptions{}.gravity_mps2);
    CalibrationOptions lab;
    lab.gravity_mps2 = 9.8017;
    lab.field_T = 48.5e-6;
    panel->setFitOptions(lab);
    QSignalSpy fitted(panel, &ui::CalibrationPanel::fitted);
    panel->calibrateFrom({recording.path()});
    QVERIFY(fitted.wait(test::kWorkbenchWait_ms));
    QCOMPARE(fitted.takeFirst().at(0).toString(), QString());
    QCOMPARE(panel->shown()->inputs.gravity_mps2, lab.gravity_mps2);
    QCOMPARE(panel->shown()->inputs.field_T, lab.field_T);
    QCOMPARE(ui::CalibrationPanel(&window.document()).fitOptions().gravity_mps2, lab.gravity_mps2);
    const QTableWidget* poses = panel->poseTable();
    QVERIFY(poses->rowCount() >= 14);
    for (int row = 0; row < poses->rowCount(); ++row) {
      const double residual = poses->item(row, 3)->text().toDouble();
      QVERIFY2(std::abs(residual) < 0.02, qPrintable(poses->item(row, 3)->text()));  // m/s², a well-fitted pose
    }
    const QString saved = dir.filePath("calibration-new.json");
    QSignalSpy applied(&window.document(), &ui::TrialDocument::calibrationApplied);
    QVERIFY(panel->saveAndApply(saved).isEmpty());
    QVERIFY(applied.wait(test::kWorkbenchWait_ms));
    QCOMPARE(applied.takeFirst().at(0).toString(), QString());
    QCOMPARE(QString::fromStdString(window.document().trial()->calibration), saved);
    QVERIFY(window.document().isModified());
    test::waitForProcessing(window.document());
    QVERIFY2(window.document().result(), qPrintable(window.document().processingError()));
    QVERIFY(window.document().save().isEmpty());
    QCOMPARE(QString::fromStdString(loadTrialFile(dir.filePath("trial.json").toStdString())->calibration->string()),
             saved);
  }

  void aStudyOfSimulatedTrialsGivesTheTable() {
    QTemporaryDir dir;
    for (unsigned seed = 1; seed <= 3; ++seed) {
      auto s = sim::simulate("rail-straight", seed);
      QVERIFY(s.ok());
      QVERIFY(!sim::writeSimulation(*s, dir.filePath(QString("run%1").arg(seed)).toStdString()));
    }
    ui::StudyPanel panel;
    QSignalSpy finished(&panel, &ui::StudyPanel::finished);
    const QPushButton* export_csv = nullptr;
    for (const QPushButton* b : panel.findChildren<QPushButton*>())
      if (b->text().startsWith("Export")) export_csv = b;
    QVERIFY(export_csv != nullptr && !export_csv->isEnabled());  // nothing to export yet
    panel.process({dir.path()});
    QVERIFY(panel.isRunning());
    QVERIFY(finished.wait(60000));
    QVERIFY(export_csv->isEnabled());
    QCOMPARE(panel.trials().size(), std::size_t{3});
    QCOMPARE(panel.summary().estimate_error_m.count, std::size_t{3});
    QVERIFY(panel.summary().estimate_error_m.mean.norm() < 0.005);
    // The table shows the same numbers, in millimetres.
    QCOMPARE(panel.table()->item(1, 1)->text(), QString("3"));
    QCOMPARE(panel.table()->item(1, 2)->text().toDouble(),
             std::round(panel.summary().estimate_error_m.mean.x() * 1e4) / 10);
    QVERIFY(panel.exportTo(dir.filePath("out")).isEmpty());
    QCOMPARE(lines(dir.filePath("out/trials.csv")), 4);
    QCOMPARE(lines(dir.filePath("out/table.csv")), 3);
    // A trial that fails says why in its row, as long as the reason is, in the width the panel
    // has (elided, whole in its tooltip), not in a column to scroll across.
    panel.resize(800, 400);
    panel.show();
    QFile broken(dir.filePath("run9/trial.json"));
    QVERIFY(QDir().mkpath(dir.filePath("run9")) && broken.open(QIODevice::WriteOnly));
    broken.write(R"({"format": "imutrace-trial", "version": 1, "sensors": {"accelerometer": ")" + QByteArray(300, 'x') +
                 R"(.csv"}})");
    broken.close();
    panel.process({dir.path()});
    QVERIFY(finished.wait(60000));
    QCOMPARE(panel.trials().size(), std::size_t{4});
    QCoreApplication::processEvents();
    const QTableWidget* rows = panel.rows();
    QVERIFY2(
        rows->horizontalHeader()->length() <= rows->viewport()->width(),
        qPrintable(
            QString("%1 across a view of %2").arg(rows->horizontalHeader()->length()).arg(rows->viewport()->width())));
    const QTableWidgetItem* failed = panel.rows()->item(3, 1);
    QVERIFY(failed->text().size() > 300 && failed->toolTip() == failed->text());
    QVERIFY(QDir(dir.filePath("run9")).removeRecursively());
    // Cancelled at once: it stops without processing them all, and the rows not begun say so.
    panel.process({dir.path()});
    panel.cancel();
    QVERIFY(finished.wait(60000));
    QCOMPARE(panel.trials().size(), std::size_t{3});
    QVERIFY(std::any_of(panel.trials().begin(), panel.trials().end(),
                        [](const nav::StudyTrial& t) { return t.error == nav::kCancelled; }));
  }

  void aStudyFileGivesATableRowPerGroup() {
    QTemporaryDir dir;
    for (unsigned seed = 1; seed <= 4; ++seed) {
      auto s = sim::simulate("rail-straight", seed);
      QVERIFY(s.ok());
      const QString group = seed <= 2 ? "exp1" : "exp2";
      QVERIFY(!sim::writeSimulation(*s, dir.filePath(QString("%1/run%2").arg(group).arg(seed)).toStdString()));
    }
    QFile study(dir.filePath("study.json"));
    QVERIFY(study.open(QIODevice::WriteOnly));
    study.write(R"({"format": "imutrace-study", "version": 1, "name": "two",
      "groups": [{"name": "Exp. 1", "trials": ["exp1"]}, {"name": "Exp. 2", "trials": ["exp2"]}]})");
    study.close();
    ui::StudyPanel panel;
    QSignalSpy finished(&panel, &ui::StudyPanel::finished);
    panel.process({study.fileName()});
    QVERIFY(finished.wait(60000));
    QCOMPARE(panel.trials().size(), std::size_t{4});
    QVERIFY(panel.rows()->item(2, 0)->text().startsWith("Exp. 2 / "));
    QCOMPARE(panel.table()->rowCount(), 6);  // each group's two rows and the study's
    QCOMPARE(panel.table()->item(2, 0)->text(), QString("Exp. 2: base algorithm (w/o KF)"));
    QCOMPARE(panel.table()->item(3, 1)->text(), QString("2"));
    QVERIFY(panel.exportTo(dir.filePath("out")).isEmpty());
    QVERIFY(QFile::exists(dir.filePath("out/table.tex")));
    const auto summary = nlohmann::json::parse(std::ifstream(dir.filePath("out/summary.json").toStdString()));
    QCOMPARE(summary["study"].get<std::string>(), std::string("two"));
  }

  void aZoomedSvgShowsWhatThePngShows() {
    QTemporaryDir dir;
    Workbench bench(Shown::Yes);
    MainWindow& window = bench.window;
    test::waitForProcessing(window.document());
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    // Zoomed, the SVG shows what the PNG shows: its lines cut to the plot area, where the base
    // algorithm's drift ran across the axes and labels (Qt 6.4's SVG writer ignores clipping).
    ui::SignalCharts& charts = window.charts();
    charts.setPlotShown("position", true);
    charts.setTimeRange(9, 12);
    QCoreApplication::processEvents();
    const auto points = [&] {
      qsizetype n = 0;
      for (const QAbstractSeries* series : charts.view("position")->chart()->series())
        if (const auto* xy = qobject_cast<const QXYSeries*>(series)) n += xy->count();
      return n;
    };
    const qsizetype on_screen = points();
    const QSize size(800, 400);
    QVERIFY(charts.exportPlot("position", dir.filePath("zoomed.svg"), size, 96).isEmpty());
    QVERIFY(charts.exportPlot("position", dir.filePath("zoomed.png"), size, 96).isEmpty());
    QCOMPARE(points(), on_screen);  // the chart on screen as it was
    QImage from_svg(size, QImage::Format_ARGB32);
    from_svg.fill(Qt::white);
    QPainter painter(&from_svg);
    QSvgRenderer(dir.filePath("zoomed.svg")).render(&painter);
    painter.end();
    const QImage png(dir.filePath("zoomed.png"));
    int astray = 0;
    for (int x = 0; x < size.width(); ++x)
      for (int y = 0; y < size.height(); ++y)
        astray += QColor(from_svg.pixel(x, y)).hsvSaturation() > 60 && QColor(png.pixel(x, y)).lightness() > 250;
    // Coloured in the SVG where the PNG is white: 118 pixels of the base algorithm's dashes when uncut.
    QVERIFY2(astray < 20, qPrintable(QString("%1 pixels astray").arg(astray)));
  }

  void exportsEveryFormat() {
    QTemporaryDir out;
    Workbench bench(Shown::Yes);
    MainWindow& window = bench.window;
    test::waitForProcessing(window.document());
    window.findChild<QDockWidget*>("signals")->close();  // exports do not need the charts on screen
    const QString error = window.exportAll(out.path());
    QVERIFY2(error.isEmpty(), qPrintable(error));
    for (const QString& id : window.charts().availablePlots()) {
      const QImage png(out.filePath(id + ".png"));
      QCOMPARE(png.size(), QSize(2400, 1000));
      QCOMPARE(qRound(png.dotsPerMeterX() * 0.0254), 300);
      // Not blank: the lines and bands are there.
      QSet<QRgb> colours;
      for (int x = 0; x < png.width(); x += 7)
        for (int y = 0; y < png.height(); y += 7) colours.insert(png.pixel(x, y));
      QVERIFY2(colours.size() > 20, qPrintable(id));
      QFile svg(out.filePath(id + ".svg"));
      QVERIFY(svg.open(QIODevice::ReadOnly));
      QXmlStreamReader xml(&svg);
      int paths = 0;
      while (!xml.atEnd()) {
        xml.readNext();
        if (xml.isStartElement() && (xml.name() == u"path" || xml.name() == u"polyline")) ++paths;
      }
      QVERIFY2(!xml.hasError(), qPrintable(xml.errorString()));
      QVERIFY(paths > 10);
      QFile pdf(out.filePath(id + ".pdf"));
      QVERIFY(pdf.open(QIODevice::ReadOnly));
      const QByteArray bytes = pdf.readAll();
      QVERIFY(bytes.startsWith("%PDF-"));
      QCOMPARE(bytes.count("/Type /Page\n") + bytes.count("/Type /Page\r") + bytes.count("/Type /Page "), 1);
    }
    // The CSVs are the CLI's, every sample.
    const auto result = window.document().result();
    QCOMPARE(lines(out.filePath("trajectory.csv")), static_cast<int>(result->estimate->size()) + 1);
    QVERIFY(QFile::exists(out.filePath("summary.json")));
    window.charts().setTimeRange(10, 12);
    const QString range = out.filePath("range.csv");
    QVERIFY(window.exportVisibleCsv(range).isEmpty());
    QVERIFY(std::abs(lines(range) - 201) <= 2);
    QFile csv(range);
    QVERIFY(csv.open(QIODevice::ReadOnly));
    QVERIFY(csv.readLine().startsWith("time_s,px_m,py_m,pz_m"));
  }

  void aCalibrationFilesOddQualityIsShownNotThrown() {
    // The quality figures of a calibration file are free-form: a residual that is not a number
    // is shown as "–" (get<double>() threw on the GUI thread).
    QTemporaryDir dir;
    const QString trial = sampleCopy(dir);
    nlohmann::json calibration;
    {
      std::ifstream in(dir.filePath("calibration.json").toStdString());
      calibration = nlohmann::json::parse(in);
    }
    QVERIFY(calibration["accelerometer"]["quality"].contains("pose_residuals_mps2"));
    calibration["accelerometer"]["quality"]["pose_residuals_mps2"][0] = "not a number";
    std::ofstream(dir.filePath("calibration.json").toStdString()) << calibration.dump();
    MainWindow window;
    window.setInteractive(false);
    window.show();
    QVERIFY(test::openAndWait(window, {trial}).isEmpty());
    auto* poses = window.findChild<ui::CalibrationPanel*>()->findChild<QTableWidget*>();
    QVERIFY(poses != nullptr && poses->rowCount() >= 14);
    QCOMPARE(poses->item(0, 3)->text(), QString("–"));
    QVERIFY(poses->item(1, 3)->text() != "–");
  }

  void editsUndoneLeaveNoAutosaveToRecover() {
    Workbench bench(Shown::No);
    MainWindow& window = bench.window;
    ui::TrialDocument& doc = window.document();
    const QString side = doc.autosavePath();
    QSlider* slider = window.filterPanel().slider("exit_sigma_m");
    slider->setValue(slider->maximum());
    doc.autosave();  // as the timer would
    QVERIFY(QFile::exists(side));
    doc.undoStack()->undo();
    QVERIFY(!doc.isModified());
    QVERIFY(!QFile::exists(side));  // back to the file: nothing is left to offer after a crash
    // A new trial's cleared undo stack is not an undo: its own autosave (a crash's) stays.
    QVERIFY(QFile::copy(bench.dir.filePath("trial.json"), side));
    QFile touched(side);
    QVERIFY(touched.open(QIODevice::Append));
    touched.write(" ");
    touched.close();
    QVERIFY(test::openAndWait(window, {bench.dir.filePath("trial.json")}).isEmpty());
    QVERIFY(QFile::exists(side));
  }

  void savesEditsAndRecoversAnAutosave() {
    QTemporaryDir dir;
    const QString path = sampleCopy(dir);
    QByteArray raw_before;
    {
      QFile accel(dir.filePath(QDir(dir.path()).entryList({"*Accelerometer*"}).front()));
      QVERIFY(accel.open(QIODevice::ReadOnly));
      raw_before = accel.readAll();
    }
    {
      ui::TrialDocument doc;
      QVERIFY(doc.open({path}).isEmpty());
      auto split = splitPhase(*doc.trial(), doc.phases(), 15.0);
      QVERIFY(split.ok());
      doc.setManualPhases(*split, "Split phase");
      nav::FilterSettings s = doc.edits().settings;
      s.magnet_sigma_m = 0.004;
      doc.setSettings(s, "Set magnet_sigma_m");
      doc.autosave();  // as the timer would, then "a crash": no save
      QVERIFY(QFile::exists(path + ".autosave"));
    }
    ui::TrialDocument doc;
    QVERIFY(doc.open({path}).isEmpty());
    QVERIFY(doc.hasRecoverableAutosave());
    QVERIFY(doc.edits().manual_phases.empty());
    QVERIFY(doc.recoverAutosave().isEmpty());
    QCOMPARE(doc.edits().settings.magnet_sigma_m, 0.004);
    QVERIFY(doc.isModified());
    const std::size_t phases = doc.phases().size();
    QVERIFY(doc.save().isEmpty());
    QVERIFY(!QFile::exists(path + ".autosave"));
    QVERIFY(!doc.isModified());
    const auto saved = loadTrialFile(path.toStdString());
    QVERIFY(saved.ok());
    QCOMPARE(saved->phases.size(), phases);
    QCOMPARE(saved->document["filter"]["magnet_sigma_m"].get<double>(), 0.004);
    QCOMPARE(saved->document["filter"].size(), std::size_t{1});  // only what differs from the defaults
    QVERIFY(saved->path.has_value());                            // the rest of the file kept
    QFile accel(dir.filePath(QDir(dir.path()).entryList({"*Accelerometer*"}).front()));
    QVERIFY(accel.open(QIODevice::ReadOnly));
    QCOMPARE(accel.readAll(), raw_before);  // raw data untouched

    // A calibration applied since the save, and autosaved, comes back with the edits.
    QVERIFY(QFile::copy(dir.filePath("calibration.json"), dir.filePath("calibration-lab.json")));
    {
      ui::TrialDocument edited;
      QVERIFY(edited.open({path}).isEmpty());
      QSignalSpy applied(&edited, &ui::TrialDocument::calibrationApplied);
      edited.applyCalibration(dir.filePath("calibration-lab.json"));
      QVERIFY(applied.wait(test::kWorkbenchWait_ms));
      edited.autosave();
    }
    {
      ui::TrialDocument recovered;
      QVERIFY(recovered.open({path}).isEmpty());
      QVERIFY(recovered.hasRecoverableAutosave());
      QSignalSpy applied(&recovered, &ui::TrialDocument::calibrationApplied);
      QVERIFY(recovered.recoverAutosave().isEmpty());
      QVERIFY(applied.wait(test::kWorkbenchWait_ms));
      QCOMPARE(applied.takeFirst().at(0).toString(), QString());
      QCOMPARE(QString::fromStdString(recovered.trial()->calibration), dir.filePath("calibration-lab.json"));
      recovered.discardAutosave();
    }

    // An autosave that holds what the trial file holds is not offered; one declined is removed.
    QVERIFY(QFile::copy(path, path + ".autosave"));
    {
      ui::TrialDocument same;
      QVERIFY(same.open({path}).isEmpty());
      QVERIFY(!same.hasRecoverableAutosave());
      same.discardAutosave();
      QVERIFY(!QFile::exists(path + ".autosave"));
    }
  }
};

QTEST_MAIN(TestWorkbench)
#include "test_workbench.moc"
