// The workbench's real window on a real X server (xvfb-run in CI) driven for a time budget by
// random actions a user takes — charts shown and hidden, phase boundaries dragged with the
// mouse, sliders moved, undo and redo, exports, resizes, the 3D dock floated and docked again
// (a new GL context), the 3D camera turned and set to its standard views, an edit that makes
// processing fail, the help dialogs, another trial opened (waiting for it, or going on while it
// imports) — while processing runs in the background. It passes when the window survives and ends showing a finite
// result; the figures (actions of each kind, seconds) are printed. IMUTRACE_STRESS_SECONDS sets the budget (20 s in the
// suite; longer runs, under the sanitizers too, by hand).
#include <QAction>
#include <QApplication>
#include <QDialog>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFile>
#include <QMouseEvent>
#include <QSettings>
#include <QSlider>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTest>
#include <QUndoStack>
#include <functional>
#include <map>
#include <random>

#include "imutrace/phases/phase_edits.hpp"
#include "imutrace/ui/filter_panel.hpp"
#include "imutrace/ui/help.hpp"
#include "imutrace/ui/main_window.hpp"
#include "imutrace/ui/signal_charts.hpp"
#include "imutrace/ui/time_chart_view.hpp"
#include "imutrace/ui/trial_document.hpp"
#include "imutrace/ui/vtk_view.hpp"
#include "workbench_support.hpp"

using namespace imutrace;
using ui::MainWindow;

namespace {

/// The bundled samples copied into `dir` (the workbench autosaves edits beside a trial file):
/// their trial files.
QStringList copiedSamples(const QTemporaryDir& dir) {
  QStringList trials;
  for (const QString sample : {"simulated-pipe", "classyglass-sit-to-stand"}) {
    const QDir from(QString(IMUTRACE_SAMPLES_DIR) + "/" + sample);
    QDir(dir.path()).mkpath(sample);
    for (const QString& name : from.entryList(QDir::Files))
      QFile::copy(from.filePath(name), dir.filePath(sample + "/" + name));
    trials << dir.filePath(sample + "/trial.json");
  }
  return trials;
}

/// A left-button drag from `from` to `to` in a few moves, as a hand makes it.
void drag(QWidget* widget, QPoint from, QPoint to, Qt::KeyboardModifiers modifiers = {}) {
  QTest::mousePress(widget, Qt::LeftButton, modifiers, from);
  for (int step = 1; step <= 5; ++step) {
    const QPointF at = from + (to - from) * step / 5.0;
    QMouseEvent move(QEvent::MouseMove, at, widget->mapToGlobal(at), Qt::NoButton, Qt::LeftButton, modifiers);
    QApplication::sendEvent(widget, &move);
  }
  QTest::mouseRelease(widget, Qt::LeftButton, modifiers, to);
}

}  // namespace

