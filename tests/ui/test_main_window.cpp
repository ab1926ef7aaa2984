// The workbench window on the bundled sample trial, offscreen.
#include <QStandardPaths>
#include <QTest>

#include "imutrace/ui/main_window.hpp"
#include "imutrace/ui/stream_health_model.hpp"
#include "imutrace/ui/trial_document.hpp"
#include "imutrace/ui/trial_panel.hpp"
#include "test_support.hpp"

using imutrace::ui::MainWindow;
using imutrace::ui::StreamHealthModel;

class TestMainWindow : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() { QStandardPaths::setTestModeEnabled(true); }  // recent files, layout: not the user's

  void opensTheSampleTrialAndShowsItsTimingHealth() {
    MainWindow window;
    window.show();
    const QString error = window.openInputs({QString(IMUTRACE_SAMPLES_DIR) + "/classyglass-sit-to-stand/trial.json"});
    QVERIFY2(error.isEmpty(), qPrintable(error));
    const StreamHealthModel& model = window.trialPanel().healthModel();
    QCOMPARE(model.rowCount(), 4);
    QCOMPARE(model.data(model.index(0, StreamHealthModel::Sensor)).toString(), QString("accelerometer"));
    QCOMPARE(model.data(model.index(0, StreamHealthModel::Samples)).toString(), QString("12958"));
    QCOMPARE(model.headerData(StreamHealthModel::Jitter, Qt::Horizontal).toString(), QString("Jitter (ms)"));
    QCOMPARE(window.trialPanel().warnings().size(), 1);
    QVERIFY(window.trialPanel().warnings().front().startsWith("pressure: measured rate 7.370 Hz"));
    QVERIFY(window.windowTitle().contains("classyglass-sit-to-stand"));
    QVERIFY(window.close());
  }

  void aBadInputKeepsTheCurrentTrialAndSaysWhy() {
    MainWindow window;
    QVERIFY(window.openInputs({QString(IMUTRACE_SAMPLES_DIR) + "/classyglass-sit-to-stand/trial.json"}).isEmpty());
    const QString bad = QString(IMUTRACE_TEST_DATA_DIR) + "/bad/newer-version.json";
    const QString error = window.openInputs({bad});
    QCOMPARE(error, bad + ":1: version 2 is newer than this imutrace reads (1); update imutrace to open it");
    QCOMPARE(window.trialPanel().healthModel().rowCount(), 4);
  }

  void aFolderOfSessionsOffersEachRecording() {
    IMUTRACE_REQUIRE_SHARED("metawear-barbell/data/form", folder);
    MainWindow window;
    QVERIFY(window.openInputs({QString::fromStdString(folder.string())}).isEmpty());
    QCOMPARE(window.document().recordingCount(), 2);
    QCOMPARE(window.trialPanel().healthModel().rowCount(), 2);
  }
};

QTEST_MAIN(TestMainWindow)
#include "test_main_window.moc"
