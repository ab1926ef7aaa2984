#pragma once
/// \file process.hpp
/// From a calibrated trial to its trajectory: phases, the base algorithm, and the error-state
/// filter with its smoother using the static phases (zero velocity and rate), the magnets
/// passed (distance along the path), the pipe's wall and its exit. `imutrace-cli process` and
/// the workbench both call processTrial.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/io/trial_file.hpp"
#include "imutrace/nav/baseline.hpp"
#include "imutrace/nav/device_fusion.hpp"
#include "imutrace/nav/error_state.hpp"
#include "imutrace/nav/filter_settings.hpp"
#include "imutrace/nav/kinetics.hpp"
#include "imutrace/nav/magnet_peaks.hpp"
#include "imutrace/nav/trial_setup.hpp"
#include "imutrace/phases/phases.hpp"
#include "imutrace/trial.hpp"

namespace imutrace::nav {

/// A magnet pass and what the filter made of it.
struct LandmarkFix {
  MagnetPeak peak;
  std::optional<double> distance_m;  ///< the landmark it was assigned to
  double sigma_m = 0;                ///< of the fix along the path, timing included
  double timing_sigma_s = 0;         ///< of the peak's time, at the speed the filter had there
  double innovation_m = 0;           ///< assigned distance − the filter's prediction
  double residual_m = 0;             ///< the final estimate's distance at the peak − assigned distance
  bool used = false;
  std::string reason;  ///< why it was rejected; "" when used
};

/// An estimate with its σ.
struct Estimate3 {
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

struct ProcessResult {
  std::vector<Phase> phases;
  FilterSettings settings;
  double gravity_mps2 = 0;
  std::optional<double> heading_correction_rad;  ///< turned about Z so the motion starts along the path
  Trajectory baseline;
  std::optional<Trajectory> estimate;  ///< smoothed (or filtered): absent with baseline_only
  /// The board's own solution, for a recording of its sensor fusion (device_fusion.hpp), aligned
  /// to and compared with the estimate (or the base algorithm without one); no σ.
  std::optional<DeviceFusion> device_fusion;
  std::vector<LandmarkFix> landmarks;
  /// Of the estimate (the base algorithm's without one), above settings.collision_threshold_g.
  std::vector<Collision> collisions;
  std::size_t motion_start_sample = 0;     ///< first sample after the prior static phase
  std::size_t final_sample = 0;            ///< end of the posterior static phase (or the last sample)
  std::optional<std::size_t> exit_sample;  ///< where the free fall starts, with a path that has an exit
  std::optional<double> exit_time_s;       ///< the exit timed between samples
  std::optional<Estimate3> final_position_m, exit_position_m;  ///< of the estimate, with σ
  std::optional<Estimate3> accel_bias_mps2, gyro_bias_radps;   ///< estimated, at the final sample
  std::optional<Estimate3> gyro_scale;                         ///< residual scale error, per axis
  std::optional<Estimate3> accel_scale;                        ///< residual scale error, per axis
  std::size_t updates = 0;
  int filter_runs = 0;  ///< the forward-backward passes (more when the smoothed estimate placed more magnet passes)
  std::vector<std::string> notes;  ///< how alignment was done, what was left out and why
};

struct ProcessOptions {
  bool baseline_only = false;
  /// Asked between the stages and now and then inside the filter (the workbench recomputes in
  /// the background and drops stale runs): true makes processTrial fail with a Diagnostic marked
  /// `cancelled` (its message kCancelled).
  std::function<bool()> cancelled;
};

/// The message of a processTrial that was cancelled (told by Diagnostic::cancelled).
inline constexpr std::string_view kCancelled = "cancelled";

/// Fails (with the reason) when the trial has no prior static phase to initialise from, or no
/// motion after it. With baseline_only the magnet passes are found but given no landmark.
[[nodiscard]] Expected<ProcessResult> processTrial(const Trial& trial, const TrialSetup& setup,
                                                   const FilterSettings& settings, const ProcessOptions& options = {});

/// The trial processed once: its trial file's setup (trialSetup, a reference run processed now),
/// then processTrial.
[[nodiscard]] Expected<ProcessResult> processTrial(const Trial& trial, const TrialFile& file,
                                                   const FilterSettings& settings, const ProcessOptions& options = {});

}  // namespace imutrace::nav
