#pragma once
/// \file rest_stillness.hpp
/// How still a rest is. A static phase's zero-velocity and zero-rate updates claim that the IMU
/// does not move; a hand-held "rest", or phases set by hand around a pause that is not one,
/// moves (rates of 3 to 5 °/s, 40 times a gyroscope's noise, in a recording held by hand), and
/// those updates, and a gyroscope bias taken as its mean rate, would then claim what the
/// readings do not show. A rest whose readings spread beyond what the sensors' noise explains
/// has moved: its updates are widened to the spread, and the result says so.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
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
  /// A hand's motion while it holds the IMU keeps its direction for about this long: updates
  /// closer together than this share their error, and together say what one of them says.
  static constexpr double kMotionCorrelation_s = 1.0;

  /// σ a zero-rate update averaging the rate over `interval_s` adds to the noise's: the rate's
  /// spread, if the rest moved, widened so that the updates within kMotionCorrelation_s weigh as one.
  [[nodiscard]] double rateSigma(double interval_s) const {
    return moved() ? rate_spread_radps * correlatedUpdates(interval_s) : 0.0;
  }
  /// σ a zero-velocity update adds to the setting's: what the spread of the force gives over
  /// `interval_s`, if the rest moved, widened alike.
  [[nodiscard]] double velocitySigma(double interval_s) const {
    return moved() ? force_spread_mps2 * interval_s * correlatedUpdates(interval_s) : 0.0;
  }

 private:
  /// √(updates per correlation time): n updates sharing one error, each widened by √n, carry
  /// the information of one.
  [[nodiscard]] static double correlatedUpdates(double interval_s) {
    return std::sqrt(std::max(1.0, kMotionCorrelation_s / std::max(interval_s, 1e-3)));
  }
};

/// A rest held by hand, seen from its first sample, where the filter starts. The hand turns it
/// (sunsided's first 1.2 s by up to 6°, at up to 0.26 rad/s; a tremor by milliradians) and moves
/// it: its readings' plain mean levels the attitude of no sample, and is shorter than gravity
/// where it tilted (by 0.02 m/s² in sunsided's rest with x up). So its readings are turned into
/// the first sample's frame by the rate less `gyro_bias_imu_radps`, integrated. Their mean over
/// the first second levels that sample's attitude, and an error δb of the bias tilts it by δb
/// times those readings' mean time from the first, `mean_time_s` (over the whole rest, a long one
/// held by hand, whose bias's σ is its rates' spread, would start tilted by more than a
/// linearised filter holds); the magnitude is the whole rest's (of the first second alone, a
/// tremor's mean acceleration over it put the simulated hand-turns' height within 3σ on 53 %),
/// which a turn the bias's error leaves shortens by only g·Θ²/24. The sensors' other errors are
/// applied after the turn, not before: some 1e-3 of it.
struct FirstFrameRest {
  static constexpr double kDirectionSpan_s = 1.0;  ///< of the readings the direction is the mean of
  /// The force the start is levelled on: the first second's mean direction, the whole rest's
  /// mean magnitude (in the first sample's frame).
  Eigen::Vector3d level_force_imu_mps2 = Eigen::Vector3d::Zero();
  double mean_time_s = 0;
  /// How fast the rest moves from its first sample: the RMS of the force's running integral, less
  /// the whole rest's mean, in the first sample's frame (where gravity stands still), of the axis
  /// that moves most; mm/s for a tremor.
  double velocity_spread_mps = 0;
};
[[nodiscard]] FirstFrameRest firstFrameRest(const std::vector<InertialSample>& samples, std::size_t first,
                                            std::size_t last, const Eigen::Vector3d& gyro_bias_imu_radps);

/// How far, in RMS of a stop's middle half, its attitude may stray before the stop is taken to turn.
inline constexpr double kUnturnedWithinRms = 4;

/// The part of a stop held by hand that did not turn: samples [first, last] less their ends
/// where the attitude, integrated from the rate less the middle half's mean, strays from the
/// middle half's by more than kUnturnedWithinRms times its RMS there (a tremor's milliradians;
/// at least the gyroscope's random walk, from its noise density per √Hz). A window's mean rate
/// cannot tell a tremor from a turn's start: as it starts, a turn in the hand is within what a
/// tremor strays by for 0.5-0.8 s, and the stop the detector finds reaches that far into the
/// turns on either side. Their attitude, though, runs away from the stop's, where a tremor's
/// swings about it. [first, last] comes back unchanged for fewer than 8 samples, or a `last`
/// beyond the samples.
[[nodiscard]] std::pair<std::size_t, std::size_t> unturnedPart(const std::vector<InertialSample>& samples,
                                                               std::size_t first, std::size_t last,
                                                               double gyro_noise_density);

/// The mean reading and the stillness of samples [first, last], with the sensors' noise
/// densities (per √Hz).
[[nodiscard]] RestStillness restStillness(const std::vector<InertialSample>& samples, std::size_t first,
                                          std::size_t last, double accel_noise_density, double gyro_noise_density);

}  // namespace imutrace::nav
