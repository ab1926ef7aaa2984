#pragma once
/// \file process_stages.hpp
/// processTrial's stages (process.hpp), in the order it runs them, what they hand on, and the
/// helpers they share (stillRangeOf, calibrated, matrixCalibrated): each stage reads what the
/// earlier ones found and adds its notes to the result in that order. Public so that a reader
/// can find each and a test can call it.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/io/trial_file.hpp"
#include "imutrace/nav/filter.hpp"
#include "imutrace/nav/initial_state.hpp"
#include "imutrace/nav/magnet_peaks.hpp"
#include "imutrace/nav/process.hpp"
#include "imutrace/nav/rest_stillness.hpp"
#include "imutrace/nav/trial_setup.hpp"
#include "imutrace/phases/phases.hpp"
#include "imutrace/trial.hpp"

namespace imutrace::nav::stages {

/// Which of the inertial sensors' errors a fitted calibration measured. A gyroscope calibrated
/// from poses whose turns do not determine its matrix has its bias alone: its scale errors are
/// still the device's own (an MPU6050's 2 %, where a calibrated matrix is claimed to 0.1 %).
struct CalibratedErrors {
  bool accel_bias = false, accel_matrix = false, gyro_bias = false, gyro_matrix = false;
  [[nodiscard]] bool all() const { return accel_bias && accel_matrix && gyro_bias && gyro_matrix; }
};

/// A time range of samples, [first, last].
struct SampleRange {
  std::size_t first = 0, last = 0;
  [[nodiscard]] bool contains(std::size_t k) const { return k >= first && k <= last; }
};

/// A range of samples at rest, and how still it is.
struct StillRange {
  SampleRange samples;
  RestStillness stillness;
};

/// Everything the measurements need, fixed before the filter runs.
struct MeasurementPlan {
  std::vector<StillRange> still;
  std::optional<SampleRange> in_pipe;
  std::vector<double> landmarks;                               ///< distances along the path
  std::vector<std::pair<std::size_t, std::size_t>> magnet_at;  ///< (sample, index of the fix)
  std::vector<std::optional<double>> assigned;                 ///< per fix: its landmark, when known before the pass
  std::optional<std::size_t> exit_at;

