#pragma once
/// \file device_fusion.hpp
/// The board's own solution beside imutrace's: what a user of the board's sensor fusion tries
/// first. Its attitude is the fusion's quaternion, turned from the board's reference frame into
/// the global one; its trajectory is the fusion's linear acceleration turned likewise and
/// integrated twice from rest at the start of the motion. The board gives no uncertainty, so the
/// device fusion has none.
///
/// The board's reference frame is its own: the IMUPlus mode has no absolute heading, and a world
/// frame with Z down differs by a fixed turn. It is taken as the turn that makes the board's
/// attitude at the end of the prior static phase the estimate's there (the estimate's attitude,
/// levelled by imutrace from the same rest). Compared with the estimate at every sample: the
/// tilt difference (the angle between the two solutions' up directions in the IMU frame) and the
/// heading difference, relative to its mean over the first second of the motion.

#include <optional>
#include <vector>

#include "imutrace/nav/baseline.hpp"
#include "imutrace/trial.hpp"

namespace imutrace::nav {

struct DeviceFusion {
  /// At the reference's samples, from rest at the motion's start; empty without the fusion's
  /// linear acceleration (or its corrected acceleration and gravity, whose difference it is).
  Trajectory trajectory;
  std::vector<double> time_s;                  ///< of the comparison: the reference's samples
  std::vector<double> tilt_difference_rad;     ///< ≥ 0
  std::vector<double> heading_difference_rad;  ///< in (−π, π], relative to its mean over the motion's first second
  Quaternion q_global_board = Quaternion::Identity();  ///< from the board's reference frame to the global one
};

/// Nothing when the trial has no quaternion stream. `reference` is the solution it is aligned to
/// and compared with (the estimate), `motion_start` its first sample of motion.
[[nodiscard]] std::optional<DeviceFusion> deviceFusion(const Trial& trial, const Trajectory& reference,
                                                       std::size_t motion_start, double comparison_window_s = 1.0);

}  // namespace imutrace::nav
