#pragma once
// The 3D scene of a calibration, without any widget: one sensor's raw readings (the
// accelerometer's static poses, the magnetometer's samples) as points, and the fitted ellipsoid
// they should lie on: raw = M (r·u + bias) for unit vectors u, with r the magnitude the fit
// assumed (local gravity, the local field). Points coloured by their misfit: how far (in % of r)
// the calibrated value's magnitude is from r.

#include <Eigen/Core>
#include <QString>
#include <memory>
#include <vector>

#include "imutrace/calib/calibration.hpp"

class vtkRenderer;

namespace imutrace::ui {

class CalibrationScene {
 public:
  CalibrationScene();
  ~CalibrationScene();
  CalibrationScene(const CalibrationScene&) = delete;
  CalibrationScene& operator=(const CalibrationScene&) = delete;

  /// Shows `raw` (display units: `scale` times SI) and the ellipsoid of `fit` for magnitude
  /// `magnitude_si`; without a fitted model only the points.
  void show(const std::vector<Eigen::Vector3d>& raw, const SensorCalibration& fit, double magnitude_si, double scale,
            const QString& unit);

  [[nodiscard]] vtkRenderer* renderer() const;
  [[nodiscard]] QString renderToPng(const QString& path, int width, int height) const;

 private:
  struct Pipeline;
  std::unique_ptr<Pipeline> p_;
};

}  // namespace imutrace::ui
