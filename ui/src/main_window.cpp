#include "imutrace/ui/main_window.hpp"

#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QFileInfo>
#include <QGuiApplication>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QScreen>
#include <QSettings>
#include <QStatusBar>
#include <QToolBar>
#include <QToolButton>
#include <array>
#include <utility>

#include "imutrace/io/atomic_file.hpp"
#include "imutrace/io/process_outputs.hpp"
#include "imutrace/ui/calibration_panel.hpp"
#include "imutrace/ui/export_dialog.hpp"
#include "imutrace/ui/filter_panel.hpp"
#include "imutrace/ui/help.hpp"
#include "imutrace/ui/phase_panel.hpp"
#include "imutrace/ui/results_panel.hpp"
#include "imutrace/ui/signal_charts.hpp"
#include "imutrace/ui/study_panel.hpp"
#include "imutrace/ui/trajectory_scene.hpp"
#include "imutrace/ui/trial_document.hpp"
#include "imutrace/ui/trial_panel.hpp"
#include "imutrace/ui/vtk_view.hpp"

namespace imutrace::ui {
namespace {

constexpr int kRecentFiles = 8;
constexpr int kLayoutVersion = 3;  ///< bump when the docks change: an old saved layout is then ignored
/// The 3D view's stretch across the path; a 2 cm pipe over metres shows nothing at true scale.
constexpr std::array<double, 3> kAcrossScales{1, 10, 50};

}  // namespace

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent), document_(new TrialDocument(this)) {
  setWindowTitle("imutrace");
  setAcceptDrops(true);
  setDockOptions(QMainWindow::AnimatedDocks | QMainWindow::AllowTabbedDocks | QMainWindow::AllowNestedDocks);
  buildDocks();
  buildMenus();
  // A still label, always there: an animated busy bar would repaint the window continuously,
  // and with the 3D view in it every repaint composes the whole window through OpenGL (under
  // llvmpipe that took the GUI thread from the processing's result for ~60 ms per update).
  busy_ = new QLabel(this);
  busy_->setMinimumWidth(110);
  busy_->setToolTip("Processing runs in the background; a newer change cancels a stale run");
  statusBar()->addPermanentWidget(busy_);
  cancel_ = new QToolButton(this);
  cancel_->setText("Cancel");
  cancel_->setToolTip("Stop the import or the processing in progress");
  cancel_->setEnabled(false);
  connect(cancel_, &QToolButton::clicked, this, [this] {
    if (document_->isOpening()) {
      open_cancelled_ = true;  // asked for: finishOpening() says so in the status bar only
      document_->cancelOpen();
    } else {
      document_->cancelProcessing();
    }
  });
  statusBar()->addPermanentWidget(cancel_);
  statusBar()->showMessage("Ready");
  connect(document_, &TrialDocument::processingStarted, this, [this] {
    busy_->setText("processing…");
    cancel_->setEnabled(true);
  });
  connect(document_, &TrialDocument::resultChanged, this, [this] {
    if (!document_->isProcessing()) {
      busy_->setText(document_->processingError().isEmpty() ? "up to date"
                     : document_->result()                  ? "not up to date"
                                                            : "failed");
      cancel_->setEnabled(false);
    }
    // A failure stays in the status bar until a run succeeds (an undo, a better setting): then it
    // no longer describes what is shown.
    if (const QString error = document_->processingError(); !error.isEmpty()) {
      statusBar()->showMessage(error);
      shown_processing_error_ = error;
    } else if (!document_->isProcessing() && !shown_processing_error_.isEmpty()) {
      if (statusBar()->currentMessage() == shown_processing_error_) statusBar()->clearMessage();
      shown_processing_error_.clear();
    }
    showResultIn3d();
  });
  connect(document_, &TrialDocument::opened, this, &MainWindow::finishOpening);
  // A calibration applied in the background (the Calibration panel's, or an autosave's on
  // recovery) that could not be is said, whoever asked for it.
  connect(document_, &TrialDocument::calibrationApplied, this, [this](const QString& error) {
    if (!error.isEmpty()) statusBar()->showMessage("calibration not applied: " + error);
  });
  connect(document_, &TrialDocument::modifiedChanged, this, &MainWindow::updateTitle);
  connect(document_, &TrialDocument::trialChanged, this, &MainWindow::updateTitle);
  const auto enable_trial_actions = [this] {
    for (QAction* action : trial_actions_) action->setEnabled(document_->trial() != nullptr);
  };
  enable_trial_actions();
  connect(document_, &TrialDocument::trialChanged, this, enable_trial_actions);
  connect(document_, &TrialDocument::trialChanged, this, [this] {
    frame_3d_ = true;
    // Until its first result the 3D view shows the new trial's path, not the last trial's
    // trajectory or failure.
    if (view_ == nullptr || document_->trial() == nullptr) return;
    scene_->showPath(document_->file());
    scene_->setAcrossPathScale(across_scale_);
    scene_->setCaption("Processing…");
    view_->update();
  });

  default_state_ = saveState(kLayoutVersion);
  QSettings settings;
  if (!restoreGeometry(settings.value("main_window/geometry").toByteArray())) {
    // The first start: most of the screen it opens on, as large as 1600×1000.
    const QRect screen = QGuiApplication::primaryScreen()->availableGeometry();
    resize(std::min(1600, screen.width() * 9 / 10), std::min(1000, screen.height() * 9 / 10));
  }
  layout_set_ = restoreState(settings.value("main_window/state").toByteArray(), kLayoutVersion);
}

