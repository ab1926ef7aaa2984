#include "imutrace/nav/filter.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "imutrace/nav/bias_linearisation.hpp"

namespace imutrace::nav {
namespace {

constexpr int kPacked = kErrorStates * (kErrorStates + 1) / 2;
/// Double precision: the smoother's P⁻ − P⁻ΛP⁻ cancels, and an uncalibrated IMU's covariance
/// spans eight decades (a bias across gravity known to 0.35 m/s², a position across a rail to a
/// millimetre); in single precision the smoothed variance across the rail came out as zero.
using PackedCovariance = Eigen::Matrix<double, kPacked, 1>;

PackedCovariance pack(const ErrorCovariance& P) {
  PackedCovariance out;
  int n = 0;
  for (int c = 0; c < kErrorStates; ++c) {
    for (int r = 0; r <= c; ++r) out[n++] = P(r, c);
  }
  return out;
}

ErrorCovariance unpack(const PackedCovariance& packed) {
  ErrorCovariance P;
  int n = 0;
  for (int c = 0; c < kErrorStates; ++c) {
    for (int r = 0; r <= c; ++r) P(r, c) = P(c, r) = packed[n++];
  }
  return P;
}

/// A sample at which the covariance was propagated to: the start of a stretch.
struct Epoch {
  std::size_t sample = 0;
  PackedCovariance predicted_covariance;  ///< P⁻ at the sample, before its updates
  FilterState updated;                    ///< the nominal state after the updates (before: nominal())
  Eigen::Matrix3d updated_position_covariance = Eigen::Matrix3d::Zero();  ///< for the filter alone
  Eigen::Vector3d updated_velocity_variance = Eigen::Vector3d::Zero();    ///< for the filter alone
  Eigen::Vector3d updated_attitude_variance = Eigen::Vector3d::Zero();    ///< for the filter alone
  Transition to_next;                                                     ///< the stretch to the next epoch
  std::size_t first_update = 0, updates = 0;                              ///< its records
};

const char* blockName(int i) {
  if (i >= kGravity) return "gravity";
  if (i >= kGyroMatrix) return "gyroscope's matrix error";
  if (i >= kAccelMatrix) return "accelerometer's matrix error";
  static constexpr const char* kNames[] = {"position", "velocity", "attitude", "accelerometer bias", "gyroscope bias"};
  return kNames[i / 3];
}

constexpr double kUnitNormTolerance = 1e-9;

/// Whether P, its diagonal finite and not negative, is symmetric and positive semi-definite, to
/// a millionth of its correlations: its correlation matrix plus 1e-6·I must have a Cholesky
/// factor, that is no eigenvalue below −1e-6 (on the variances themselves, which span eight
/// decades for an uncalibrated IMU, and with an LDLᵀ's pivots, the start's exact correlations of
/// ±1 between tilt and bias across gravity failed by rounding alone).
std::optional<std::string> notACovariance(const ErrorCovariance& P) {
  if (!P.allFinite()) return "the covariance is not finite";
  const ErrorVector sigma = P.diagonal().cwiseSqrt();
  const ErrorVector inverse = (sigma.array() > 0).select(sigma.cwiseInverse(), 1.0);
  const ErrorCovariance correlation = inverse.asDiagonal() * P * inverse.asDiagonal();
  constexpr double kTolerance = 1e-6;
  // (Updates keep P symmetric: this catches a start, or a covariance handed in, that is not.)
  if ((correlation - correlation.transpose()).cwiseAbs().maxCoeff() > kTolerance)
    return "the covariance is not symmetric";
  const ErrorCovariance shifted = correlation + kTolerance * ErrorCovariance::Identity();
  if (Eigen::LLT<ErrorCovariance>(shifted).info() != Eigen::Success) {
    return "the covariance is not positive semi-definite (a correlation beyond ±1)";
  }
  return std::nullopt;
}

/// The state and the covariance at a stretch's start (after its updates): the cause names the
/// block, e.g. "the variance of the velocity is not finite".
std::optional<std::string> unhealthy(const FilterState& x, const ErrorCovariance& P, bool whole_covariance) {
  if (!x.nav.allFinite() || !x.accel_bias_mps2.allFinite() || !x.gyro_bias_radps.allFinite() ||
      !x.accel_matrix_error.allFinite() || !x.gyro_matrix_error.allFinite() || !std::isfinite(x.gravity_mps2)) {
    return "the state is not finite";
  }
  if (std::abs(x.nav.q_global_imu.norm() - 1) > kUnitNormTolerance)
    return "the attitude's quaternion is not of unit norm";
  for (int i = 0; i < kErrorStates; ++i) {
    if (!std::isfinite(P(i, i))) return std::string("the variance of the ") + blockName(i) + " is not finite";
    if (P(i, i) < 0) return std::string("the variance of the ") + blockName(i) + " is negative";
  }
  if (whole_covariance) {
    if (auto why = notACovariance(P)) return why;
  }
  // Linearised along its own estimate, the filter holds tilt errors of some degrees: at a σ of
  // 0.3 rad an error of 2σ is 0.6 rad, where the small-angle terms it drops are 30 % of it and a
  // tilt error puts gravity into the motion, so its σ no longer say what the error can be: a
  // divergence too. Sunsided's hand-held MPU6050 turned about x with its gyroscope's bias unknown
  // passes it at 7.6 s (at 0.5 rad, as before, it passed, and ended 6.4 σ off); with the bias of
  // its static recording, its four turned recordings reach 0.09-0.20 rad; two minutes of a
  // body-worn MetaMotionC do not reach it. The heading is left out: without a
  // heading aid its σ may grow to anything, and its error turns the trajectory, not gravity.
  constexpr double kMostTiltSigma_rad = 0.3;
  const Eigen::Matrix3d R = x.nav.q_global_imu.toRotationMatrix();
  const Eigen::Matrix3d attitude_global = R * P.block<3, 3>(kAtt, kAtt) * R.transpose();
  const double tilt_sigma = std::sqrt(
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(attitude_global.topLeftCorner<2, 2>()).eigenvalues().maxCoeff());
  if (tilt_sigma > kMostTiltSigma_rad) {
    std::ostringstream cause;
    cause.precision(3);
    cause << "the tilt's σ reached " << tilt_sigma / kDegree_rad
          << "°, beyond what a filter linearised along its estimate follows, so its σ would not mean what they say "
             "(the gyroscope's bias σ is "
          << std::sqrt(P.block<3, 3>(kGyroBias, kGyroBias).diagonal().maxCoeff()) / kDegree_rad
          << " °/s: a still rest, or a calibrated gyroscope, narrows it)";
    return cause.str();
  }
  return std::nullopt;
}

/// The smoothed covariance of the error block starting at `row`: P⁻ − P⁻ΛP⁻ restricted to it.
Eigen::Matrix3d smoothedBlock(const ErrorCovariance& predicted, const ErrorCovariance& Lambda, int row) {
  const Eigen::Matrix<double, 3, kErrorStates> rows = predicted.middleRows<3>(row);
  return rows.middleCols<3>(row) - rows.lazyProduct(Lambda).lazyProduct(rows.transpose());
}

/// The attitude error's variance about the global axes: q = q̂ ⊗ Exp(δθ) with δθ in the IMU's
/// frame is the global rotation R̂ δθ.
Eigen::Vector3d globalAttitudeVariance(const FilterState& x, const Eigen::Matrix3d& local_covariance) {
  const Eigen::Matrix3d R = x.nav.q_global_imu.toRotationMatrix();
  return (R * local_covariance * R.transpose()).diagonal();
}

/// The smoothed state of an epoch and its position covariance: finite, and the variance not
/// below zero by more than rounding can explain.
std::optional<std::string> smoothedUnhealthy(const FilterState& x, const Eigen::Matrix3d& position_covariance,
                                             const Eigen::Matrix3d& predicted_position_covariance) {
  if (!x.nav.allFinite()) return "the smoothed state is not finite";
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(position_covariance(i, i))) return "the smoothed variance of the position is not finite";
    if (position_covariance(i, i) < -1e-9 * predicted_position_covariance(i, i)) {
      return "the smoothed variance of the position is negative (the forward run's covariance is inconsistent)";
    }
  }
  return std::nullopt;
}

