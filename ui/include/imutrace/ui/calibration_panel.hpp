#pragma once
// The Calibration panel: the calibration applied to the trial (per sensor its matrix M, bias,
// verdict and fit figures: residuals, coverage), and a calibration fitted from another
// recording (the static poses of imutrace-cli calibrate), which can be saved for trial files.

#include <QWidget>
#include <optional>

#include "imutrace/calib/calibration.hpp"

class QTextBrowser;

namespace imutrace::ui {

class TrialDocument;

class CalibrationPanel : public QWidget {
  Q_OBJECT
 public:
  explicit CalibrationPanel(TrialDocument* document, QWidget* parent = nullptr);

  /// Fits a calibration to the recording `paths` name (what File > Open takes) and shows it;
  /// the message of what failed, or empty.
  QString calibrateFrom(const QStringList& paths);

 private:
  void refresh();

  TrialDocument* document_;
  QTextBrowser* view_ = nullptr;
  std::optional<Calibration> fitted_;
};

}  // namespace imutrace::ui
