#pragma once
/// \file stillness.hpp
/// Which samples of a recording are still, and which are falling: the one detector behind the
/// phases of a trial and the poses of a calibration recording.
///
/// For every accelerometer sample, the window of `window_s` centred on it: the largest per-axis
/// standard deviation of the accelerometer and of the gyroscope over it (the gyroscope's samples
/// of the same time span, on its own clock), and the gyroscope's mean. The sensor's own noise is
/// measured as the spread of the quietest tenth of these windows; a window is still when both
/// spreads stay within `noise_factor` times that and its mean rate is a rest's: the median of the
/// slowest quarter of the quiet windows, those within twice the noise (a slow steady turn has
/// little spread but another rate). A sample is still when some still window holds it, so a
/// still stretch ends at the first sample that moves, not half a window before it. Falling is
/// sample-wise too: the accelerometer's magnitude (a median of three, so one noisy sample neither
/// makes nor breaks a fall) under half of the gravity read while still.

#include <Eigen/Core>
#include <cstddef>
#include <utility>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/stream.hpp"

namespace imutrace {

struct StillnessOptions {
  double window_s = 0.2;    ///< of the sliding statistics
  double noise_factor = 4;  ///< a still window's spread, in units of the quietest tenth's
};

struct Stillness {
  std::vector<bool> still;                                    ///< per accelerometer sample
  std::vector<bool> falling;                                  ///< per accelerometer sample
  double accel_noise_mps2 = 0, gyro_noise_radps = 0;          ///< the quietest tenth's spread
  double gravity_mps2 = 0;                                    ///< the median magnitude of the slowest quiet windows
  Eigen::Vector3d rest_rate_radps = Eigen::Vector3d::Zero();  ///< a rest's rate: the slowest quiet windows' median
  std::size_t window_samples = 0;
};

/// Needs at least two windows of accelerometer samples; `gyro` may be null.
[[nodiscard]] Expected<Stillness> analyseStillness(const SensorStream& accel, const SensorStream* gyro,
                                                   const StillnessOptions& options = {});

/// Runs of consecutive samples for which `flags` hold, [first, last], of at least `min_samples`.
[[nodiscard]] std::vector<std::pair<std::size_t, std::size_t>> runsOf(const std::vector<bool>& flags,
                                                                      std::size_t min_samples = 1);

}  // namespace imutrace