void MainWindow::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  if (layout_set_) return;
  layout_set_ = true;
  resetLayout();
}

void MainWindow::resetLayout() {
  // The docks as built, then their shares of the window: panels, charts, 3D side by side.
  restoreState(default_state_, kLayoutVersion);
  for (QDockWidget* d : findChildren<QDockWidget*>()) d->setFloating(false);
  const int w = width(), h = height();
  QList<QDockWidget*> across{findChild<QDockWidget*>("trial"), findChild<QDockWidget*>("signals")};
  QList<int> widths{w * 22 / 100, w * 46 / 100};
  if (auto* three_d = findChild<QDockWidget*>("3d")) across << three_d, widths << w * 32 / 100;
  resizeDocks(across, widths, Qt::Horizontal);
  resizeDocks({findChild<QDockWidget*>("signals"), findChild<QDockWidget*>("results")}, {h * 70 / 100, h * 30 / 100},
              Qt::Vertical);
  resizeDocks({findChild<QDockWidget*>("trial"), findChild<QDockWidget*>("filter")}, {h * 45 / 100, h * 55 / 100},
              Qt::Vertical);
}

// Defined where the scene is a complete type.
MainWindow::~MainWindow() = default;

void MainWindow::buildDocks() {
  const auto dock = [this](const QString& title, const QString& name, QWidget* content, Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(name);
    content->setParent(d);
    d->setWidget(content);
    addDockWidget(area, d);
    return d;
  };
  trial_panel_ = new TrialPanel(document_);
  connect(trial_panel_, &TrialPanel::recordingChosen, this, &MainWindow::selectRecording);
  charts_ = new SignalCharts(document_);
  phase_panel_ = new PhasePanel(document_);
  filter_panel_ = new FilterPanel(document_);
  results_panel_ = new ResultsPanel(document_);
  calibration_panel_ = new CalibrationPanel(document_);
  study_panel_ = new StudyPanel;
  QDockWidget* trial = dock("Trial", "trial", trial_panel_, Qt::LeftDockWidgetArea);
  QDockWidget* calibration = dock("Calibration", "calibration", calibration_panel_, Qt::LeftDockWidgetArea);
  QDockWidget* filter = dock("Filter", "filter", filter_panel_, Qt::LeftDockWidgetArea);
  QDockWidget* phases = dock("Phases", "phases", phase_panel_, Qt::LeftDockWidgetArea);
  QDockWidget* signals_dock = dock("Signals", "signals", charts_, Qt::RightDockWidgetArea);
  QDockWidget* results = dock("Results", "results", results_panel_, Qt::RightDockWidgetArea);
  QDockWidget* study = dock("Study", "study", study_panel_, Qt::RightDockWidgetArea);
  tabifyDockWidget(trial, calibration);
  tabifyDockWidget(filter, phases);
  trial->raise();
  filter->raise();
  if (QGuiApplication::platformName() != "offscreen") {
    scene_ = std::make_unique<TrajectoryScene>();
    view_ = new VtkView;
    view_->setRenderer(scene_->renderer());
    auto* holder = new QMainWindow;  // for the view's own toolbar
    holder->setCentralWidget(view_);
    QToolBar* views = holder->addToolBar("3D views");
    const auto standard = [this](TrajectoryScene::View v) {
      scene_->setView(v);
      view_->update();
    };
    views->addAction("Side", this, [=] { standard(TrajectoryScene::View::Side); });
    views->addAction("Top", this, [=] { standard(TrajectoryScene::View::Top); });
    views->addAction("Along the path", this, [=] { standard(TrajectoryScene::View::AlongPath); });
    views->addSeparator();
    QAction* sigma = views->addAction("σ tube");
    sigma->setCheckable(true);
    sigma->setToolTip("A translucent tube of the position's σ around the estimate");
    connect(sigma, &QAction::toggled, this, [this](bool on) {
      scene_->setSigmaTubeShown(on);
      view_->update();
    });
    auto* across = new QComboBox(views);
    for (const double f : kAcrossScales) across->addItem(QString("across ×%1").arg(f));
    across->setCurrentIndex(1);
    across->setToolTip("Stretch what lies across the path (the pipe's width), not along it");
    views->addWidget(across);
    connect(across, &QComboBox::activated, this, [this](int i) {
      across_scale_ = kAcrossScales[static_cast<std::size_t>(i)];
      scene_->setAcrossPathScale(across_scale_);
      view_->update();
    });
    QDockWidget* three_d = dock("3D", "3d", holder, Qt::RightDockWidgetArea);
    splitDockWidget(signals_dock, three_d, Qt::Horizontal);
    connect(charts_, &SignalCharts::timeCursorChanged, this, [this](double t) {
      scene_->setTimeCursor(t);
      view_->update();
    });
  }
  splitDockWidget(signals_dock, results, Qt::Vertical);
  tabifyDockWidget(results, study);
  results->raise();
  connect(study_panel_, &StudyPanel::openTrialRequested, this, [this](const QString& path) { open({path}); });
  connect(charts_, &SignalCharts::timeCursorChanged, phase_panel_, &PhasePanel::setTimeCursor);
  connect(charts_, &SignalCharts::statusMessage, statusBar(),
          [this](const QString& m) { statusBar()->showMessage(m); });
  connect(phase_panel_, &PhasePanel::statusMessage, statusBar(),
          [this](const QString& m) { statusBar()->showMessage(m); });
  connect(filter_panel_, &FilterPanel::statusMessage, statusBar(),
          [this](const QString& m) { statusBar()->showMessage(m); });
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("&Open trial or CSV…", QKeySequence::Open, this, [this] { openWithDialog(false); });
  file->addAction("&Import MetaBase folder…", this, [this] { openWithDialog(true); });
  file->addAction("Calibrations &folder…", this, [this] {
    const QString current = TrialDocument::calibrationsFolder();
    const QString dir = QFileDialog::getExistingDirectory(
        this, "A folder of calibration files: each imported board gets its own (by MAC)",
        current.isEmpty() ? trialFolder() : current);
    if (dir.isEmpty()) return;
    TrialDocument::setCalibrationsFolder(dir);
    statusBar()->showMessage("Calibrations of each board are taken from " + dir + " on import");
  });
  recent_menu_ = file->addMenu("Open &recent");
  file->addAction("Process a s&tudy (folder of trials)…", this, [this] {
    const QString dir =
        QFileDialog::getExistingDirectory(this, "Study: a folder searched for trial.json files", trialFolder());
    if (dir.isEmpty()) return;
    study_panel_->parentWidget()->show();
    study_panel_->parentWidget()->raise();
    study_panel_->process({dir});
  });
  fillRecentMenu();
  file->addSeparator();
  QAction* save = file->addAction("&Save", QKeySequence::Save, this, [this] {
    if (document_->filePath().isEmpty()) {
      saveAs();
    } else if (const QString error = document_->save(); !error.isEmpty()) {
      QMessageBox::warning(this, "Cannot save", error);
    } else {
      statusBar()->showMessage("Saved " + document_->filePath());
    }
  });
  QAction* save_as = file->addAction("Save &as…", QKeySequence::SaveAs, this, &MainWindow::saveAs);
  file->addSeparator();
  QMenu* exports = file->addMenu("&Export");
  trial_actions_ = {save, save_as, exports->menuAction()};
  exports->addAction("Chart or 3D view as PNG, SVG or PDF…", this, &MainWindow::exportWithDialog);
  exports->addAction("Visible range as CSV…", this, [this] {
    const QString path = QFileDialog::getSaveFileName(
        this, "Visible range", QDir(trialFolder()).filePath("trajectory-range.csv"), "CSV (*.csv)");
    if (path.isEmpty()) return;
    reportExport(path, exportVisibleCsv(path));
  });
  exports->addAction("&All plots and CSV files…", this, [this] {
    const QString name = document_->trial() ? QString::fromStdString(document_->trial()->name) : "trial";
    ExportDialog dialog(ExportDialog::Mode::AllIntoFolder, {}, QDir(trialFolder()).filePath(name + "-export"), this);
    if (dialog.exec() != QDialog::Accepted) return;
    const ExportRequest r = dialog.request();
    if (document_->isProcessing()) statusBar()->showMessage("Exporting once the processing in progress ends…");
    // Of the trial it was asked for: another opened (or recalibrated) meanwhile is not exported.
    document_->whenProcessed(this, [this, r, asked_of = document_->trial()] {
      reportExport(r.path, document_->trial() == asked_of ? exportAll(r.path, r.pixels, r.dpi)
                                                          : "not exported: the trial changed while it was processing");
    });
  });
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);

  QMenu* edit = menuBar()->addMenu("&Edit");
  QAction* undo = document_->undoStack()->createUndoAction(this, "&Undo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = document_->undoStack()->createRedoAction(this, "&Redo");
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  edit->addAction("Phases back to detection", document_, &TrialDocument::resetPhases);

  view_menu_ = menuBar()->addMenu("&View");
  view_menu_->addAction("Reset zoom", QKeySequence(Qt::Key_Home), charts_, &SignalCharts::resetTimeRange);
  view_menu_->addAction("Reset &layout", this, &MainWindow::resetLayout);
  view_menu_->addSeparator();
  for (QDockWidget* d : findChildren<QDockWidget*>()) view_menu_->addAction(d->toggleViewAction());

  QMenu* help = menuBar()->addMenu("&Help");
  help->addAction("&Mouse and keys", QKeySequence::HelpContents, this,
                  [this] { makeMouseAndKeysDialog(this)->show(); });
  help->addAction("&User guide", this, [this] { makeUserGuideDialog(this)->show(); });
  help->addSeparator();
  help->addAction("&About imutrace", this, [this] {
    QMessageBox::about(this, "About imutrace",
                       "imutrace " IMUTRACE_VERSION
                       ": IMU logs to trustworthy 3D trajectories, for pneumatic-conveying studies.");
  });
}

