#pragma once
/// \file kinetics.hpp
/// What the IMU felt along its trajectory: collisions, the peaks of its contact acceleration
/// |a − g| (the specific force: what the pipe, the air and the other particles exert, per
/// kilogram) above a threshold, each with when, how hard, how long, where along the path and in
/// which phase. (Called collisions to keep them apart from the `impact` phase.)

#include <optional>
#include <vector>

#include "imutrace/io/trial_file.hpp"
#include "imutrace/nav/baseline.hpp"
#include "imutrace/phases/phases.hpp"

namespace imutrace::nav {

struct Collision {
  double start_s = 0, end_s = 0;  ///< the first and last sample above the threshold
  double time_s = 0;              ///< of the peak
  double peak_mps2 = 0;           ///< |a − g| at the peak; a lower bound when clipped
  /// The accelerometer read its range limit within it: it felt more than it could measure.
  bool clipped = false;
  std::optional<double> along_path_m;  ///< the peak's distance along the path
  std::optional<PhaseKind> phase;      ///< the phase the peak lies in
};

/// Every run of samples whose |a − g| exceeds `threshold_mps2`; `clipped_samples` are the
/// trajectory's samples (indices) where the accelerometer read its range limit.
[[nodiscard]] std::vector<Collision> collisionsOf(const Trajectory& trajectory, double gravity_mps2,
                                                  double threshold_mps2,
                                                  const std::vector<std::size_t>& clipped_samples,
                                                  const std::vector<Phase>& phases,
                                                  const std::optional<PathSpec>& path);

/// The strongest of `collisions` (by its peak), or null for none.
[[nodiscard]] const Collision* strongestCollision(const std::vector<Collision>& collisions);

/// Width of the bins of distance along the path a speed profile is given in.
inline constexpr double kSpeedProfileBin_m = 0.05;

/// The speed along the path against the distance along it: for each kSpeedProfileBin_m from the
/// start (bin i covers [i, i + 1)·bin), the mean speed along the path of the samples within
/// [from_s, to_s] that move forward (speed along the path > 0) in that bin; NaN where none did.
/// Up to the farthest bin reached, within the path's length and a bin (10 km without one).
[[nodiscard]] std::vector<double> forwardSpeedProfile(const Trajectory& trajectory, const PathSpec& path, double from_s,
                                                      double to_s);

}  // namespace imutrace::nav