  std::optional<std::size_t> rests_on_axis_at;  ///< first still sample after the motion on a path without exit
  /// σ of a pass's time besides its own peak's: the setting's allowance for what the epochs
  /// cannot show, the magnetometer's placement against the accelerometer's as their clock models
  /// measured it, and, for an uncalibrated magnetometer, half a sample.
  double pass_timing_sigma_s = 0;
  /// σ of a pass's place along the path besides its timing: the setting's, and how far a
  /// leaning magnet's field peaks from abreast of it.
  double pass_sigma_m = 0;
  double axis_limit_m = 0;  ///< the pipe's inner radius or the rail's tolerance
};

/// The phases processing needs: a prior static phase of 0.5 s or more and a dynamic one.
struct ProcessPhases {
  const Phase* prior = nullptr;
  const Phase* dynamic = nullptr;
  const Phase* posterior = nullptr;  ///< none: the recording ends in motion
  const Phase* free_fall = nullptr;
};

/// The rests: the prior one the filter starts from, and every static phase's still samples
/// (with a note for each that moved, or is too short to use).
struct Rests {
  SampleRange prior_range;
  RestStillness prior_stillness;
  std::vector<StillRange> still;
};

/// The magnets' field along a path, and its peaks (none without a path or a magnetometer).
struct MagnetEvidence {
  const SensorStream* magnetometer = nullptr;
  std::optional<MagnetsField> field;
  std::vector<MagnetPeak> peaks;
};

/// Where the filter starts, and how uncertain: a calibrated device's σ or one's as it comes, the
/// gyroscope's bias, and the force the start is levelled on.
struct FilterStart {
  CalibratedErrors calibrated_errors;
  InitialUncertainty sigma;
  Eigen::Vector3d gyro_bias_imu_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d level_force_imu_mps2 = Eigen::Vector3d::Zero();
};

/// The trial's phases as processing needs them; fails without a prior static phase of 0.5 s or
/// more, or without motion after it.
[[nodiscard]] Expected<ProcessPhases> processPhases(const std::vector<Phase>& phases, const std::string& trial_name);

/// A range of samples and how still it is, judged against the settings' sensor noise.
[[nodiscard]] StillRange stillRangeOf(const std::vector<InertialSample>& samples, const SampleRange& r,
                                      const FilterSettings& settings);

/// The rests, from result.phases and result.settings.
[[nodiscard]] Rests restsOf(const std::vector<InertialSample>& samples, const ProcessPhases& phases,
                            ProcessResult& result);

/// Gravity's magnitude: the settings', else as the rests read it (the mean specific force over
/// their samples).
[[nodiscard]] double gravityOf(const std::vector<InertialSample>& samples, const Rests& rests,
                               const FilterSettings& settings);

/// A trial whose gyroscope's axes are not its accelerometer's is refused (or noted, with
/// check_axes off).
[[nodiscard]] std::optional<Diagnostic> checkAxes(const std::vector<InertialSample>& samples, const TrialSetup& setup,
                                                  const RestStillness& prior, ProcessResult& result);

/// The pipe's exit (a free fall after a path with an exit): result.exit_time_s and exit_sample.
/// Returns when the motion along the path ends: the exit, or the dynamic phase's end.
[[nodiscard]] double exitAndMotionEnd(const std::vector<InertialSample>& samples, const std::optional<PathSpec>& path,
                                      const ProcessPhases& phases, ProcessResult& result);

/// Where the IMU starts to move: the dynamic phase's start, or the end of a still stretch it
/// starts in (a dynamic phase set by hand may start at rest: a boundary moved 2 s early gave the
/// heading of a rest's drift, and an exit 147 σ off), unless that leaves too little motion to
/// tell a direction.
[[nodiscard]] double motionOnset(const std::vector<std::pair<double, double>>& still_stretches, const Phase& dynamic,
                                 double motion_end_s, double yaw_alignment_s);

/// The base algorithm (result.baseline) from the prior rest's mean force and rate, turned so
/// that the motion's first `yaw_alignment_s` from `onset_s`, where the IMU starts to move, runs
/// along the path when there is one (result.heading_correction_rad, and a note). Returns the
/// onset's sample, from which the smoothed estimate's heading is measured again.
[[nodiscard]] std::optional<std::size_t> baselineAndHeading(const std::vector<InertialSample>& samples,
                                                            const Phase& dynamic, double onset_s, double motion_end_s,
                                                            const std::optional<PathSpec>& path,
                                                            const Eigen::Vector3d& mean_force,
                                                            const Eigen::Vector3d& mean_rate, ProcessResult& result);

/// Whether a fitted calibration corrected the stream (a fusion recording's: the board's own).
[[nodiscard]] bool calibrated(const Trial& trial, const SensorStream* s);

/// Whether that calibration measured the stream's matrix too, not its bias alone.
[[nodiscard]] bool matrixCalibrated(const Trial& trial, const SensorStream* s);

/// The magnets' field, the Earth's removed at the base algorithm's attitude, and its peaks.
[[nodiscard]] MagnetEvidence magnetEvidence(const Trial& trial, const std::optional<PathSpec>& path, const Phase& prior,
                                            const Trajectory& baseline);

/// The measurements' schedule: the rests and the stops within the motion, the pipe's wall, the
/// magnet passes each fix is tried at against the setup's landmarks (result.landmarks, with why
/// the others are not), the exit and the rest on the axis.
[[nodiscard]] MeasurementPlan measurementSchedule(const std::vector<InertialSample>& samples, const Trial& trial,
                                                  const TrialSetup& setup, const ProcessPhases& phases,
                                                  const Rests& rests, const MagnetEvidence& magnets,
                                                  const std::vector<std::pair<double, double>>& still_stretches,
                                                  double motion_end_s, ProcessResult& result);

/// The filter's start from the prior rest (with notes on an uncalibrated device and a rest that moved).
[[nodiscard]] FilterStart filterStart(const std::vector<InertialSample>& samples, const Trial& trial,
                                      const Rests& rests, ProcessResult& result);

/// The filter's problem: its samples, their process noise (raised across clipped readings), and
/// the rest it starts from; the start itself is set per run. It refers to `samples` and
/// `clipped`, which must outlive it.
[[nodiscard]] FilterProblem filterProblem(const std::vector<InertialSample>& samples, const Rests& rests,
                                          const std::vector<bool>& clipped, const ProcessResult& result);

/// The filter's runs: the first, then again while its smoothed estimate places more magnet passes,
/// turns the heading by more than its σ, or, for an uncalibrated device, moves the sensor errors
/// it is linearised at. Returns the last run (a cancelled or diverged one is a failure).
[[nodiscard]] Expected<FilterResult> runFilters(const std::vector<InertialSample>& samples, const Trial& trial,
                                                const std::optional<PathSpec>& path, const FilterStart& start,
                                                FilterProblem& problem, MeasurementPlan& plan,
                                                std::optional<std::size_t> heading_from, std::size_t motion_end_sample,
                                                const ProcessOptions& options, ProcessResult& result);

}  // namespace imutrace::nav::stages