void MainWindow::openWithDialog(bool folder) {
  QStringList paths;
  if (folder) {
    const QString dir = QFileDialog::getExistingDirectory(this, "Import MetaBase folder", trialFolder());
    if (!dir.isEmpty()) paths << dir;
  } else {
    paths = QFileDialog::getOpenFileNames(this, "Open", trialFolder(),
                                          "Trials and CSV files (*.json *.csv);;All files (*)");
  }
  if (!paths.isEmpty()) open(paths);
}

void MainWindow::open(const QStringList& paths) {
  if (!settleUnsavedEdits()) {
    emit opened("kept the current trial");
    return;
  }
  // Imported in the background: the window stays live (and the import can be cancelled, or
  // replaced by a newer open; finishOpening() hears of the newest only).
  opening_ = paths;
  statusBar()->showMessage("Importing " + paths.join(", ") + "…");
  busy_->setText("importing…");
  cancel_->setEnabled(true);
  document_->openInBackground(paths);
}

void MainWindow::finishOpening(const QString& error) {
  const QStringList paths = std::exchange(opening_, {});
  const bool cancelled = std::exchange(open_cancelled_, false);
  busy_->setText(document_->isProcessing() ? "processing…" : "");
  cancel_->setEnabled(document_->isProcessing());
  if (!error.isEmpty()) {
    statusBar()->showMessage(error);
    if (interactive_ && !cancelled) QMessageBox::warning(this, "Cannot open", error);
    emit opened(error);
    return;
  }
  statusBar()->showMessage(QString("Opened %1 (%2 recording%3)%4")
                               .arg(paths.join(", "))
                               .arg(document_->recordingCount())
                               .arg(document_->recordingCount() == 1 ? "" : "s")
                               .arg(document_->openNote().isEmpty() ? "" : "; " + document_->openNote()));
  for (const QString& p : paths) rememberRecent(QFileInfo(p).absoluteFilePath());
  const QFileInfo first(paths.front());
  QSettings().setValue("last_folder", first.isDir() ? first.absoluteFilePath() : first.absolutePath());
  if (interactive_ && document_->hasRecoverableAutosave()) {
    const auto answer = QMessageBox::question(
        this, "Recover edits",
        "Edits of this trial were autosaved but not saved (imutrace may have stopped unexpectedly). Recover them?");
    if (answer == QMessageBox::Yes) {
      if (const QString e = document_->recoverAutosave(); !e.isEmpty()) QMessageBox::warning(this, "Recover", e);
    } else {
      document_->discardAutosave();  // declined: not asked again
    }
  }
  emit opened({});
}

