#pragma once
/// \file rest_stillness.hpp
/// How still a rest is. A static phase's zero-velocity and zero-rate updates claim that the IMU
/// does not move; a hand-held "rest", or phases set by hand around a pause that is not one,
/// moves (rates of 3 to 5 °/s, 40 times a gyroscope's noise, in a recording held by hand), and
/// those updates, and a gyroscope bias taken as its mean rate, would then claim what the
/// readings do not show. A rest whose readings spread beyond what the sensors' noise explains
/// has moved: its updates are widened to the spread, and the result says so.

#include <cstddef>
#include <vector>

#include "imutrace/nav/strapdown.hpp"

namespace imutrace::nav {

struct RestStillness {
  Eigen::Vector3d mean_force_imu_mps2 = Eigen::Vector3d::Zero();  ///< the rest's mean reading
  Eigen::Vector3d mean_rate_imu_radps = Eigen::Vector3d::Zero();
  double rate_spread_radps = 0;  ///< the gyroscope's largest standard deviation over the rest, of its three axes
  double force_spread_mps2 = 0;  ///< the accelerometer's
  double rate_noise_radps = 0;   ///< per sample, from the noise density and the sample rate
  double force_noise_mps2 = 0;
  /// A spread beyond this many times the sensor's noise is motion.
  static constexpr double kMovedAbove = 4;

  [[nodiscard]] bool moved() const {
    return rate_spread_radps > kMovedAbove * rate_noise_radps || force_spread_mps2 > kMovedAbove * force_noise_mps2;
  }
  /// σ a zero-rate update over the rest adds to the noise's: the rate's spread, if it moved.
  [[nodiscard]] double rateSigma() const { return moved() ? rate_spread_radps : 0.0; }
  /// σ a zero-velocity update adds to the setting's: what the spread of the force gives over
  /// `interval_s`, if it moved.
  [[nodiscard]] double velocitySigma(double interval_s) const { return moved() ? force_spread_mps2 * interval_s : 0.0; }
};

/// The mean reading and the stillness of samples [first, last], with the sensors' noise
/// densities (per √Hz).
[[nodiscard]] RestStillness restStillness(const std::vector<InertialSample>& samples, std::size_t first,
                                          std::size_t last, double accel_noise_density, double gyro_noise_density);

}  // namespace imutrace::nav
