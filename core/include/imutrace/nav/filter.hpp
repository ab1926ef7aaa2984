#pragma once
/// \file filter.hpp
/// The error-state extended Kalman filter over a trial's inertial samples, and the
/// Rauch–Tung–Striebel smoother that follows it, in Bierman's modified Bryson–Frazier form:
/// the backward pass carries the adjoint λ and its information Λ, so it never inverts a
/// covariance, and the smoothed state is x̂⁻ ⊕ P⁻λ with covariance P⁻ − P⁻ΛP⁻ (Bierman,
/// "Factorization Methods for Discrete Sequential Estimation", 1977, ch. X).
///
/// The nominal state is integrated at every sample; the covariance is propagated once per short
/// stretch (FilterProblem::covariance_interval_s), with the stretch's transition composed from
/// its samples' in block form, and whenever a measurement needs it. Per stretch the forward pass
/// keeps the predicted covariance as its upper triangle, which the smoother reads back; per
/// sample only the nominal state. Going back, the smoothed error of a stretch's first sample is
/// carried through its samples by their transitions. Updates are the Joseph form, expanded so
/// that it costs O(n² m) for m rows, and keep P symmetric.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "imutrace/nav/error_state.hpp"
#include "imutrace/nav/strapdown.hpp"

namespace imutrace::nav {

/// One measurement of up to three rows: measured = h(x) + noise, H = ∂h/∂δx at the nominal state.
struct Observation {
  const char* name = "measurement";  ///< what it measures, for messages ("zero-velocity")
  /// Whether its innovation is held to the filter's prediction (Update::kMostInnovationSquared):
  /// not for a pseudo-measurement, such as a truncation at a wall, which may move an estimate
  /// from far outside.
  bool checked = true;
  int rows = 0;
  Eigen::Matrix<double, 3, kErrorStates> H = Eigen::Matrix<double, 3, kErrorStates>::Zero();
  Eigen::Vector3d predicted = Eigen::Vector3d::Zero();  ///< h(x)
  Eigen::Vector3d measured = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma = Eigen::Vector3d::Ones();  ///< of each row's noise
};

/// An update as the smoother needs it (rows beyond `rows` are zero). H and K in double
/// precision: kept in single, the smoothed variance along an uncalibrated spinning rail, where a
/// stop's zero-velocity updates take σ from 0.2 m to 3 mm, cancelled to zero for two seconds of
/// the motion (σ 0.0 mm, the error 4 mm).
struct UpdateRecord {
  std::size_t sample = 0;
  int rows = 0;
  Eigen::Matrix<double, 3, kErrorStates> H;
  Eigen::Matrix<double, kErrorStates, 3> K;
  Eigen::Matrix3d S_inverse;
  Eigen::Vector3d innovation;
};

/// What an observer sees and does at one sample: the current estimate, and updates of it. The
/// covariance is brought to the sample when it is first asked for.
class Update {
 public:
  /// `inconsistency` is set, and the observation not applied, when its innovation lies beyond
  /// kMostInnovationSquared of its own covariance.
  /// Unless `refuse_inconsistent` is false: then every observation is applied.
  Update(FilterState& x, ErrorCovariance& P, std::vector<UpdateRecord>& records, std::size_t sample,
         std::function<void()> bring_covariance_here, std::optional<std::string>& inconsistency,
         bool refuse_inconsistent = true)
      : x_(x),
        P_(P),
        records_(records),
        sample_(sample),
        ensure_(std::move(bring_covariance_here)),
        inconsistency_(inconsistency),
        refuse_inconsistent_(refuse_inconsistent) {}
  /// νᵀS⁻¹ν beyond which an innovation says that the filter no longer describes its error (its
  /// linearisation broke, or a σ claims what the data deny): 20σ on one row, where a Gaussian
  /// gives odds below 10⁻⁸⁰. A net for gross failures, not a test of fine consistency: the
  /// coverage bench's consistent families stay under 25 over 360 runs, and hand-held rests,
  /// widened for their motion, reached 270 in one of sunsided's recordings that ends within 3σ.
  static constexpr double kMostInnovationSquared = 400;
  [[nodiscard]] const FilterState& state() const { return x_; }
  [[nodiscard]] const ErrorCovariance& covariance() const;
  /// Innovation covariance H P Hᵀ + R of the observation.
  [[nodiscard]] Eigen::Matrix3d innovationCovariance(const Observation& o) const;
  /// Applies the observation to the state and the covariance, unless its innovation is beyond
  /// kMostInnovationSquared (or an earlier one of this sample was): it then sets the
  /// inconsistency, which ends the run at this sample, and changes nothing.
  void apply(const Observation& o);