void MainWindow::rememberRecent(const QString& path) {
  QSettings settings;
  QStringList recent = settings.value("recent_files").toStringList();
  recent.removeAll(path);
  recent.prepend(path);
  while (recent.size() > kRecentFiles) recent.removeLast();
  settings.setValue("recent_files", recent);
  fillRecentMenu();
}

void MainWindow::fillRecentMenu() {
  recent_menu_->clear();
  const QStringList recent = QSettings().value("recent_files").toStringList();
  for (const QString& path : recent) {
    recent_menu_->addAction(path, this, [this, path] { open({path}); });
  }
  recent_menu_->setEnabled(!recent.isEmpty());
}

QString MainWindow::trialFolder() const {
  if (!document_->filePath().isEmpty()) return QFileInfo(document_->filePath()).absolutePath();
  const QString last = QSettings().value("last_folder").toString();
  return !last.isEmpty() && QFileInfo(last).isDir() ? last : QDir::homePath();
}

void MainWindow::reportExport(const QString& path, const QString& error) {
  if (error.isEmpty()) {
    statusBar()->showMessage("Exported " + path);
  } else {
    statusBar()->showMessage("Export failed: " + error);
    QMessageBox::warning(this, "Export", error);
  }
}

bool MainWindow::saveAs() {
  // A folder's trial.json is the trial the folder opens as: a recording of a folder of several is
  // offered a name of its own, so that the folder still opens as all of them.
  const QString name =
      document_->recordingCount() > 1
          ? QString::fromStdString(document_->trial()->name).replace(QChar('/'), QChar('_')) + ".trial.json"
          : QString("trial.json");
  const QString start = document_->filePath().isEmpty() ? QDir(trialFolder()).filePath(name) : document_->filePath();
  const QString path = QFileDialog::getSaveFileName(this, "Save trial file", start, "Trial files (*.json)");
  if (path.isEmpty()) return false;
  if (const QString error = document_->save(path); !error.isEmpty()) {
    QMessageBox::warning(this, "Cannot save", error);
    return false;
  }
  statusBar()->showMessage("Saved " + path);
  rememberRecent(path);
  return true;
}