class ForwardPass {
 public:
  explicit ForwardPass(const FilterProblem& p)
      : p_(p), x_(p.initial), P_(p.initial_covariance), bias_linearisation_(p.initial.accel_bias_mps2) {}

  /// Propagates the covariance to sample k, which starts a new stretch (once per sample).
  void ensureCovariance(std::size_t k) {
    if (!epochs_.empty() && epochs_.back().sample == k) return;
    if (!epochs_.empty()) {
      pending_.propagateCovariance(P_, pending_noise_);
      epochs_.back().to_next = pending_;
    }
    Epoch& e = epochs_.emplace_back();
    e.sample = k;
    if (p_.smooth) e.predicted_covariance = pack(P_);
    e.first_update = records_.size();
    pending_ = Transition();
  }

  void run() {
    const std::vector<InertialSample>& s = *p_.samples;
    const std::size_t n = s.size();
    nominal_.resize(n);
    filtered_full_.resize(p_.full_covariance_at.size());
    // Stretches end at the interval, at measurements and at changes of noise: reserve generously,
    // though never more than one a sample (an interval of 0 asks for that).
    const double period = n > 1 ? std::max(0.0, s.back().time_s - s.front().time_s) / static_cast<double>(n - 1) : 1.0;
    const double intervals =
        std::min(static_cast<double>(n), static_cast<double>(n) * period / std::max(p_.covariance_interval_s, 1e-9));
    epochs_.reserve(std::min(n + 1, static_cast<std::size_t>(intervals) + n / 8 + 16));
    records_.reserve(epochs_.capacity());
    for (std::size_t k = 0; k < n; ++k) {
      constexpr std::size_t kCancelCheckEvery = 4096;
      if (k % kCancelCheckEvery == 0 && p_.cancelled && p_.cancelled()) {
        cancelled_ = true;
        return;
      }
      if (k == 0 || k + 1 == n || pending_.duration_s() >= p_.covariance_interval_s || noiseChangesAt(k) ||
          requested(k)) {
        ensureCovariance(k);
      }
      nominal_[k] = x_;
      Update update(
          x_, P_, records_, k, [this, k] { ensureCovariance(k); }, inconsistency_, p_.refuse_inconsistent_updates);
      if (p_.observer) p_.observer(k, update);
      if (inconsistency_) {
        diverged_ = Divergence{k, *inconsistency_, true};
        return;
      }
      if (epochs_.back().sample == k) {
        // The whole covariance once a second of trial time, at the first stretch and at the last:
        // its 34×34 Cholesky at every 0.1 s stretch would be some 13 kflop × 36,000 an hour.
        const double t = s[k].time_s;
        const bool whole = k == 0 || k + 1 == n || t >= next_covariance_check_s_;
        if (whole) next_covariance_check_s_ = t + kCovarianceCheckInterval_s;
        if (auto cause = unhealthy(x_, P_, whole)) {
          diverged_ = Divergence{k, *cause};
          return;
        }
        Epoch& e = epochs_.back();
        e.updated = x_;
        e.updates = records_.size() - e.first_update;
        e.updated_position_covariance = P_.block<3, 3>(kPos, kPos);
        e.updated_velocity_variance = P_.block<3, 3>(kVel, kVel).diagonal();
        e.updated_attitude_variance = globalAttitudeVariance(x_, P_.block<3, 3>(kAtt, kAtt));
        for (std::size_t i = 0; i < p_.full_covariance_at.size(); ++i) {
          if (p_.full_covariance_at[i] == k) filtered_full_[i] = P_;
        }
      }
      if (k + 1 == n) break;
      pending_noise_ = p_.noise(k);
      const IntervalMotion motion = intervalMotion(s[k], s[k + 1], x_);
      bias_linearisation_.turn(motion);
      pending_ = pending_.then(atInitialRest(k) ? Transition(p_.initial.nav.q_global_imu, initialRestMotion(k))
                                                : Transition(x_.nav.q_global_imu, linearisedMotion(k)));
      x_.nav = propagate(x_.nav, motion, gravity_global_mps2(x_.gravity_mps2));
    }
  }