class TestWorkbenchStress : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);
    QSettings().clear();  // the first start's layout, not one an earlier run left
  }

  void survivesMinutesOfRandomUse() {
    const double budget_s = qEnvironmentVariableIsSet("IMUTRACE_STRESS_SECONDS")
                                ? qEnvironmentVariable("IMUTRACE_STRESS_SECONDS").toDouble()
                                : 20.0;
    QTemporaryDir exports;
    const QStringList trials = copiedSamples(exports);
    MainWindow window;
    window.setInteractive(false);
    window.resize(1366, 768);
    window.show();
    QVERIFY(QTest::qWaitForWindowExposed(&window));
    QVERIFY(test::openAndWait(window, {trials[0]}).isEmpty());
    test::waitForProcessing(window.document());
    // With the 3D view (this is the real platform, not the offscreen one): it fits a laptop.
    const QSize least = window.minimumSizeHint().expandedTo(window.minimumSize());
    qInfo("least window size at the first start, with the 3D view: %dx%d", least.width(), least.height());
    QVERIFY(least.width() <= 1024 && least.height() <= 700);

    QSize asked = window.size();  // the window never resizes itself
    std::mt19937 rng(qEnvironmentVariableIntValue("IMUTRACE_STRESS_SEED") + 1);
    const auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    const auto pick = [&](std::size_t n) { return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng); };
    const auto chartViews = [&] { return window.charts().findChildren<ui::TimeChartView*>(); };

    // Exports and opening a trial take seconds: drawn a tenth as often as the rest.
    struct Action {
      const char* name;
      std::function<void()> run;
      double weight = 10;
    };
    const std::vector<Action> actions{
        {"toggle a chart",
         [&] {
           const auto ids = window.charts().availablePlots();
           if (ids.empty()) return;  // a trial being opened has no plots yet
           const QString id = ids[pick(ids.size())];
           const auto shown = window.charts().shownPlots();
           window.charts().setPlotShown(id, std::find(shown.begin(), shown.end(), id) == shown.end());
         }},
        {"drag a phase boundary",
         [&] {
           const auto views = chartViews();
           const auto& phases = window.document().phases();
           if (views.isEmpty() || phases.size() < 2) return;
           ui::TimeChartView* view = views[static_cast<int>(pick(views.size()))];
           const double boundary = phases[pick(phases.size() - 1)].end_s;
           const int x = static_cast<int>(view->xOf(boundary));
           if (x < 0 || x >= view->width()) return;
           const int y = view->height() / 2;
           drag(view, {x, y}, {x + static_cast<int>(uniform(-80, 80)), y});
         }},
        {"zoom or pan a chart",
         [&] {
           const auto views = chartViews();
           if (views.isEmpty()) return;
           ui::TimeChartView* view = views[static_cast<int>(pick(views.size()))];
           const int y = view->height() / 2;
           const int x0 = static_cast<int>(uniform(0.1, 0.9) * view->width());
           drag(view, {x0, y}, {x0 + static_cast<int>(uniform(-150, 150)), y},
                pick(2) == 0 ? Qt::ShiftModifier : Qt::NoModifier);
         }},
        {"reset the zoom", [&] { window.charts().resetTimeRange(); }},
        {"move the time cursor",
         [&] {
           const auto [t0, t1] = window.charts().timeRange();
           window.charts().setTimeCursor(uniform(t0, t1));
         }},
        {"move a slider",
         [&] {
           const auto sliders = window.filterPanel().findChildren<QSlider*>();
           QSlider* s = sliders[static_cast<int>(pick(sliders.size()))];
           s->setValue(static_cast<int>(uniform(s->minimum(), s->maximum())));
         }},
        {"undo", [&] { window.document().undoStack()->undo(); }},
        {"redo", [&] { window.document().undoStack()->redo(); }},
        {"resize the window",
         [&] {
           asked = QSize(static_cast<int>(uniform(1024, 1600)), static_cast<int>(uniform(700, 1000)));
           window.resize(asked);
         }},
        {"float or dock the 3D view",
         [&] {
           if (auto* dock = window.findChild<QDockWidget*>("3d")) dock->setFloating(!dock->isFloating());
         }},
        {"turn the 3D camera",
         [&] {
           auto* view = window.findChild<ui::VtkView*>();
           if (view == nullptr || !view->isVisible()) return;
           const QPoint c = view->rect().center();
           drag(view, c, c + QPoint(static_cast<int>(uniform(-60, 60)), static_cast<int>(uniform(-60, 60))));
         }},
        {"a standard 3D view",
         [&] {
           const char* names[] = {"Side", "Top", "Along the path"};
           const QString name = names[pick(3)];
           for (QAction* a : window.findChildren<QAction*>())
             if (a->text() == name) a->trigger();
         }},
        {"an edit that fails (no prior static phase)",
         [&] {
           ui::TrialDocument& doc = window.document();
           if (doc.trial() == nullptr || doc.phases().empty()) return;
           auto failing = setPhaseKind(*doc.trial(), doc.phases(), 0, PhaseKind::Dynamic);
           if (failing) doc.setManualPhases(*failing, "Relabel phase");
         },
         3},
        {"a help dialog shown and closed",
         [&] {
           QDialog* dialog = pick(2) == 0 ? ui::makeMouseAndKeysDialog(&window) : ui::makeUserGuideDialog(&window);
           dialog->show();
           QTest::qWait(50);
           dialog->close();
         },
         2},
        {"export everything",
         [&] {
           // Refused only while a run is on (the menu's action waits for it) or when there is
           // nothing of these inputs to export (a failed or cancelled run), and then it says so.
           const bool processing = window.document().isProcessing();
           const QString error = window.exportAll(exports.filePath("all"));
           QVERIFY2(error.isEmpty() || (processing && error.startsWith("still processing")) ||
                        (!window.document().processingError().isEmpty() && error.startsWith("nothing to export")),
                    qPrintable(error));
         },
         1},
        {"open another trial",
         [&] { QVERIFY(test::openAndWait(window, {trials[static_cast<int>(pick(trials.size()))]}).isEmpty()); }, 1},
        // The other actions then meet the import in progress, and maybe a newer open.
        {"open another trial, not waiting", [&] { window.open({trials[static_cast<int>(pick(trials.size()))]}); }, 1},
        {"let the window catch up", [&] { QTest::qWait(static_cast<int>(uniform(0, 400))); }},
    };
    std::vector<double> weights;
    for (const Action& a : actions) weights.push_back(a.weight);
    std::discrete_distribution<std::size_t> next(weights.begin(), weights.end());

    std::map<std::string, int> counts;
    QElapsedTimer clock;
    clock.start();
    int total = 0;
    while (static_cast<double>(clock.elapsed()) < budget_s * 1e3) {
      const Action& action = actions[next(rng)];
      action.run();
      if (QTest::currentTestFailed()) qFatal("failed during \"%s\" (action %d)", action.name, total);
      if (window.size() != asked)
        qFatal("after \"%s\" the window is %dx%d, not the %dx%d it was given", action.name, window.width(),
               window.height(), asked.width(), asked.height());
      ++counts[action.name];
      ++total;
      QCoreApplication::processEvents();
    }
    test::waitForProcessing(window.document());
    for (const auto& [what, n] : counts) qInfo("%5d × %s", n, what.c_str());
    qInfo("%d actions in %.1f s", total, static_cast<double>(clock.elapsed()) / 1e3);
    // Whatever the edits left, the window shows a result or says why there is none.
    QVERIFY(window.document().result() != nullptr || !window.document().processingError().isEmpty());
    QVERIFY(total > 20);
  }
};

int main(int argc, char** argv) {
  imutrace::ui::setVtkSurfaceFormat();
  QApplication app(argc, argv);
  TestWorkbenchStress test;
  return QTest::qExec(&test, argc, argv);
}

#include "test_workbench_stress.moc"
