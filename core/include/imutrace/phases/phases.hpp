#pragma once
/// \file phases.hpp
/// The phases of a trial (thesis ch. 5): prior static, dynamic (in the pipe), free fall,
/// impact, posterior static (in the bucket) and handling (taking the IMU out, C–D).
///
/// Detection is sample-wise (stillness.hpp): a sample is still when a 0.2 s window that holds it
/// spreads within four times the quietest tenth of the windows (the sensor's own noise,
/// measured), falling when the accelerometer reads under half of the gravity measured while
/// still. Prior static runs from the start to the first sample that moves; free fall is the
/// longest falling run of 0.08 s or more (so a fall of 0.1 s is never missed), from the sample the magnitude drops
/// through half of gravity (the exit) to the first of the impact, which follows it;
/// posterior static is the first still stretch after a free fall, or else the one that reaches
/// the end of the recording, or else the longest when more of the motion comes before it than
/// after (so a dwell during a round trip stays dynamic, and an activity with pauses is motion to
/// its end); what moves after the posterior static is handling. An IMU at constant velocity
/// feels nothing: such stretches look still, and the trial file's phases correct them.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/trial.hpp"

namespace imutrace {

enum class PhaseKind { PriorStatic, Dynamic, FreeFall, Impact, PosteriorStatic, Handling };

/// "prior_static", "dynamic", "free_fall", "impact", "posterior_static", "handling".
[[nodiscard]] std::string_view phaseKindName(PhaseKind kind);
[[nodiscard]] std::optional<PhaseKind> phaseKindFromName(std::string_view name);

struct Phase {
  PhaseKind kind = PhaseKind::Dynamic;
  double start_s = 0, end_s = 0;  ///< trial time
  bool manual = false;            ///< given in the trial file
  // Statistics over the phase (accelerometer and gyroscope as stored, i.e. calibrated if a
  // calibration was applied).
  double accel_mean_mps2 = 0, accel_std_mps2 = 0, accel_peak_mps2 = 0;  ///< of |specific force|
  double gyro_mean_radps = 0, gyro_peak_radps = 0;                      ///< of |rate|
};

struct PhaseOptions {
  double min_static_s = 1.0;  ///< shortest stretch that counts as static
  double min_fall_s = 0.08;   ///< shortest free fall (one of 0.1 s loses a sample at each end to the averaging)
  double window_s = 0.2;      ///< of the stillness statistics
};

/// Detected phases, in time order, covering the trial. Needs accelerometer and gyroscope.
[[nodiscard]] Expected<std::vector<Phase>> detectPhases(const Trial& trial, const PhaseOptions& options = {});

/// Every still stretch of at least options.min_static_s (start, end), by the same test as the
/// static phases: also dwells in the middle of a motion, and steady cruises, which feel the same.
[[nodiscard]] std::vector<std::pair<double, double>> stillStretches(const Trial& trial,
                                                                    const PhaseOptions& options = {});

/// Fills the statistics of `phase` from the trial's streams.
void measurePhase(const Trial& trial, Phase& phase);

/// The phases to use: those set by hand (measured), or else the detected ones.
[[nodiscard]] Expected<std::vector<Phase>> trialPhases(const Trial& trial, const std::vector<Phase>& manual,
                                                       const PhaseOptions& options = {});

}  // namespace imutrace
