#include "imutrace/nav/filter.hpp"

#include <Eigen/LU>

namespace imutrace::nav {
namespace {

constexpr int kPacked = kErrorStates * (kErrorStates + 1) / 2;
using PackedCovariance = Eigen::Matrix<float, kPacked, 1>;

PackedCovariance pack(const ErrorCovariance& P) {
  PackedCovariance out;
  int n = 0;
  for (int c = 0; c < kErrorStates; ++c) {
    for (int r = 0; r <= c; ++r) out[n++] = static_cast<float>(P(r, c));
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

/// The interval from one sample to the next as the forward pass integrated it.
struct IntervalRecord {
  Quaternion q_global_imu_start;
  IntervalMotion motion;
};

}  // namespace

Eigen::Matrix3d Update::innovationCovariance(const Observation& o) const {
  const int m = o.rows;
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  const auto H = o.H.topRows(m);
  S.topLeftCorner(m, m) = H * P_ * H.transpose();
  for (int i = 0; i < m; ++i) S(i, i) += o.sigma[i] * o.sigma[i];
  return S;
}

void Update::apply(const Observation& o) {
  const int m = o.rows;
  UpdateRecord r;
  r.sample = sample_;
  r.rows = m;
  r.H = Eigen::Matrix<double, 3, kErrorStates>::Zero();
  r.H.topRows(m) = o.H.topRows(m);
  const Eigen::Matrix3d S = innovationCovariance(o);
  r.S_inverse = Eigen::Matrix3d::Zero();
  r.S_inverse.topLeftCorner(m, m) = S.topLeftCorner(m, m).inverse();
  const Eigen::Matrix<double, kErrorStates, 3> PHt = P_ * r.H.transpose();
  r.K = PHt * r.S_inverse;
  r.innovation = Eigen::Vector3d::Zero();
  r.innovation.head(m) = (o.measured - o.predicted).head(m);
  // Joseph form (I−KH)P(I−KH)ᵀ + KRKᵀ, expanded: P − K(HP) − (HP)ᵀKᵀ + K S Kᵀ.
  const Eigen::Matrix<double, kErrorStates, kErrorStates> KHP = r.K * PHt.transpose();
  P_ += r.K * S * r.K.transpose() - KHP - KHP.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  x_ = inject(x_, r.K * r.innovation);
  records_.push_back(r);
}

FilterResult runFilter(const FilterProblem& problem) {
  const std::vector<InertialSample>& samples = *problem.samples;
  const std::size_t n = samples.size();
  FilterResult result;
  result.states.resize(n);
  result.position_covariance.resize(n);
  std::vector<FilterState> predicted_states;
  std::vector<PackedCovariance> predicted_covariances;
  std::vector<IntervalRecord> intervals;
  if (problem.smooth) {
    predicted_states.resize(n);
    predicted_covariances.resize(n);
    intervals.resize(n > 0 ? n - 1 : 0);
  }
  std::vector<UpdateRecord> records;
  result.full_covariance.resize(problem.full_covariance_at.size());

  FilterState x = problem.initial;
  ErrorCovariance P = problem.initial_covariance;
  for (std::size_t k = 0; k < n; ++k) {
    if (problem.smooth) {
      predicted_states[k] = x;
      predicted_covariances[k] = pack(P);
    }
    Update update(x, P, records, k);
    if (problem.observer) problem.observer(k, update);
    if (!problem.smooth) {
      result.states[k] = x;
      result.position_covariance[k] = P.block<3, 3>(kPos, kPos);
      for (std::size_t i = 0; i < problem.full_covariance_at.size(); ++i) {
        if (problem.full_covariance_at[i] == k) result.full_covariance[i] = P;
      }
    }
    if (k + 1 == n) break;
    const IntervalMotion motion =
        intervalMotion(samples[k], samples[k + 1], x.accel_bias_mps2, x.gyro_bias_radps, x.gyro_scale);
    Transition(x.nav.q_global_imu, motion).propagateCovariance(P, problem.noise(k));
    if (problem.smooth) intervals[k] = {x.nav.q_global_imu, motion};
    x.nav = propagate(x.nav, motion, problem.gravity_global_mps2);
  }
  result.updates = records.size();
  if (!problem.smooth) return result;

  // Backward pass (modified Bryson–Frazier).
  ErrorVector lambda = ErrorVector::Zero();
  ErrorCovariance Lambda = ErrorCovariance::Zero();
  auto record = records.rbegin();
  for (std::size_t k = n; k-- > 0;) {
    for (; record != records.rend() && record->sample == k; ++record) {
      // Rows beyond record->rows are zero in H, K and S⁻¹, so the fixed 3-row forms hold.
      const auto& H = record->H;
      const auto& K = record->K;
      const Eigen::Matrix<double, kErrorStates, 3> HtSinv = H.transpose() * record->S_inverse;
      // λ ← (I−KH)ᵀλ + HᵀS⁻¹ν;  Λ ← (I−KH)ᵀΛ(I−KH) + HᵀS⁻¹H.
      const Eigen::Vector3d Kt_lambda = K.transpose() * lambda;
      lambda += HtSinv * record->innovation - H.transpose() * Kt_lambda;
      const Eigen::Matrix<double, kErrorStates, 3> W = Lambda * K;
      const Eigen::Matrix3d KtW = K.transpose() * W;
      const ErrorCovariance WH = W * H;
      Lambda += H.transpose() * (KtW * H) - WH - WH.transpose() + HtSinv * H;
      Lambda = 0.5 * (Lambda + Lambda.transpose()).eval();
    }
    const ErrorCovariance Pk = unpack(predicted_covariances[k]);
    result.states[k] = inject(predicted_states[k], Pk * lambda);
    const Eigen::Matrix<double, 3, kErrorStates> Pp = Pk.middleRows<3>(kPos);
    result.position_covariance[k] = Pp.middleCols<3>(kPos) - Pp * Lambda * Pp.transpose();
    for (std::size_t i = 0; i < problem.full_covariance_at.size(); ++i) {
      if (problem.full_covariance_at[i] == k) result.full_covariance[i] = Pk - Pk * Lambda * Pk;
    }
    if (k == 0) break;
    const Transition transition(intervals[k - 1].q_global_imu_start, intervals[k - 1].motion);
    lambda = transition.transposeTimes(lambda);
    transition.backPropagateInformation(Lambda);
  }
  return result;
}

}  // namespace imutrace::nav
