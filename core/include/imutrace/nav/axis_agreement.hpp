#pragma once
/// \file axis_agreement.hpp
/// Whether the gyroscope's axes are the accelerometer's. A reading of a fixed direction (gravity,
/// while the IMU moves slowly) turns in the IMU's frame as the rate says: df/dt = −ω × f. Axes
/// given the wrong sign or order (a generic CSV's columns, a board's conventions: sunsided's
/// MPU6050 reads x and y of its gyroscope the other way round from its accelerometer) make the
/// attitude, and everything after it, wrong by metres while every σ looks fine. The readings
/// tell: of the 48 signed orders of the gyroscope's axes, the one that turns the accelerometer's
/// readings as they turned.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "imutrace/nav/strapdown.hpp"

namespace imutrace::nav {

struct AxisAgreement {
  static constexpr double kSpan_s = 0.5;  ///< the readings are compared over spans this long

  /// The gyroscope's axes as the readings show them: rate in the accelerometer's axes =
  /// gyroscope_to_accelerometer · rate as read (a signed permutation; identity when they agree).
  Eigen::Matrix3d gyroscope_to_accelerometer = Eigen::Matrix3d::Identity();
  double misfit_as_read_mps2 = 0;  ///< RMS over the spans of the reading's misfit with the axes as read
  double misfit_best_mps2 = 0;     ///< with gyroscope_to_accelerometer
  double unexplained_mps2 = 0;     ///< RMS of the reading's change itself (as if nothing turned)
  double separation_mps2 = 0;      ///< RMS of how far the best order's predictions lie from the axes' as read
  std::size_t spans = 0;           ///< spans in which the IMU turned, gently enough to tell

  /// Another order fits far better (its misfit under 0.7 of the axes' as read) and predicts
  /// otherwise (by a tenth of the reading's change or more), on ten spans of turning or more.
  [[nodiscard]] bool disagrees() const;
  /// "−x, −y, z": the accelerometer's axis each of the gyroscope's x, y and z is.
  [[nodiscard]] std::string describe() const;
};

/// The check over `samples` (calibrated: in the IMU frame) less the gyroscope's bias (an
/// uncalibrated one's rate at rest: up to 20 °/s on an MPU6050, which over a rest would turn the
/// readings as no order of the axes does), on spans of kSpan_s one after another: a span counts
/// when the IMU turned across the reading by 0.1 rad or more in it and the specific force at
/// both its ends (means over 0.05 s) was within 30 % of `gravity_mps2`.
[[nodiscard]] AxisAgreement gyroscopeAxesAgainstAccelerometer(const std::vector<InertialSample>& samples,
                                                              double gravity_mps2,
                                                              const Eigen::Vector3d& rate_bias_imu_radps);

}  // namespace imutrace::nav