bool MainWindow::settleUnsavedEdits() {
  const bool never_saved = document_->trial() != nullptr && document_->filePath().isEmpty();
  if (!interactive_ || (!document_->isModified() && !never_saved)) return true;
  const QString question =
      document_->isModified()
          ? "The trial has edits (phases, filter settings, calibration) that are not saved. Save them?"
          : "This recording was never saved as a trial file (which keeps its phases, settings, path and "
            "landmarks). Save it?";
  const auto answer = QMessageBox::question(this, document_->isModified() ? "Unsaved edits" : "Never saved", question,
                                            QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Discard) {
    document_->discardAutosave();  // a normal close leaves nothing to recover
    return true;
  }
  if (document_->filePath().isEmpty()) return saveAs();
  const QString error = document_->save();
  if (!error.isEmpty()) QMessageBox::warning(this, "Cannot save", error);
  return error.isEmpty();
}

void MainWindow::updateTitle() {
  const Trial* trial = document_->trial();
  setWindowTitle(
      trial ? QString("imutrace — %1%2").arg(QString::fromStdString(trial->name), document_->isModified() ? " *" : "")
            : QString("imutrace"));
}

void MainWindow::showResultIn3d() {
  const auto result = document_->result();
  if (view_ == nullptr || document_->trial() == nullptr) return;
  if (!result) {
    if (document_->processingError().isEmpty()) return;  // still to come
    // A failure is said over the scene: the last good trajectory stays, else the path alone.
    if (document_->staleResult()) {
      scene_->setCaption("Processing failed: this is the last\ngood result, of earlier inputs");
    } else {
      scene_->showPath(document_->file());
      scene_->setAcrossPathScale(across_scale_);
      scene_->setCaption("No trajectory: processing failed\n(the Results panel says why)");
    }
    view_->update();
    return;
  }
  scene_->setCaption({});
  // A new trial is framed; a new result of the same one keeps the user's camera.
  if (std::exchange(frame_3d_, false)) {
    scene_->show(*result, document_->file(), TrajectoryScene::Camera::Frame);
    scene_->setAcrossPathScale(across_scale_);
  } else {
    scene_->show(*result, document_->file(), TrajectoryScene::Camera::Keep);
  }
  view_->update();
}

