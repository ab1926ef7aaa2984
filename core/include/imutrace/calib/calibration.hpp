#pragma once
/// \file calibration.hpp
/// Sensor calibration from a calibration recording (its file: io/calibration_file.hpp).
///
/// Model (thesis appendix A): raw = M · (true + bias) + noise, so true = M⁻¹ · raw − bias, per
/// sensor, with bias in SI units (m/s², rad/s, T) and M a 3×3 scale-and-misalignment matrix.
/// - accelerometer: static poses found in the recording; bias and M fitted so that every pose's
///   specific force has the local gravity's magnitude (ellipsoid_fit.hpp, M⁻¹ upper triangular);
/// - gyroscope: the rate at rest from the static poses; scale and misalignment from the turns
///   between them, which must carry each pose's gravity direction onto the next (imu_tk's method);
/// - magnetometer: hard iron (M·bias) and soft iron (M) by the same fit on every sample, with
///   the local field's magnitude, and MotionCal-style coverage of the sphere.
/// A sensor whose data cannot determine the model keeps identity and zero bias, and its
/// verdict says why.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "imutrace/calib/static_poses.hpp"
#include "imutrace/diagnostic.hpp"
#include "imutrace/trial.hpp"

namespace imutrace {

struct SensorCalibration {
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  ///< M
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();        ///< SI
  bool fitted = false;                                   ///< false: identity and zero bias
  /// M was measured too (scale and misalignment). A gyroscope calibrated from poses whose turns
  /// do not determine M has its bias alone (`fitted`, this false): its M is identity, or the axes
  /// a user gave, and its scale errors are what the device came with (an MPU6050's 2 %).
  bool matrix_fitted = false;
  std::string verdict;                                ///< "ok", or why the data do not determine the model
  nlohmann::json quality = nlohmann::json::object();  ///< fit figures (residuals, coverage, ...)

  /// true = M⁻¹ · raw − bias.
  [[nodiscard]] Eigen::Vector3d apply(const Eigen::Vector3d& raw) const { return matrix.inverse() * raw - bias; }
};

struct CalibrationOptions {
  double gravity_mps2 = 9.80665;  ///< local gravity; set it for the lab (e.g. 9.8017)
  double field_T = 50e-6;         ///< local magnetic field magnitude (e.g. from NOAA's WMM)
  double min_pose_s = 1.0;        ///< shortest static stretch that counts as a pose
};

struct Calibration {
  std::string source;           ///< the recording it came from
  std::string device_address;   ///< the board's MAC (from its MetaBase file names), so it is found by board
  double recorded_epoch_s = 0;  ///< when the recording started (Unix seconds); 0 when unknown
  CalibrationOptions inputs;
  SensorCalibration accelerometer, gyroscope, magnetometer;
  std::vector<StaticPose> poses;
};

/// Fits what the recording allows; an error only when it has no accelerometer.
[[nodiscard]] Expected<Calibration> calibrate(const Trial& recording, const CalibrationOptions& options = {});

/// Replaces the accelerometer, gyroscope and magnetometer values of `trial` by calibrated ones.
void applyCalibration(const Calibration& calibration, Trial& trial);

}  // namespace imutrace
