#pragma once
// The Calibration panel: a calibration (the one applied to the trial, or one fitted here from a
// recording of still poses) per sensor: its raw readings with the fitted ellipsoid in 3D (the
// accelerometer's poses, the magnetometer's samples), the residual of every pose, M, the bias,
// the fit's figures (coverage, condition) and its verdict. A fit takes the lab's gravity and
// magnetic field magnitude (remembered between sessions), as `imutrace-cli calibrate --gravity
// --field-uT` does. A fitted calibration can be saved and applied to the trial (which is then
// imported again through it).

#include <QWidget>
#include <memory>
#include <optional>

#include "imutrace/calib/calibration.hpp"
#include "imutrace/trial.hpp"

class QComboBox;
class QDoubleSpinBox;
class QPushButton;
class QTableWidget;
class QTextBrowser;

namespace imutrace::ui {

class CalibrationScene;
class TrialDocument;
class VtkView;

class CalibrationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit CalibrationPanel(TrialDocument* document, QWidget* parent = nullptr);
  ~CalibrationPanel() override;

  /// Fits a calibration to the recording `paths` name (what File > Open takes), in the
  /// background, with the panel's gravity and field, and shows it; fitted() tells the outcome.
  void calibrateFrom(const QStringList& paths);
  /// The lab's gravity and field magnitude a fit uses (m/s², µT on the panel, SI here).
  [[nodiscard]] CalibrationOptions fitOptions() const;
  void setFitOptions(const CalibrationOptions& options);
  /// Saves the fitted calibration and applies it to the trial, which is imported again in the
  /// background (TrialDocument::calibrationApplied tells the outcome); what failed before, or
  /// empty.
  QString saveAndApply(const QString& path);

 signals:
  void fitted(const QString& error);  ///< a calibrateFrom finished ("" when the fit is shown)

 public:
  [[nodiscard]] const QTableWidget* poseTable() const { return poses_; }
  [[nodiscard]] const CalibrationScene& scene() const { return *scene_; }
  /// The calibration shown (applied or fitted), or none.
  [[nodiscard]] const Calibration* shown() const;

 private:
  void refresh();

  TrialDocument* document_;
  QComboBox* which_ = nullptr;         ///< applied or fitted
  QComboBox* sensor_ = nullptr;        ///< accelerometer, gyroscope, magnetometer
  QPushButton* fit_ = nullptr;         ///< off while a fit runs
  QDoubleSpinBox* gravity_ = nullptr;  ///< m/s²
  QDoubleSpinBox* field_ = nullptr;    ///< µT
  QTextBrowser* text_ = nullptr;
  QTableWidget* poses_ = nullptr;
  std::unique_ptr<CalibrationScene> scene_;
  VtkView* view_ = nullptr;  ///< none on Qt's offscreen platform
  std::optional<Calibration> applied_, fitted_;
  std::optional<Trial> recording_;  ///< the fitted calibration's recording (its magnetometer samples)
};

}  // namespace imutrace::ui
