#pragma once
/// \file allan.hpp
/// Noise identification from a static recording: overlapping Allan deviation per axis and the
/// fits of its terms (IEEE Std 952-1997, annex C), in the units the filter takes.
///
/// For a rate signal with white noise of density N (unit/√Hz), bias instability B and rate
/// random walk K (unit/s/√Hz): σ(τ) = N/√τ on the slope −½, σ_min ≈ 0.664·B at the flat bottom,
/// σ(τ) = K·√(τ/3) on the slope +½. For the gyroscope N is the angle random walk and K the rate
/// random walk; for the accelerometer, velocity random walk and its bias random walk.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/trial.hpp"

namespace imutrace {

/// σ(τ) of one axis at cluster times τ (overlapping estimator).
struct AllanCurve {
  std::vector<double> tau_s;
  std::vector<double> deviation;  ///< in the signal's unit
};

/// Overlapping Allan deviation of samples at a constant period, about 10 cluster times a decade
/// from one sample to a tenth of the record.
[[nodiscard]] AllanCurve allanDeviation(const std::vector<double>& samples, double period_s);

struct AllanTerms {
  double white_noise_density = 0;  ///< N, unit/√Hz (σ on the −½ slope, read at τ = 1 s)
  double bias_instability = 0;     ///< B, unit (σ_min / 0.664); 0 when no minimum was reached
  double bias_instability_tau_s = 0;
  double rate_random_walk = 0;  ///< K, unit/s/√Hz (σ on the +½ slope, read at τ = 3 s); 0 when not seen
  /// When K was not seen: the largest the curve allows (min over τ of σ(τ)·√(3/τ)), which the
  /// filter takes: a record too short to show a walk does not show there is none.
  double rate_random_walk_bound = 0;
  std::vector<std::string> warnings;  ///< e.g. a record too short for a term
};

[[nodiscard]] AllanTerms fitAllanTerms(const AllanCurve& curve, double record_s);

/// The noise of a static recording's accelerometer and gyroscope, per axis.
struct NoiseReport {
  std::string source;
  double record_s = 0;
  std::vector<std::string> warnings;  ///< about the record as a whole
  struct Sensor {
    std::string name;  ///< "accelerometer", "gyroscope"
    std::string unit;  ///< of the signal, "m/s^2" or "rad/s"
    AllanCurve curves[3];
    AllanTerms terms[3];
  };
  std::vector<Sensor> sensors;
};

/// Needs a trial with a motionless accelerometer and/or gyroscope: the whole recording is used,
/// and a warning says so when much of it is not motionless.
[[nodiscard]] Expected<NoiseReport> identifyNoise(const Trial& trial);

}  // namespace imutrace