  /// Whether the interval from sample k lies within the initial rest.
  bool atInitialRest(std::size_t k) const {
    return p_.initial_rest && k >= p_.initial_rest->first && k < p_.initial_rest->last;
  }

  /// The interval from sample k as the rest's mean reading would give it, corrected by the
  /// initial state (FilterProblem::initial_rest).
  IntervalMotion initialRestMotion(std::size_t k) const {
    const RestSpan& rest = *p_.initial_rest;
    const auto& s = *p_.samples;
    const InertialSample a{s[k].time_s, rest.mean_force_imu_mps2, rest.mean_rate_imu_radps};
    const InertialSample b{s[k + 1].time_s, rest.mean_force_imu_mps2, rest.mean_rate_imu_radps};
    return intervalMotion(a, b, p_.initial);
  }

  /// The interval from sample k with the accelerometer's bias where the transition is linearised
  /// (bias_linearisation.hpp).
  IntervalMotion linearisedMotion(std::size_t k) const {
    FilterState at = x_;
    at.accel_bias_mps2 = bias_linearisation_.at(x_.accel_bias_mps2, x_.nav.q_global_imu);
    return intervalMotion((*p_.samples)[k], (*p_.samples)[k + 1], at);
  }

  bool cancelled() const { return cancelled_; }
  const std::optional<Divergence>& diverged() const { return diverged_; }
  const std::vector<Epoch>& epochs() const { return epochs_; }
  /// The nominal state of every sample, before its updates; taken, to become the result in place.
  std::vector<FilterState> takeNominal() { return std::move(nominal_); }
  const std::vector<UpdateRecord>& records() const { return records_; }
  /// The filter's covariance after the updates at FilterProblem::full_covariance_at.
  const std::vector<ErrorCovariance>& filteredFull() const { return filtered_full_; }