 private:
  /// H with the rows beyond o.rows zero.
  static Eigen::Matrix<double, 3, kErrorStates> paddedH(const Observation& o);

  FilterState& x_;
  ErrorCovariance& P_;
  std::vector<UpdateRecord>& records_;
  std::size_t sample_;
  std::function<void()> ensure_;
  std::optional<std::string>& inconsistency_;
  bool refuse_inconsistent_;
};

/// Called once per sample, before the interval that starts there is propagated.
using Observer = std::function<void(std::size_t sample, Update& update)>;

/// Process noise of each interval (e.g. raised across clipped accelerometer samples).
using NoiseOfInterval = std::function<ProcessNoise(std::size_t first_sample)>;

/// Samples at rest, [first, last], and their mean reading.
struct RestSpan {
  std::size_t first = 0, last = 0;
  Eigen::Vector3d mean_force_imu_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_rate_imu_radps = Eigen::Vector3d::Zero();
};

struct FilterProblem {
  const std::vector<InertialSample>* samples = nullptr;
  /// The rest the filter starts from (the prior static phase). There the transition is
  /// linearised at the span's mean reading and at the initial state, the first estimate, not at
  /// each sample's reading and the estimate as its updates move it (the nominal state still
  /// integrates every sample). Otherwise the updates' small moves of the biases, driven by the
  /// samples' noise, make the heading and the accelerometer's bias across gravity, which rest
  /// cannot tell, look observable: the zero-velocity updates then learnt them, an uncalibrated
  /// bias σ of 0.35 m/s² fell to 0.11 m/s² in 8 s of rest, and the motion after it was 3 to 10
  /// times outside its σ (first-estimate Jacobians: Huang, Mourikis and Roumeliotis,
  /// "Observability-based rules for designing consistent EKF SLAM estimators", IJRR 2010).
  /// Later rests are linearised as the motion is: their first estimate comes after the motion's
  /// errors, and holding it made the rails worse (measured again with the start linearised at
  /// its corrected force: the uncalibrated rolling rail's height 93 → 76 % within 3σ, and 5 of
  /// 90 uncalibrated rail runs refused). Everywhere after the start the accelerometer's bias is
  /// linearised where bias_linearisation.hpp says, which keeps what no turn has told at its
  /// first estimate.
  std::optional<RestSpan> initial_rest;
  FilterState initial;
  ErrorCovariance initial_covariance = ErrorCovariance::Identity();
  NoiseOfInterval noise;
  Observer observer;
  bool smooth = true;
  /// false: an update far beyond its prediction is applied all the same, for a run whose
  /// estimate only says where a later run is linearised, never a result.
  bool refuse_inconsistent_updates = true;
  double covariance_interval_s = 0.1;           ///< longest stretch between covariance propagations
  std::vector<std::size_t> full_covariance_at;  ///< samples whose whole covariance is wanted
  /// Asked now and then (every few thousand samples); true stops the run, which then returns
  /// with `cancelled` set and nothing else.
  std::function<bool()> cancelled;
};

/// Where and why a run stopped being an estimate: a state or a variance that is not a finite
/// number, a variance below zero, a tilt's σ beyond half a radian, or an update far beyond its
/// prediction (Update::kMostInnovationSquared).
struct Divergence {
  std::size_t sample = 0;
  std::string cause;
  bool beyond_prediction = false;  ///< an update's innovation, not a state or a variance
};

struct FilterResult {
  std::vector<FilterState> states;                   ///< smoothed (or filtered, without smoothing), per sample
  std::vector<Eigen::Matrix3d> position_covariance;  ///< of `states`, m²
  std::vector<Eigen::Vector3d> velocity_variance;    ///< of `states`, per axis, (m/s)²
  /// Of `states`' attitude, as rotations about the global x, y and z axes (two tilts and the
  /// heading), rad².
  std::vector<Eigen::Vector3d> attitude_variance;
  std::vector<ErrorCovariance> full_covariance;  ///< at FilterProblem::full_covariance_at, same order
  std::size_t updates = 0;
  bool cancelled = false;
  /// Set when the run diverged; nothing else is then set.
  std::optional<Divergence> diverged;
};

[[nodiscard]] FilterResult runFilter(const FilterProblem& problem);

}  // namespace imutrace::nav