void MainWindow::exportWithDialog() {
  std::vector<std::pair<QString, QString>> targets;
  for (const QString& id : charts_->shownPlots()) targets.emplace_back(id, charts_->plot(id)->title);
  if (scene_ && document_->result()) targets.emplace_back(kExport3dView, "3D view");
  if (targets.empty()) {
    statusBar()->showMessage("Nothing to export: no chart is shown");
    return;
  }
  ExportDialog dialog(ExportDialog::Mode::OneFile, targets, trialFolder(), this);
  // A failed export opens the dialog again as it was, to mend the path or the size.
  while (dialog.exec() == QDialog::Accepted) {
    const ExportRequest r = dialog.request();
    const QString error = r.target == kExport3dView
                              ? scene_->renderToPng(r.path, r.pixels.width(), r.pixels.height())
                              : charts_->exportPlot(r.target, r.path, r.pixels, r.dpi, r.with_cursors);
    reportExport(r.path, error);
    if (error.isEmpty()) return;
  }
}

QString MainWindow::exportAll(const QString& folder, QSize chart_pixels, int dpi) {
  if (document_->isProcessing()) return "still processing: export once the result is there";
  // A result beside an error is of earlier inputs (the newest run was cancelled): not theirs.
  const auto result = document_->result();
  if (!result || !document_->processingError().isEmpty()) return "nothing to export: " + document_->processingError();
  if (!QDir().mkpath(folder)) return folder + ": cannot create the folder";
  if (auto error = nav::writeProcessOutputs(*result, document_->file(), folder.toStdString()))
    return QString::fromStdString(error->str());
  // Every plot, those hidden too, shown for the export and hidden again.
  const std::vector<QString> shown = charts_->shownPlots();
  for (const QString& id : charts_->availablePlots()) charts_->setPlotShown(id, true);
  QString error;
  for (const QString& id : charts_->availablePlots()) {
    for (const char* suffix : {".png", ".svg", ".pdf"}) {
      if (error.isEmpty()) error = charts_->exportPlot(id, folder + "/" + id + suffix, chart_pixels, dpi);
    }
  }
  for (const QString& id : charts_->availablePlots())
    charts_->setPlotShown(id, std::find(shown.begin(), shown.end(), id) != shown.end());
  // The 3D view as wide as the charts, in the 16:10 of a screen.
  if (error.isEmpty() && scene_)
    error = scene_->renderToPng(folder + "/3d.png", chart_pixels.width(), chart_pixels.width() * 10 / 16);
  return error;
}

QString MainWindow::exportVisibleCsv(const QString& path) {
  const auto result = document_->result();
  if (!result) return "nothing to export: " + document_->processingError();
  const nav::Trajectory& shown = result->estimate ? *result->estimate : result->baseline;
  const auto [t0, t1] = charts_->timeRange();
  const auto error = writeFileAtomically(path.toStdString(), nav::trajectoryCsv(nav::trajectoryBetween(shown, t0, t1)));
  return error ? QString::fromStdString(error->str()) : QString();
}

void MainWindow::selectRecording(int index) {
  if (index == document_->currentRecording()) return;
  // The recordings of a folder are never saved as they are read: only edits are asked about.
  if (document_->isModified() && !settleUnsavedEdits()) {
    trial_panel_->showCurrentRecording();
    return;
  }
  document_->selectRecording(index);
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  QStringList paths;
  for (const QUrl& url : event->mimeData()->urls())
    if (url.isLocalFile()) paths << url.toLocalFile();
  if (!paths.isEmpty()) open(paths);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (!settleUnsavedEdits()) {
    event->ignore();
    return;
  }
  QSettings settings;
  settings.setValue("main_window/geometry", saveGeometry());
  settings.setValue("main_window/state", saveState(kLayoutVersion));
  QMainWindow::closeEvent(event);
}

}  // namespace imutrace::ui