 private:
  bool requested(std::size_t k) const {
    return std::find(p_.full_covariance_at.begin(), p_.full_covariance_at.end(), k) != p_.full_covariance_at.end();
  }

  /// A stretch keeps one process noise: a sample whose interval's noise differs from the
  /// previous one's (a clipped reading) starts a new one.
  bool noiseChangesAt(std::size_t k) const {
    if (k == 0 || k + 1 >= p_.samples->size()) return false;
    const ProcessNoise a = p_.noise(k - 1), b = p_.noise(k);
    return a.accel_noise_density != b.accel_noise_density || a.gyro_noise_density != b.gyro_noise_density;
  }

  const FilterProblem& p_;
  FilterState x_;
  ErrorCovariance P_;
  BiasLinearisation bias_linearisation_;
  Transition pending_;
  ProcessNoise pending_noise_;
  std::vector<Epoch> epochs_;
  bool cancelled_ = false;
  std::optional<Divergence> diverged_;
  static constexpr double kCovarianceCheckInterval_s = 1.0;
  double next_covariance_check_s_ = -INFINITY;
  std::optional<std::string> inconsistency_;  ///< an update's (Update), ending the run
  std::vector<FilterState> nominal_;          ///< before the updates of each sample
  std::vector<UpdateRecord> records_;
  std::vector<ErrorCovariance> filtered_full_;
};

/// The filter's own estimate: the updated state at each sample, the position covariance between
/// epochs interpolated.
void filteredResult(ForwardPass& f, FilterResult& r) {
  r.states = f.takeNominal();
  const auto& epochs = f.epochs();
  for (std::size_t e = 0; e < epochs.size(); ++e) {
    const std::size_t from = epochs[e].sample;
    const std::size_t to = e + 1 < epochs.size() ? epochs[e + 1].sample : from + 1;
    const Epoch& a = epochs[e];
    const Epoch& b = e + 1 < epochs.size() ? epochs[e + 1] : a;
    for (std::size_t k = from; k < to; ++k) {
      if (k == from) r.states[k] = epochs[e].updated;
      const double u = static_cast<double>(k - from) / static_cast<double>(to - from);
      r.position_covariance[k] = (1 - u) * a.updated_position_covariance + u * b.updated_position_covariance;
      r.velocity_variance[k] = (1 - u) * a.updated_velocity_variance + u * b.updated_velocity_variance;
      r.attitude_variance[k] = (1 - u) * a.updated_attitude_variance + u * b.updated_attitude_variance;
    }
  }
  r.full_covariance = f.filteredFull();
}

}  // namespace

Eigen::Matrix3d Update::innovationCovariance(const Observation& o) const {
  ensure_();
  const Eigen::Matrix<double, 3, kErrorStates> H = paddedH(o);
  Eigen::Matrix3d S = H.lazyProduct(P_).lazyProduct(H.transpose());
  for (int i = 0; i < 3; ++i) S(i, i) += i < o.rows ? o.sigma[i] * o.sigma[i] : 1.0;
  return S;
}

const ErrorCovariance& Update::covariance() const {
  ensure_();
  return P_;
}

