// The main window's 3D view, on a real X server (xvfb-run in CI): under Qt's offscreen platform
// the window has none. What it says while a trial is processed.
#include <QTest>

#include "imutrace/ui/main_window.hpp"
#include "imutrace/ui/trajectory_scene.hpp"
#include "imutrace/ui/trial_document.hpp"
#include "workbench_support.hpp"

using namespace imutrace;
using ui::MainWindow;

class TestMainWindow3d : public QObject {
  Q_OBJECT
 private slots:
  void aNewTrialShowsAsProcessingUntilItsResult() {
    // The view kept the last trial's "processing failed" (or its trajectory) while the next ran.
    MainWindow window;
    window.setInteractive(false);
    window.show();
    QVERIFY(test::openAndWait(window, {QString(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/trial.json"}).isEmpty());
    test::waitForProcessing(window.document());
    const ui::TrajectoryScene* scene = window.trajectoryScene();
    QVERIFY(scene != nullptr);
    QCOMPARE(scene->caption(), QString());
    QString while_processing;
    connect(&window.document(), &ui::TrialDocument::trialChanged, &window,
            [&] { while_processing = scene->caption(); });
    QVERIFY(
        test::openAndWait(window, {QString(IMUTRACE_SAMPLES_DIR) + "/classyglass-sit-to-stand/trial.json"}).isEmpty());
    QCOMPARE(while_processing, QString("Processing…"));
    test::waitForProcessing(window.document());
    QCOMPARE(scene->caption(), QString());
  }
};

QTEST_MAIN(TestMainWindow3d)
#include "test_main_window_3d.moc"
