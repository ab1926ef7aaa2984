#include "imutrace/ui/calibration_panel.hpp"

#include <QFileDialog>
#include <QHBoxLayout>
#include <QMessageBox>
#include <QPushButton>
#include <QTextBrowser>
#include <QVBoxLayout>

#include "imutrace/session.hpp"
#include "imutrace/ui/trial_document.hpp"

namespace imutrace::ui {
namespace {

QString sensorHtml(const QString& name, const SensorCalibration& s, double scale, const QString& unit) {
  QString html = "<h4>" + name + "</h4>";
  if (!s.fitted) return html + "<p>Not fitted: " + QString::fromStdString(s.verdict).toHtmlEscaped() + "</p>";
  html += "<p>Verdict: " + QString::fromStdString(s.verdict).toHtmlEscaped() + "</p><table cellspacing=4>";
  for (int r = 0; r < 3; ++r) {
    html += "<tr><td>" + QString(r == 0 ? "M" : "") + "</td>";
    for (int c = 0; c < 3; ++c) html += QString("<td align=right>%1</td>").arg(s.matrix(r, c), 0, 'f', 5);
    html += QString("<td>&nbsp;&nbsp;%1</td><td align=right>%2</td><td>%3</td></tr>")
                .arg(r == 0 ? "bias" : "")
                .arg(s.bias[r] * scale, 0, 'f', 4)
                .arg(unit);
  }
  html += "</table><p>";
  for (const auto& [key, value] : s.quality.items())
    html += QString::fromStdString(key) + ": " + QString::fromStdString(value.dump()).toHtmlEscaped() + "<br>";
  return html + "</p>";
}

QString calibrationHtml(const Calibration& c) {
  return QString("<p>From %1, %2 static poses; gravity %3 m/s², field %4 µT.</p>")
             .arg(QString::fromStdString(c.source).toHtmlEscaped())
             .arg(c.poses.size())
             .arg(c.inputs.gravity_mps2)
             .arg(c.inputs.field_T * 1e6) +
         sensorHtml("Accelerometer", c.accelerometer, 1, "m/s²") + sensorHtml("Gyroscope", c.gyroscope, 1, "rad/s") +
         sensorHtml("Magnetometer", c.magnetometer, 1e6, "µT");
}

}  // namespace

CalibrationPanel::CalibrationPanel(TrialDocument* document, QWidget* parent) : QWidget(parent), document_(document) {
  auto* layout = new QVBoxLayout(this);
  view_ = new QTextBrowser(this);
  auto* buttons = new QHBoxLayout;
  auto* fit = new QPushButton("Calibrate from a recording…", this);
  fit->setToolTip("A recording of 14 or more still poses, turned by hand between them (see the README)");
  auto* save = new QPushButton("Save fitted calibration…", this);
  buttons->addWidget(fit);
  buttons->addWidget(save);
  buttons->addStretch(1);
  layout->addWidget(view_, 1);
  layout->addLayout(buttons);
  connect(fit, &QPushButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, "Calibration recording (MetaBase folder)");
    if (dir.isEmpty()) return;
    if (const QString error = calibrateFrom({dir}); !error.isEmpty()) QMessageBox::warning(this, "Calibration", error);
  });
  connect(save, &QPushButton::clicked, this, [this] {
    if (!fitted_) return;
    const QString path = QFileDialog::getSaveFileName(this, "Save calibration", "calibration.json", "JSON (*.json)");
    if (path.isEmpty()) return;
    if (auto error = saveCalibration(*fitted_, path.toStdString()))
      QMessageBox::warning(this, "Calibration", QString::fromStdString(error->str()));
  });
  connect(document_, &TrialDocument::trialChanged, this, &CalibrationPanel::refresh);
  refresh();
}

QString CalibrationPanel::calibrateFrom(const QStringList& paths) {
  std::vector<std::string> inputs;
  for (const QString& p : paths) inputs.push_back(p.toStdString());
  auto recordings = importInputs(inputs);
  if (!recordings) return QString::fromStdString(recordings.error().str());
  auto fitted = calibrate(recordings->front());
  if (!fitted) return QString::fromStdString(fitted.error().str());
  fitted_ = std::move(*fitted);
  refresh();
  return {};
}

void CalibrationPanel::refresh() {
  QString html = "<h3>Applied to this trial</h3>";
  const Trial* trial = document_->trial();
  if (trial == nullptr || trial->calibration.empty()) {
    html +=
        "<p>None: the values are as the sensors wrote them. Name a calibration in the trial file "
        "(\"calibration\") to apply it at import.</p>";
  } else if (auto c = loadCalibration(trial->calibration); c) {
    html += calibrationHtml(*c);
  } else {
    html += "<p>" + QString::fromStdString(c.error().str()).toHtmlEscaped() + "</p>";
  }
  if (fitted_) html += "<h3>Fitted from a recording</h3>" + calibrationHtml(*fitted_);
  view_->setHtml(html);
}

}  // namespace imutrace::ui
