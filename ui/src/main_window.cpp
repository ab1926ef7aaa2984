#include "imutrace/ui/main_window.hpp"

#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QDropEvent>
#include <QFileDialog>
#include <QGuiApplication>
#include <QHeaderView>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QSettings>
#include <QSplitter>
#include <QStatusBar>
#include <QTableView>
#include <QVBoxLayout>
#include <cmath>

#include "imutrace/nav/process.hpp"
#include "imutrace/session.hpp"
#include "imutrace/timing_report.hpp"
#include "imutrace/trial_file.hpp"
#include "imutrace/ui/stream_health_model.hpp"
#include "imutrace/ui/trajectory_scene.hpp"
#include "imutrace/ui/vtk_view.hpp"

namespace imutrace::ui {

MainWindow::MainWindow(QWidget* parent) : QMainWindow(parent), health_model_(new StreamHealthModel(this)) {
  setWindowTitle("imutrace");
  setAcceptDrops(true);

  auto* central = new QWidget(this);
  auto* layout = new QVBoxLayout(central);
  trial_choice_ = new QComboBox(central);
  trial_choice_->setToolTip("The recordings found in what was opened");
  trial_summary_ = new QLabel("Open a trial file, or drop MetaBase exports here.", central);
  trial_summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  health_view_ = new QTableView(central);
  health_view_->setModel(health_model_);
  health_view_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  health_view_->verticalHeader()->hide();
  health_view_->setSelectionBehavior(QAbstractItemView::SelectRows);
  warning_list_ = new QListWidget(central);
  auto* splitter = new QSplitter(Qt::Vertical, central);
  splitter->addWidget(health_view_);
  splitter->addWidget(warning_list_);
  splitter->setStretchFactor(0, 3);
  splitter->setStretchFactor(1, 1);
  layout->addWidget(trial_choice_);
  layout->addWidget(trial_summary_);
  layout->addWidget(new QLabel("<b>Timing health</b> (clock model per stream)", central));
  layout->addWidget(splitter, 1);
  setCentralWidget(central);
  connect(trial_choice_, qOverload<int>(&QComboBox::currentIndexChanged), this, &MainWindow::showTrial);

  if (QGuiApplication::platformName() != "offscreen") {
    scene_ = std::make_unique<TrajectoryScene>();
    auto* dock = new QDockWidget("3D", this);
    dock->setObjectName("3d");
    view_ = new VtkView(dock);
    view_->setRenderer(scene_->renderer());
    dock->setWidget(view_);
    addDockWidget(Qt::BottomDockWidgetArea, dock);
    resizeDocks({dock}, {420}, Qt::Vertical);
  }
  buildMenus();
  statusBar()->showMessage("Ready");
  restoreGeometry(QSettings().value("main_window/geometry").toByteArray());
}

MainWindow::~MainWindow() {
  // The view goes before the scene whose renderer it shows.
  delete view_;
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu("&File");
  file->addAction("&Open trial or CSV…", QKeySequence::Open, this, [this] { openWithDialog(false); });
  file->addAction("&Import MetaBase folder…", this, [this] { openWithDialog(true); });
  file->addSeparator();
  file->addAction("&Quit", QKeySequence::Quit, this, &QWidget::close);
  QMenu* help = menuBar()->addMenu("&Help");
  help->addAction("&About imutrace", this, [this] {
    QMessageBox::about(this, "About imutrace",
                       "imutrace: IMU logs to trustworthy 3D trajectories, for pneumatic-conveying studies.");
  });
}

void MainWindow::openWithDialog(bool folder) {
  QStringList paths;
  if (folder) {
    const QString dir = QFileDialog::getExistingDirectory(this, "Import MetaBase folder");
    if (!dir.isEmpty()) paths << dir;
  } else {
    paths = QFileDialog::getOpenFileNames(this, "Open", {}, "Trials and CSV files (*.json *.csv);;All files (*)");
  }
  if (paths.isEmpty()) return;
  const QString error = openInputs(paths);
  if (!error.isEmpty()) QMessageBox::warning(this, "Cannot open", error);
}

QString MainWindow::openInputs(const QStringList& paths) {
  std::vector<std::string> inputs;
  for (const auto& p : paths) inputs.push_back(p.toStdString());
  QApplication::setOverrideCursor(Qt::WaitCursor);
  auto imported = importInputs(inputs);
  QApplication::restoreOverrideCursor();
  if (!imported) {
    const QString message = QString::fromStdString(imported.error().str());
    statusBar()->showMessage(message);
    return message;
  }
  trials_ = std::move(*imported);
  const QSignalBlocker block(trial_choice_);
  trial_choice_->clear();
  for (const auto& t : trials_) trial_choice_->addItem(QString::fromStdString(t.name));
  trial_choice_->setVisible(trials_.size() > 1);
  showTrial(0);
  statusBar()->showMessage(QString("Opened %1 (%2 recording%3)")
                               .arg(paths.join(", "))
                               .arg(trials_.size())
                               .arg(trials_.size() == 1 ? "" : "s"));
  if (paths.size() == 1 && paths.front().endsWith(".json")) showTrajectory(paths.front());
  return {};
}

void MainWindow::showTrajectory(const QString& trial_file) {
  if (view_ == nullptr || trials_.empty()) return;
  const auto file = loadTrialFile(trial_file.toStdString());
  auto settings = file ? nav::settingsForTrial(*file) : Expected<nav::FilterSettings>(file.error());
  if (!settings) {
    statusBar()->showMessage(QString::fromStdString(settings.error().str()));
    return;
  }
  QApplication::setOverrideCursor(Qt::WaitCursor);
  const auto result = nav::processTrial(trials_.front(), *file, *settings);
  QApplication::restoreOverrideCursor();
  if (!result) {
    statusBar()->showMessage("No trajectory: " + QString::fromStdString(result.error().message));
    return;
  }
  scene_->show(*result, *file);
  view_->update();
}

int MainWindow::currentTrial() const {
  return trials_.empty() ? -1 : trial_choice_->currentIndex();
}

QStringList MainWindow::warnings() const {
  QStringList out;
  for (int i = 0; i < warning_list_->count(); ++i) out << warning_list_->item(i)->text();
  return out;
}

void MainWindow::showTrial(int index) {
  if (index < 0 || index >= static_cast<int>(trials_.size())) return;
  const Trial& trial = trials_[static_cast<std::size_t>(index)];
  setWindowTitle(QString("imutrace — %1").arg(QString::fromStdString(trial.name)));
  const auto health = timingHealth(trial);
  QString device;
  for (const auto& s : trial.streams) {
    if (!s.provenance.device_address.empty()) {
      device =
          QString(", device %1, firmware %2")
              .arg(QString::fromStdString(s.provenance.device_address), QString::fromStdString(s.provenance.firmware));
      break;
    }
  }
  trial_summary_->setText(QString("<b>%1</b>: %2 streams; time 0 is the first accelerometer row, epoch %3 ms%4")
                              .arg(QString::fromStdString(trial.name).toHtmlEscaped())
                              .arg(trial.streams.size())
                              .arg(std::llround(trial.origin_epoch_s * 1e3))
                              .arg(device));
  warning_list_->clear();
  for (const auto& w : trial.warnings) warning_list_->addItem(QString::fromStdString(w.str()));
  for (const auto& h : health) {
    for (const auto& w : h.warnings) warning_list_->addItem(QString::fromStdString(h.sensor + ": " + w));
  }
  if (warning_list_->count() == 0) warning_list_->addItem("No timing problems found.");
  health_model_->setHealth(health);
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  QStringList paths;
  for (const QUrl& url : event->mimeData()->urls())
    if (url.isLocalFile()) paths << url.toLocalFile();
  if (paths.isEmpty()) return;
  const QString error = openInputs(paths);
  if (!error.isEmpty()) QMessageBox::warning(this, "Cannot open", error);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  QSettings().setValue("main_window/geometry", saveGeometry());
  QMainWindow::closeEvent(event);
}

}  // namespace imutrace::ui
