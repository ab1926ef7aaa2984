// The workbench window on the bundled sample trial, offscreen.
#include <QAction>
#include <QApplication>
#include <QComboBox>
#include <QDialog>
#include <QDir>
#include <QDockWidget>
#include <QFileInfo>
#include <QImage>
#include <QLineEdit>
#include <QMessageBox>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTest>
#include <QTextBrowser>
#include <QTimer>
#include <QToolButton>
#include <filesystem>

#include "imutrace/ui/export_dialog.hpp"
#include "imutrace/ui/help.hpp"
#include "imutrace/ui/main_window.hpp"
#include "imutrace/ui/signal_charts.hpp"
#include "imutrace/ui/stream_health_model.hpp"
#include "imutrace/ui/trajectory_scene.hpp"
#include "imutrace/ui/trial_document.hpp"
#include "imutrace/ui/trial_panel.hpp"
#include "test_support.hpp"
#include "workbench_support.hpp"

using namespace imutrace;
using imutrace::ui::MainWindow;
using imutrace::ui::StreamHealthModel;

namespace {

/// The pipe sample copied into `dir`, so that saving never touches the repository's files.
void copySample(const QTemporaryDir& dir) {
  std::filesystem::copy(std::filesystem::path(IMUTRACE_SAMPLES_DIR) / "simulated-pipe", dir.path().toStdString(),
                        std::filesystem::copy_options::recursive);
}

}  // namespace

class TestMainWindow : public QObject {
  Q_OBJECT
 private slots:
  void initTestCase() {
    QStandardPaths::setTestModeEnabled(true);  // recent files, layout: not the user's
    QSettings().clear();                       // nor a layout an earlier run of these tests left
  }

