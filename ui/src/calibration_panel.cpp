#include "imutrace/ui/calibration_panel.hpp"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFutureWatcher>
#include <QGuiApplication>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QTextBrowser>
#include <QVBoxLayout>
#include <QtConcurrent/QtConcurrentRun>

#include "imutrace/diagnostic.hpp"
#include "imutrace/io/calibration_file.hpp"
#include "imutrace/io/recordings.hpp"
#include "imutrace/ui/calibration_scene.hpp"
#include "imutrace/ui/trial_document.hpp"
#include "imutrace/ui/vtk_view.hpp"

namespace imutrace::ui {
namespace {

enum Sensor { Accelerometer, Gyroscope, Magnetometer };

QString sensorHtml(const SensorCalibration& s, double scale, const QString& unit) {
  if (!s.fitted) return "<p>Not fitted: " + QString::fromStdString(s.verdict).toHtmlEscaped() + "</p>";
  QString html =
      "<p>Verdict: <b>" + QString::fromStdString(s.verdict).toHtmlEscaped() + "</b></p><table cellspacing=4>";
  for (int r = 0; r < 3; ++r) {
    html += "<tr><td>" + QString(r == 0 ? "M" : "") + "</td>";
    for (int c = 0; c < 3; ++c) html += QString("<td align=right>%1</td>").arg(s.matrix(r, c), 0, 'f', 5);
    html += QString("<td>&nbsp;&nbsp;%1</td><td align=right>%2</td><td>%3</td></tr>")
                .arg(r == 0 ? "bias" : "")
                .arg(s.bias[r] * scale, 0, 'f', 4)
                .arg(unit);
  }
  html += "</table><p>";
  for (const auto& [key, value] : s.quality.items()) {
    if (key == "pose_residuals_mps2") continue;  // in the table
    html += QString::fromStdString(key) + ": " + QString::fromStdString(value.dump()).toHtmlEscaped() + "<br>";
  }
  return html + "</p>";
}

}  // namespace

CalibrationPanel::CalibrationPanel(TrialDocument* document, QWidget* parent)
    : QWidget(parent), document_(document), scene_(std::make_unique<CalibrationScene>()) {
  auto* layout = new QVBoxLayout(this);
  auto* choice = new QHBoxLayout;
  which_ = new QComboBox(this);
  which_->addItems({"Applied to this trial", "Fitted from a recording"});
  sensor_ = new QComboBox(this);
  sensor_->addItems({"Accelerometer", "Gyroscope", "Magnetometer"});
  choice->addWidget(which_, 1);
  choice->addWidget(sensor_, 1);
  layout->addLayout(choice);
  auto* split = new QSplitter(Qt::Vertical, this);
  if (QGuiApplication::platformName() != "offscreen") {
    view_ = new VtkView(split);
    // The panel shares a laptop screen's height with the filter's: under 140 px the fit's axes
    // and their labels overlap.
    view_->setMinimumSize(120, 140);
    view_->setRenderer(scene_->renderer());
    split->addWidget(view_);
  }
  // The fit's figures and its poses share the space under the picture.
  auto* details = new QTabWidget(split);
  details->setDocumentMode(true);
  text_ = new QTextBrowser(details);
  text_->setMinimumHeight(40);
  poses_ = new QTableWidget(0, 4, details);
  poses_->setMinimumHeight(40);
  details->addTab(text_, "Fit");
  details->addTab(poses_, "Poses");
  poses_->setHorizontalHeaderLabels({"Pose", "From (s)", "To (s)", "Residual (m/s²)"});
  poses_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  poses_->verticalHeader()->hide();
  poses_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  split->addWidget(details);
  split->setStretchFactor(0, 3);  // the fit's picture first
  layout->addWidget(split, 1);
  // The lab's figures the fit holds the poses to, kept between sessions.
  auto* figures = new QHBoxLayout;
  const CalibrationOptions defaults;
  gravity_ = new QDoubleSpinBox(this);
  gravity_->setRange(9.7, 9.9);
  gravity_->setDecimals(5);
  gravity_->setSingleStep(0.0001);
  gravity_->setSuffix(" m/s²");
  gravity_->setToolTip("Local gravity the accelerometer's poses are fitted to (e.g. from a gravity model of the lab)");
  field_ = new QDoubleSpinBox(this);
  field_->setRange(20, 70);
  field_->setDecimals(2);
  field_->setSuffix(" µT");
  field_->setToolTip("Local magnetic field magnitude the magnetometer is fitted to (e.g. from NOAA's WMM)");
  const QSettings settings;
  gravity_->setValue(settings.value("calibration/gravity_mps2", defaults.gravity_mps2).toDouble());
  field_->setValue(settings.value("calibration/field_uT", defaults.field_T * 1e6).toDouble());
  figures->addWidget(new QLabel("Gravity", this));
  figures->addWidget(gravity_, 1);
  figures->addWidget(new QLabel("Field", this));
  figures->addWidget(field_, 1);
  layout->addLayout(figures);
  connect(gravity_, &QDoubleSpinBox::valueChanged, this,
          [](double value) { QSettings().setValue("calibration/gravity_mps2", value); });
  connect(field_, &QDoubleSpinBox::valueChanged, this,
          [](double value) { QSettings().setValue("calibration/field_uT", value); });
  auto* buttons = new QHBoxLayout;
  fit_ = new QPushButton("Calibrate…", this);
  fit_->setToolTip("A recording of 14 or more still poses, turned by hand between them (see the README)");
  auto* apply = new QPushButton("Save and apply…", this);
  apply->setToolTip("Saves the fitted calibration and imports the trial again through it");
  buttons->addWidget(fit_);
  buttons->addWidget(apply);
  buttons->addStretch(1);
  layout->addLayout(buttons);
  // What the buttons start ends in the background: its failure is told when it is known.
  const auto warnIfFailed = [this](const QString& error) {
    if (!error.isEmpty()) QMessageBox::warning(this, "Calibration", error);
  };
  connect(fit_, &QPushButton::clicked, this, [this, warnIfFailed] {
    const QString dir = QFileDialog::getExistingDirectory(this, "Calibration recording (MetaBase folder)");
    if (dir.isEmpty()) return;
    connect(this, &CalibrationPanel::fitted, this, warnIfFailed, Qt::SingleShotConnection);
    calibrateFrom({dir});
  });
  connect(apply, &QPushButton::clicked, this, [this, warnIfFailed] {
    if (!fitted_) return;
    const QString path = QFileDialog::getSaveFileName(this, "Save calibration", "calibration.json", "JSON (*.json)");
    if (path.isEmpty()) return;
    const auto applied =
        connect(document_, &TrialDocument::calibrationApplied, this, warnIfFailed, Qt::SingleShotConnection);
    if (const QString error = saveAndApply(path); !error.isEmpty()) {
      disconnect(applied);  // nothing was applied
      QMessageBox::warning(this, "Calibration", error);
    }
  });
  connect(which_, &QComboBox::activated, this, &CalibrationPanel::refresh);
  connect(sensor_, &QComboBox::activated, this, &CalibrationPanel::refresh);
  connect(document_, &TrialDocument::trialChanged, this, [this] {
    const Trial* trial = document_->trial();
    applied_.reset();
    if (trial && !trial->calibration.empty()) {
      if (auto c = loadCalibration(trial->calibration)) applied_ = std::move(*c);
    }
    refresh();
  });
  refresh();
}

// Defined where the scene is a complete type.
CalibrationPanel::~CalibrationPanel() = default;

const Calibration* CalibrationPanel::shown() const {
  const std::optional<Calibration>& c = which_->currentIndex() == 0 ? applied_ : fitted_;
  return c ? &*c : nullptr;
}

CalibrationOptions CalibrationPanel::fitOptions() const {
  CalibrationOptions options;
  options.gravity_mps2 = gravity_->value();
  options.field_T = field_->value() * 1e-6;
  return options;
}

void CalibrationPanel::setFitOptions(const CalibrationOptions& options) {
  gravity_->setValue(options.gravity_mps2);
  field_->setValue(options.field_T * 1e6);
}

void CalibrationPanel::calibrateFrom(const QStringList& paths) {
  const CalibrationOptions options = fitOptions();
  std::vector<std::string> inputs;
  for (const QString& p : paths) inputs.push_back(p.toStdString());
  struct Fit {
    std::optional<Trial> recording;
    std::optional<Calibration> calibration;
    QString error;
  };
  auto* watcher = new QFutureWatcher<std::shared_ptr<Fit>>(this);
  connect(watcher, &QFutureWatcher<std::shared_ptr<Fit>>::finished, this, [this, watcher] {
    watcher->deleteLater();
    fit_->setEnabled(true);
    const std::shared_ptr<Fit> fit = watcher->result();
    if (fit->calibration) {
      fitted_ = std::move(fit->calibration);
      recording_ = std::move(fit->recording);
      which_->setCurrentIndex(1);
      refresh();
    }
    emit fitted(fit->error);
  });
  fit_->setEnabled(false);  // one fit at a time
  watcher->setFuture(QtConcurrent::run([inputs, options] {
    auto out = std::make_shared<Fit>();
    const auto fail = [&](const std::string& why) { out->error = QString::fromStdString(why); };
    if (const auto thrown = failureThrownBy([&] {
          auto recordings = importInputs(inputs);
          if (!recordings) return fail(recordings.error().str());
          auto calibration = calibrate(recordings->front(), options);
          if (!calibration) return fail(calibration.error().str());
          out->calibration = std::move(*calibration);
          out->recording = std::move(recordings->front());
        })) {
      fail(*thrown);
    }
    return out;
  }));
}

QString CalibrationPanel::saveAndApply(const QString& path) {
  if (!fitted_) return "no calibration fitted yet";
  if (auto error = saveCalibration(*fitted_, path.toStdString())) return QString::fromStdString(error->str());
  document_->applyCalibration(path);
  return {};
}

void CalibrationPanel::refresh() {
  const Calibration* c = shown();
  poses_->setRowCount(0);
  if (c == nullptr) {
    text_->setHtml(which_->currentIndex() == 0
                       ? "<p>No calibration is applied: the values are as the sensors wrote them. Fit one from a "
                         "recording of still poses, or name one in the trial file (\"calibration\").</p>"
                       : "<p>Nothing fitted yet: <i>Calibrate from a recording…</i></p>");
    scene_->show({}, {}, 1, 1, "");
    if (view_) view_->update();
    return;
  }
  const Sensor sensor = static_cast<Sensor>(sensor_->currentIndex());
  const SensorCalibration& s = sensor == Accelerometer ? c->accelerometer
                               : sensor == Gyroscope   ? c->gyroscope
                                                       : c->magnetometer;
  const double scale = sensor == Magnetometer ? 1e6 : 1.0;
  const QString unit = sensor == Accelerometer ? "m/s²" : sensor == Gyroscope ? "rad/s" : "µT";
  text_->setHtml(QString("<p>From %1, %2 still poses; gravity %3 m/s², field %4 µT.</p>")
                     .arg(QString::fromStdString(c->source).toHtmlEscaped())
                     .arg(c->poses.size())
                     .arg(c->inputs.gravity_mps2)
                     .arg(c->inputs.field_T * 1e6) +
                 sensorHtml(s, scale, unit));
  // The raw readings the fit saw: the accelerometer's poses, the magnetometer's samples (of the
  // recording fitted here), and nothing for the gyroscope (its fit uses the turns).
  std::vector<Eigen::Vector3d> raw;
  if (sensor == Accelerometer) {
    for (const StaticPose& p : c->poses) raw.push_back(p.accel_mean);
  } else if (sensor == Magnetometer && recording_ && c == &*fitted_) {
    if (const SensorStream* mag = recording_->find(SensorKind::Magnetometer))
      for (std::size_t k = 0; k < mag->size(); ++k) raw.push_back(mag->vector3(k));
  }
  scene_->show(raw, s, sensor == Accelerometer ? c->inputs.gravity_mps2 : c->inputs.field_T, scale, unit);
  if (view_) view_->update();
  // (A calibration file's quality is not checked by its reader: read with care here.)
  if (sensor == Accelerometer && s.quality.contains("pose_residuals_mps2") &&
      s.quality["pose_residuals_mps2"].is_array()) {
    const auto& residuals = s.quality["pose_residuals_mps2"];
    for (std::size_t i = 0; i < c->poses.size() && i < residuals.size(); ++i) {
      const int row = poses_->rowCount();
      poses_->insertRow(row);
      const QStringList cells{QString::number(i + 1), QString::number(c->poses[i].start_s, 'f', 2),
                              QString::number(c->poses[i].end_s, 'f', 2),
                              residuals[i].is_number() ? QString::number(residuals[i].get<double>(), 'g', 3) : "–"};
      for (int col = 0; col < cells.size(); ++col) poses_->setItem(row, col, new QTableWidgetItem(cells[col]));
    }
  }
}

}  // namespace imutrace::ui