Eigen::Matrix<double, 3, kErrorStates> Update::paddedH(const Observation& o) {
  Eigen::Matrix<double, 3, kErrorStates> H = Eigen::Matrix<double, 3, kErrorStates>::Zero();
  H.topRows(o.rows) = o.H.topRows(o.rows);
  return H;
}

void Update::apply(const Observation& o) {
  if (inconsistency_) return;  // the run ends at this sample
  ensure_();
  const int m = o.rows;
  UpdateRecord r;
  r.sample = sample_;
  r.rows = m;
  const Eigen::Matrix<double, 3, kErrorStates> H = paddedH(o);
  const Eigen::Matrix3d S = innovationCovariance(o);
  // Rows beyond m have S = 1 and H = 0: their gain is zero and the fixed size holds.
  r.S_inverse = S.inverse();
  for (int i = m; i < 3; ++i) r.S_inverse.row(i).setZero(), r.S_inverse.col(i).setZero();
  const Eigen::Matrix<double, kErrorStates, 3> PHt = P_.lazyProduct(H.transpose());
  const Eigen::Matrix<double, kErrorStates, 3> K = PHt * r.S_inverse;
  r.H = H;
  r.K = K;
  r.innovation = Eigen::Vector3d::Zero();
  r.innovation.head(m) = (o.measured - o.predicted).head(m);
  // (An innovation that is not a number is left to the state's and covariance's checks.)
  if (const double nis = r.innovation.dot(r.S_inverse * r.innovation);
      refuse_inconsistent_ && o.checked && nis > kMostInnovationSquared) {
    std::ostringstream why;
    why.precision(3);
    why << "a " << o.name << " update lay " << std::sqrt(nis) << " σ from the filter's prediction (√(νᵀS⁻¹ν) over " << m
        << (m == 1 ? " row" : " rows")
        << "): the filter no longer describes its own error (its linearisation broke, or a σ claims what the data "
           "deny), so its σ would not mean what they say";
    inconsistency_ = why.str();
    return;
  }
  // Joseph form (I−KH)P(I−KH)ᵀ + KRKᵀ, expanded: P − K(HP) − (HP)ᵀKᵀ + K S Kᵀ.
  const ErrorCovariance KHP = K.lazyProduct(PHt.transpose());
  P_ += (K * S).lazyProduct(K.transpose()) - KHP - KHP.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  x_ = inject(x_, K * r.innovation);
  records_.push_back(r);
}