  void opensTheSampleTrialAndShowsItsTimingHealth() {
    MainWindow window;
    window.show();
    const QString error =
        test::openAndWait(window, {QString(IMUTRACE_SAMPLES_DIR) + "/classyglass-sit-to-stand/trial.json"});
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

  void savingAndExportingWaitForATrial() {
    // With nothing open, Save went on to a file dialog and then said "nothing to save".
    MainWindow window;
    window.setInteractive(false);
    window.show();
    const auto action = [&](const QString& text) {
      for (QAction* a : window.findChildren<QAction*>())
        if (a->text() == text) return a;
      qFatal("no action %s", qPrintable(text));
    };
    for (const char* text : {"&Save", "Save &as…", "&Export"}) QVERIFY2(!action(text)->isEnabled(), text);
    const QString error =
        test::openAndWait(window, {QString(IMUTRACE_SAMPLES_DIR) + "/classyglass-sit-to-stand/trial.json"});
    QVERIFY2(error.isEmpty(), qPrintable(error));
    for (const char* text : {"&Save", "Save &as…", "&Export"}) QVERIFY2(action(text)->isEnabled(), text);
  }

  void fitsALaptopScreenAndNeverResizesItself() {
    MainWindow window;
    window.setInteractive(false);
    window.resize(1366, 768);
    window.show();
    QVERIFY(test::openAndWait(window, {QString(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/trial.json"}).isEmpty());
    test::waitForProcessing(window.document());
    const auto fits = [&](const char* when) {
      QString sizes;
      for (const QDockWidget* d : window.findChildren<QDockWidget*>()) {
        sizes += QString(" %1 %2x%3;")
                     .arg(d->objectName())
                     .arg(d->minimumSizeHint().width())
                     .arg(d->minimumSizeHint().height());
      }
      const QSize least = window.minimumSizeHint().expandedTo(window.minimumSize());
      QVERIFY2(
          least.width() <= 1024 && least.height() <= 700,
          qPrintable(
              QString("%1: the window needs %2x%3;%4").arg(when).arg(least.width()).arg(least.height()).arg(sizes)));
      QCOMPARE(window.size(), QSize(1366, 768));
    };
    fits("opened");
    // Every chart shown, then filter edits (their undo texts) and phase edits.
    for (const QString& id : window.charts().availablePlots()) window.charts().setPlotShown(id, true);
    fits("every chart shown");
    nav::FilterSettings settings = window.document().edits().settings;
    settings.zero_velocity_sigma_mps *= 2;
    window.document().setSettings(settings, "a long description of a change of a filter setting, as an undo text");
    test::waitForProcessing(window.document());
    fits("after a filter edit");
  }

  void resetLayoutBringsBackEveryDock() {
    MainWindow window;
    window.resize(1366, 768);
    window.show();
    auto* results = window.findChild<QDockWidget*>("results");
    auto* filter = window.findChild<QDockWidget*>("filter");
    results->close();
    filter->setFloating(true);
    QVERIFY(!results->isVisible() && filter->isFloating());
    QAction* reset = nullptr;
    for (QAction* a : window.findChildren<QAction*>())
      if (a->text() == "Reset &layout") reset = a;
    QVERIFY(reset != nullptr);
    reset->trigger();
    QVERIFY(results->isVisible());
    QVERIFY(!filter->isFloating());
    QCOMPARE(window.size(), QSize(1366, 768));
  }

  void aBadInputKeepsTheCurrentTrialAndSaysWhy() {
    MainWindow window;
    window.setInteractive(false);  // no message box: the status bar and opened() say it
    QVERIFY(
        test::openAndWait(window, {QString(IMUTRACE_SAMPLES_DIR) + "/classyglass-sit-to-stand/trial.json"}).isEmpty());
    const QString bad = QString(IMUTRACE_TEST_DATA_DIR) + "/bad/newer-version.json";
    const QString error = test::openAndWait(window, {bad});
    QCOMPARE(error, bad + ":1: version 2 is newer than this imutrace reads (1); update imutrace to open it");
    QCOMPARE(window.trialPanel().healthModel().rowCount(), 4);
    // A member of the wrong type: a message, not an exception out of the import's thread.
    const QString wrong_type = QString(IMUTRACE_TEST_DATA_DIR) + "/bad/wrong-type-format.json";
    QCOMPARE(test::openAndWait(window, {wrong_type}), wrong_type + ":2: format: expected \"imutrace-trial\"");
    QCOMPARE(window.trialPanel().healthModel().rowCount(), 4);
  }

  void aFolderHoldingATrialFileOpensThatTrialAndSavingSaysSo() {
    QTemporaryDir dir;
    copySample(dir);
    MainWindow window;
    window.setInteractive(false);
    QVERIFY(test::openAndWait(window, {dir.path()}).isEmpty());
    // The trial file, with its path and landmarks, not the bare recording beside it.
    QCOMPARE(QFileInfo(window.document().filePath()).absoluteFilePath(),
             QFileInfo(dir.filePath("trial.json")).absoluteFilePath());
    QVERIFY(window.document().file().path.has_value());
    QAction* save = nullptr;
    for (QAction* a : window.findChildren<QAction*>())
      if (a->text() == "&Save") save = a;
    QVERIFY(save != nullptr);
    save->trigger();
    QVERIFY2(window.statusBar()->currentMessage().startsWith("Saved " + window.document().filePath()),
             qPrintable(window.statusBar()->currentMessage()));
  }

  void oneExportDialogNamesTheFileByWhatAndFormatInTheTrialsFolder() {
    const std::vector<std::pair<QString, QString>> targets{
        {"velocity", "Velocity"}, {"position", "Position"}, {ui::kExport3dView, "3D view"}};
    ui::ExportDialog dialog(ui::ExportDialog::Mode::OneFile, targets, "/data/trial-7");
    ui::ExportRequest r = dialog.request();
    QCOMPARE(r.target, QString("velocity"));
    QCOMPARE(r.path, QString("/data/trial-7/velocity.png"));
    QCOMPARE(r.pixels, QSize(2400, 1000));
    QCOMPARE(r.dpi, 300);
    QVERIFY(!r.with_cursors);
    dialog.setTarget("position");
    dialog.setFormat("svg");
    QCOMPARE(dialog.request().path, QString("/data/trial-7/position.svg"));
    // A name typed goes into the trial's folder and gets the format's suffix.
    auto* file = dialog.findChild<QLineEdit*>();
    QVERIFY(file != nullptr);
    file->setText("figures/fig-7.png");
    QCOMPARE(dialog.request().path, QString("/data/trial-7/figures/fig-7.svg"));
    // The 3D view is pixels only: PNG, a taller default.
    dialog.setTarget(ui::kExport3dView);
    r = dialog.request();
    QCOMPARE(r.path, QString("/data/trial-7/figures/3d.png"));  // in the folder chosen
    QCOMPARE(r.pixels, QSize(2400, 1500));
    ui::ExportDialog all(ui::ExportDialog::Mode::AllIntoFolder, {}, "/data/trial-7/trial-7-export");
    QCOMPARE(all.request().path, QString("/data/trial-7/trial-7-export"));
    QVERIFY(all.request().target.isEmpty());
  }

  void fileExportOpensOneDialogInTheTrialsFolder() {
    QTemporaryDir dir;
    copySample(dir);
    MainWindow window;
    window.setInteractive(false);
    window.show();
    QVERIFY(test::openAndWait(window, {dir.filePath("trial.json")}).isEmpty());
    test::waitForProcessing(window.document());
    QCoreApplication::processEvents();
    QAction* export_one = nullptr;
    for (QAction* a : window.findChildren<QAction*>())
      if (a->text().startsWith("Chart or 3D view")) export_one = a;
    QVERIFY(export_one != nullptr);
    // The dialog is modal: read what it proposes from inside its loop, then cancel it.
    QString proposed;
    int dialogs = 0;
    QTimer::singleShot(0, &window, [&] {
      for (QWidget* w : QApplication::topLevelWidgets()) {
        if (auto* d = qobject_cast<ui::ExportDialog*>(w); d != nullptr && d->isVisible()) {
          ++dialogs;
          proposed = d->request().path;
          d->reject();
        }
      }
    });
    export_one->trigger();
    QCOMPARE(dialogs, 1);
    QCOMPARE(QFileInfo(proposed).absolutePath(), QFileInfo(dir.path()).absoluteFilePath());
    QCOMPARE(QFileInfo(proposed).fileName(), QString("accelerometer.png"));  // the first chart shown
  }

  void aFailedExportOpensItsDialogAgainAsItWas() {
    MainWindow window;
    window.setInteractive(false);
    window.show();
    QVERIFY(test::openAndWait(window, {QString(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/trial.json"}).isEmpty());
    test::waitForProcessing(window.document());
    QAction* export_one = nullptr;
    for (QAction* a : window.findChildren<QAction*>())
      if (a->text().startsWith("Chart or 3D view")) export_one = a;
    QVERIFY(export_one != nullptr);
    // Each modal in turn: the dialog asked to write where nothing can be, the warning, the dialog again.
    const QString nowhere = "/proc/imutrace-no-such-folder/accelerometer.png";
    QStringList seen;
    QTimer poll;
    connect(&poll, &QTimer::timeout, &window, [&] {
      QWidget* modal = QApplication::activeModalWidget();
      if (auto* box = qobject_cast<QMessageBox*>(modal)) {
        seen << "warning";
        box->accept();
      } else if (auto* d = qobject_cast<ui::ExportDialog*>(modal)) {
        seen << d->request().path;
        if (seen.size() == 1) {
          d->findChild<QLineEdit*>()->setText(nowhere);
          d->accept();
        } else {
          d->reject();
        }
      }
    });
    poll.start(50);
    export_one->trigger();
    poll.stop();
    QCOMPARE(seen.size(), 3);
    QCOMPARE(seen[1], QString("warning"));
    QCOMPARE(seen[2], nowhere);
  }

  void exportAllCreatesItsFolder() {
    QTemporaryDir dir;
    MainWindow window;
    window.setInteractive(false);
    QVERIFY(test::openAndWait(window, {QString(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/trial.json"}).isEmpty());
    // Of a finished result only: while the run is on, it says so (the menu's action waits).
    if (window.document().isProcessing())
      QVERIFY(window.exportAll(dir.filePath("early")).startsWith("still processing"));
    test::waitForProcessing(window.document());
    const QString folder = dir.filePath("not/yet/there");
    const QString error = window.exportAll(folder, QSize(600, 250), 100);
    QVERIFY2(error.isEmpty(), qPrintable(error));
    QCOMPARE(QImage(folder + "/position.png").size(), QSize(600, 250));
    QVERIFY(QFileInfo::exists(folder + "/trajectory.csv"));
  }

  void aNewerOpenWinsAndClosingWhileWorkRunsIsSafe() {
    const QString pipe = QString(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/trial.json";
    const QString sit = QString(IMUTRACE_SAMPLES_DIR) + "/classyglass-sit-to-stand/trial.json";
    {
      MainWindow window;
      window.setInteractive(false);
      QSignalSpy opened(&window, &MainWindow::opened);
      // Two opens before either finishes: the first one's result is dropped, the second shown.
      window.open({pipe});
      window.open({sit});
      QVERIFY(opened.wait(test::kWorkbenchWait_ms));
      QCOMPARE(opened.count(), 1);
      QCOMPARE(opened.takeFirst().at(0).toString(), QString());
      QCOMPARE(QFileInfo(window.document().filePath()).absoluteFilePath(), QFileInfo(sit).absoluteFilePath());
      // The older import, had it finished later, is dropped: nothing more is opened.
      QTest::qWait(1500);
      QCOMPARE(opened.count(), 0);
      QCOMPARE(QFileInfo(window.document().filePath()).absoluteFilePath(), QFileInfo(sit).absoluteFilePath());
      // Gone while the sample's processing runs: its result has nowhere to go, and must not crash.
      window.open({pipe});
      QVERIFY(opened.wait(test::kWorkbenchWait_ms));
      QVERIFY(window.document().isProcessing());
    }
    {
      auto* window = new MainWindow;
      window->setInteractive(false);
      window->open({pipe});  // gone while it imports
      delete window;
    }
    QTest::qWait(3000);  // the abandoned import and run end in the background
  }

  void cancellingAnImportKeepsTheTrialAndAsksNothing() {
    MainWindow window;  // interactive: a failed open would show a message box
    QVERIFY(
        test::openAndWait(window, {QString(IMUTRACE_SAMPLES_DIR) + "/classyglass-sit-to-stand/trial.json"}).isEmpty());
    test::waitForProcessing(window.document());
    const QString shown = window.document().filePath();
    QToolButton* cancel = nullptr;
    for (QToolButton* b : window.findChildren<QToolButton*>())
      if (b->text() == "Cancel") cancel = b;
    QVERIFY(cancel != nullptr);
    // A box would block inside the click: a timer closes whatever modal window comes up.
    QString box;
    QTimer::singleShot(3000, &window, [&] {
      if (QWidget* modal = QApplication::activeModalWidget()) {
        box = modal->windowTitle();
        modal->close();
      }
    });
    QSignalSpy opened(&window, &MainWindow::opened);
    window.open({QString(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/trial.json"});
    QVERIFY(window.document().isOpening());
    cancel->click();
    QCOMPARE(opened.count(), 1);
    QCOMPARE(opened.takeFirst().at(0).toString(), QString("import cancelled"));
    QCOMPARE(window.statusBar()->currentMessage(), QString("import cancelled"));
    QTest::qWait(3500);
    QCOMPARE(box, QString());
    QCOMPARE(window.document().filePath(), shown);  // the dropped import changed nothing
  }

  void editsMadeWhileAnotherTrialImportsAreKept() {
    QTemporaryDir dir;
    copySample(dir);
    const QString copy = dir.path() + "/trial.json";
    const QString sit = QString(IMUTRACE_SAMPLES_DIR) + "/classyglass-sit-to-stand/trial.json";
    MainWindow window;
    window.setInteractive(false);
    QVERIFY(test::openAndWait(window, {copy}).isEmpty());
    test::waitForProcessing(window.document());
    // Another trial opens in the background; the current one is edited meanwhile.
    QSignalSpy opened(&window, &MainWindow::opened);
    window.open({sit});
    QVERIFY(window.document().isOpening());
    nav::FilterSettings edited = window.document().edits().settings;
    edited.zero_velocity_sigma_mps *= 3;
    window.document().setSettings(edited, "Zero-velocity σ", -1);
    QVERIFY(opened.wait(test::kWorkbenchWait_ms));
    QCOMPARE(opened.takeFirst().at(0).toString(), QString());
    QCOMPARE(QFileInfo(window.document().filePath()).absoluteFilePath(), QFileInfo(sit).absoluteFilePath());
    QVERIFY2(window.statusBar()->currentMessage().contains(copy + ".autosave"),
             qPrintable(window.statusBar()->currentMessage()));
    // Opened again, the trial offers them, and they are what was edited.
    QVERIFY(test::openAndWait(window, {copy}).isEmpty());
    QVERIFY(window.document().hasRecoverableAutosave());
    QCOMPARE(window.document().recoverAutosave(), QString());
    QCOMPARE(window.document().edits().settings.zero_velocity_sigma_mps, edited.zero_velocity_sigma_mps);
    test::waitForProcessing(window.document());

    // A recording never saved as a trial file has no autosave to keep them in: it stays.
    QStringList csvs;
    for (const QFileInfo& f : QDir(dir.path()).entryInfoList({"sim_*.csv"})) csvs << f.absoluteFilePath();
    QVERIFY(test::openAndWait(window, csvs).isEmpty());
    QVERIFY(window.document().filePath().isEmpty());
    test::waitForProcessing(window.document());
    opened.clear();  // of the opens above
    window.open({sit});
    edited = window.document().edits().settings;
    edited.zero_velocity_sigma_mps *= 3;
    window.document().setSettings(edited, "Zero-velocity σ", -1);
    QVERIFY(opened.wait(test::kWorkbenchWait_ms));
    QVERIFY(opened.takeFirst().at(0).toString().startsWith("not opened:"));
    QVERIFY(window.document().filePath().isEmpty());
    QCOMPARE(window.document().edits().settings.zero_velocity_sigma_mps, edited.zero_velocity_sigma_mps);
    test::waitForProcessing(window.document());
  }

  void helpHasTheMouseAndKeysAndTheGuideWithItsPictures() {
    QVERIFY(ui::mouseAndKeysHtml().contains("Shift + left drag"));
    QVERIFY(ui::mouseAndKeysHtml().contains("frame the estimate and the pipe"));
    std::unique_ptr<QDialog> guide(ui::makeUserGuideDialog(nullptr));
    auto* browser = guide->findChild<QTextBrowser*>();
    QVERIFY(browser != nullptr);
    const QString text = browser->toPlainText();
    QVERIFY2(text.contains("A short guide") && text.contains("Workbench"), qPrintable(text.left(200)));
    // The README's pictures are bundled beside it.
    const QVariant picture = browser->loadResource(QTextDocument::ImageResource, QUrl("docs/workbench-1366x768.png"));
    QVERIFY(!picture.isNull());
    QImage image;
    QVERIFY(image.loadFromData(picture.toByteArray()));
    QVERIFY(image.width() >= 1366);
  }

  void aFolderOfSessionsOffersEachRecording() {
    IMUTRACE_REQUIRE_SHARED("metawear-barbell/data/form", folder);
    MainWindow window;
    QVERIFY(test::openAndWait(window, {QString::fromStdString(folder.string())}).isEmpty());
    QCOMPARE(window.document().recordingCount(), 2);
    QCOMPARE(window.trialPanel().healthModel().rowCount(), 2);
    // Another recording chosen while this one has edits asks first (it replaced them silently):
    // cancelled, the edits and the recording stay; discarded, the other recording opens.
    test::waitForProcessing(window.document());
    nav::FilterSettings edited = window.document().edits().settings;
    edited.magnet_sigma_m = 0.004;
    window.document().setSettings(edited, "Set magnet_sigma_m");
    QVERIFY(window.document().isModified());
    const auto chooseAnswering = [&](QMessageBox::StandardButton answer) {
      QString asked;
      QTimer::singleShot(500, &window, [&] {
        if (auto* box = qobject_cast<QMessageBox*>(QApplication::activeModalWidget())) {
          asked = box->windowTitle();
          box->button(answer)->click();
        }
      });
      emit window.trialPanel().recordingChosen(1);
      return asked;
    };
    auto* list = window.trialPanel().findChild<QComboBox*>();
    QVERIFY(list != nullptr);
    list->setCurrentIndex(1);  // as the user's pick shows it
    QCOMPARE(chooseAnswering(QMessageBox::Cancel), QString("Unsaved edits"));
    QCOMPARE(window.document().currentRecording(), 0);
    QCOMPARE(list->currentIndex(), 0);
    QCOMPARE(window.document().edits().settings.magnet_sigma_m, 0.004);
    QCOMPARE(chooseAnswering(QMessageBox::Discard), QString("Unsaved edits"));
    QCOMPARE(window.document().currentRecording(), 1);
    QVERIFY(!window.document().isModified());
    // A recording saved as its trial file opens as that file when chosen again, edits and all.
    QTemporaryDir saved;
    const QString path = saved.filePath("A-bench-half.trial.json");
    window.document().setSettings(edited, "Set magnet_sigma_m");
    QCOMPARE(window.document().save(path), QString());
    emit window.trialPanel().recordingChosen(0);
    QCOMPARE(window.document().currentRecording(), 0);
    emit window.trialPanel().recordingChosen(1);
    QCOMPARE(window.document().filePath(), path);
    QCOMPARE(window.document().edits().settings.magnet_sigma_m, 0.004);
  }
};

QTEST_MAIN(TestMainWindow)
#include "test_main_window.moc"