FilterResult runFilter(const FilterProblem& problem) {
  const std::size_t n = problem.samples->size();
  FilterResult result;
  result.position_covariance.resize(n);
  result.velocity_variance.resize(n);
  result.attitude_variance.resize(n);
  result.full_covariance.resize(problem.full_covariance_at.size());
  ForwardPass forward(problem);
  forward.run();
  if (forward.cancelled() || forward.diverged()) {
    FilterResult stopped;
    stopped.cancelled = forward.cancelled();
    stopped.diverged = forward.diverged();
    return stopped;
  }
  const auto& epochs = forward.epochs();
  const auto& records = forward.records();
  result.updates = records.size();
  if (!problem.smooth) {
    filteredResult(forward, result);
    return result;
  }

  // Backward pass (modified Bryson–Frazier) over the epochs. Within a stretch the nominal states
  // run on from the updated state at its start to the predicted one at its end, and the
  // smoothed error relative to them is interpolated between those two ends (over a tenth of a
  // second it is linear in time to second order: it changes by δv·t), as is the position
  // covariance.
  ErrorVector lambda = ErrorVector::Zero();
  ErrorCovariance Lambda = ErrorCovariance::Zero();
  Eigen::Matrix3d next_position_covariance = Eigen::Matrix3d::Zero();
  Eigen::Vector3d next_velocity_variance = Eigen::Vector3d::Zero();
  Eigen::Vector3d next_attitude_variance = Eigen::Vector3d::Zero();
  ErrorVector next_correction = ErrorVector::Zero();  ///< smoothed error at the next epoch, before its updates
  // The nominal states become the smoothed ones in place, from the end (a stretch reads only its own).
  result.states = forward.takeNominal();
  for (std::size_t e = epochs.size(); e-- > 0;) {
    const Epoch& epoch = epochs[e];
    if (e + 1 < epochs.size()) {
      lambda = epoch.to_next.transposeTimes(lambda);
      epoch.to_next.backPropagateInformation(Lambda);
    }
    for (std::size_t i = epoch.first_update + epoch.updates; i-- > epoch.first_update;) {
      // Rows beyond record.rows are zero in H, K and S⁻¹, so the fixed 3-row forms hold.
      const UpdateRecord& record = records[i];
      const Eigen::Matrix<double, 3, kErrorStates>& H = record.H;
      const Eigen::Matrix<double, kErrorStates, 3>& K = record.K;
      // (Small fixed-size products: lazyProduct keeps Eigen from its blocked general kernel.)
      const Eigen::Matrix<double, kErrorStates, 3> HtSinv = H.transpose().lazyProduct(record.S_inverse);
      // λ ← (I−KH)ᵀλ + HᵀS⁻¹ν;  Λ ← (I−KH)ᵀΛ(I−KH) + HᵀS⁻¹H.
      const Eigen::Vector3d Kt_lambda = K.transpose() * lambda;
      lambda += HtSinv * record.innovation - H.transpose() * Kt_lambda;
      const Eigen::Matrix<double, kErrorStates, 3> W = Lambda.lazyProduct(K);
      const Eigen::Matrix3d KtW = K.transpose().lazyProduct(W);
      const Eigen::Matrix<double, kErrorStates, 3> HtKtW = H.transpose().lazyProduct(KtW);
      const ErrorCovariance WH = W.lazyProduct(H);
      Lambda += HtKtW.lazyProduct(H) - WH - WH.transpose() + HtSinv.lazyProduct(H);
      Lambda = 0.5 * (Lambda + Lambda.transpose()).eval();
    }
    const ErrorCovariance Pk = unpack(epoch.predicted_covariance);
    const ErrorVector correction = Pk * lambda;
    const FilterState smoothed = inject(result.states[epoch.sample], correction);
    const Eigen::Matrix3d position_covariance = smoothedBlock(Pk, Lambda, kPos);
    if (auto cause = smoothedUnhealthy(smoothed, position_covariance, Pk.block<3, 3>(kPos, kPos))) {
      FilterResult stopped;
      stopped.diverged = Divergence{epoch.sample, *cause};
      return stopped;
    }
    for (std::size_t i = 0; i < problem.full_covariance_at.size(); ++i) {
      if (problem.full_covariance_at[i] == epoch.sample) result.full_covariance[i] = Pk - Pk * Lambda * Pk;
    }
    // The stretch up to the next epoch.
    const std::size_t to = e + 1 < epochs.size() ? epochs[e + 1].sample : epoch.sample + 1;
    result.states[epoch.sample] = smoothed;
    result.position_covariance[epoch.sample] = position_covariance;
    const Eigen::Matrix<double, 3, kErrorStates> Pv = Pk.middleRows<3>(kVel);
    const Eigen::Vector3d velocity_variance =
        Pv.middleCols<3>(kVel).diagonal() - Pv.lazyProduct(Lambda).cwiseProduct(Pv).rowwise().sum();
    result.velocity_variance[epoch.sample] = velocity_variance;
    const Eigen::Vector3d attitude_variance = globalAttitudeVariance(smoothed, smoothedBlock(Pk, Lambda, kAtt));
    result.attitude_variance[epoch.sample] = attitude_variance;
    const ErrorVector start = difference(smoothed, epoch.updated);
    if (e + 1 == epochs.size()) {
      next_position_covariance = position_covariance;
      next_velocity_variance = velocity_variance;
      next_attitude_variance = attitude_variance;
      next_correction = start;
    }
    for (std::size_t k = epoch.sample + 1; k < to; ++k) {
      const double u = static_cast<double>(k - epoch.sample) / static_cast<double>(to - epoch.sample);
      result.states[k] = inject(result.states[k], (1 - u) * start + u * next_correction);
      result.position_covariance[k] = (1 - u) * position_covariance + u * next_position_covariance;
      result.velocity_variance[k] = (1 - u) * velocity_variance + u * next_velocity_variance;
      result.attitude_variance[k] = (1 - u) * attitude_variance + u * next_attitude_variance;
    }
    next_position_covariance = position_covariance;
    next_velocity_variance = velocity_variance;
    next_attitude_variance = attitude_variance;
    next_correction = correction;
  }
  return result;
}

}  // namespace imutrace::nav
