#include "imutrace/nav/error_state.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace imutrace::nav {

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

Transition::Transition() {
  for (auto& row : b_) {
    for (auto& block : row) block.setZero();
  }
  b_[kRowAtt][0].setIdentity();
}

Transition::Transition(const Quaternion& q, const IntervalMotion& m) : Transition() {
  h_ = m.h_s;
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Matrix3d R_global_mid = R * m.q_start_mid.toRotationMatrix();
  const Eigen::Matrix3d R_end = m.q_start_end.toRotationMatrix();
  b_[kRowPos][0] = -R * skew(m.delta_p_start_m);
  b_[kRowVel][0] = -R * skew(m.delta_v_start_mps);
  b_[kRowAtt][0] = R_end.transpose();
  // The accelerometer bias's blocks: Simpson's weights of the interval's turning, as integrated.
  b_[kRowPos][1] = -(h_ * h_ / 6) * (R + 2 * R_global_mid);
  b_[kRowVel][1] = -(h_ / 6) * (R + 4 * R_global_mid + R * R_end);
  // A rate error δω (= −δb_g here) turns the attitude by h δω and, within the interval,
  // the specific force: (h²/2) R[f̄]× per rad/s in velocity, (h³/6) R[f̄]× in position.
  const Eigen::Matrix3d force_turn = (0.5 * h_ * h_) * R * skew(m.mean_force_imu_mps2);
  b_[kRowPos][2] = (h_ / 3) * force_turn;
  b_[kRowVel][2] = force_turn;
  b_[kRowAtt][2] = -h_ * Eigen::Matrix3d::Identity();
  // Column j of a matrix error is an error of the force (rate) in proportion to its j-th
  // component, which changes over the interval: δf = δb_a − δS_a f(t), δω = −δb_g + δS_g ω(t),
  // f and ω linear in t, integrated as the strapdown step integrates them.
  const Eigen::Vector3d &f0 = m.force_start_imu_mps2, &f1 = m.force_end_imu_mps2, f_mid = 0.5 * (f0 + f1);
  const Eigen::Vector3d &w0 = m.rate_start_imu_radps, &w1 = m.rate_end_imu_radps;
  const Eigen::Matrix3d R_end_global = R * R_end;
  for (int j = 0; j < 3; ++j) {
    b_[kRowPos][3 + j] = (h_ * h_ / 6) * (f0[j] * R + 2 * f_mid[j] * R_global_mid);
    b_[kRowVel][3 + j] = (h_ / 6) * (f0[j] * R + 4 * f_mid[j] * R_global_mid + f1[j] * R_end_global);
    // ∫θ dt and ∫(h − t) θ dt of θ(t) = ∫ω: weights (2ω₀ + ω₁)/3 and (3ω₀ + ω₁)/4 of the mean's.
    b_[kRowPos][6 + j] = -b_[kRowPos][2] * ((3 * w0[j] + w1[j]) / 4);
    b_[kRowVel][6 + j] = -b_[kRowVel][2] * ((2 * w0[j] + w1[j]) / 3);
    b_[kRowAtt][6 + j] = (0.5 * h_ * (w0[j] + w1[j])) * Eigen::Matrix3d::Identity();
  }
}

Transition Transition::then(const Transition& next) const {
  Transition out;
  out.h_ = h_ + next.h_;
  const auto& a = b_;       // first
  const auto& b = next.b_;  // then
  for (int c = 0; c < kGroups; ++c) {
    // Row r of Φ_b Φ_a: Φ_a's row r, carried through Φ_b's dependence on v and θ, plus Φ_b's own
    // dependence on the sensor errors (which Φ_a leaves as they are); the groups that do not
    // turn the attitude have no θ row in Φ_a to carry.
    const bool att = c == 0;
    out.b_[kRowPos][c] = a[kRowPos][c] + next.h_ * a[kRowVel][c];
    out.b_[kRowVel][c] = a[kRowVel][c];
    if (att || kTurns[c]) {
      out.b_[kRowPos][c] += b[kRowPos][0] * a[kRowAtt][c];
      out.b_[kRowVel][c] += b[kRowVel][0] * a[kRowAtt][c];
      out.b_[kRowAtt][c] = b[kRowAtt][0] * a[kRowAtt][c];
    }
    if (!att) {
      out.b_[kRowPos][c] += b[kRowPos][c];
      out.b_[kRowVel][c] += b[kRowVel][c];
      out.b_[kRowAtt][c] += b[kRowAtt][c];
    }
  }
  return out;
}

void Transition::propagateCovariance(ErrorCovariance& P, const ProcessNoise& n) const {
  // Rows: M = Φ P.
  ErrorCovariance M = P;
  M.middleRows<3>(kPos) += h_ * P.middleRows<3>(kVel);
  for (int c = 0; c < kGroups; ++c) {
    M.middleRows<3>(kPos) += b_[kRowPos][c] * P.middleRows<3>(kColumns[c]);
    M.middleRows<3>(kVel) += b_[kRowVel][c] * P.middleRows<3>(kColumns[c]);
  }
  M.row(kPos + 2) -= (0.5 * h_ * h_) * P.row(kGravity);
  M.row(kVel + 2) -= h_ * P.row(kGravity);
  M.middleRows<3>(kAtt) = b_[kRowAtt][0] * P.middleRows<3>(kAtt);
  for (int c = 1; c < kGroups; ++c) {
    if (kTurns[c]) M.middleRows<3>(kAtt) += b_[kRowAtt][c] * P.middleRows<3>(kColumns[c]);
  }
  // Columns: P = M Φᵀ.
  P = M;
  P.middleCols<3>(kPos) += h_ * M.middleCols<3>(kVel);
  for (int c = 0; c < kGroups; ++c) {
    P.middleCols<3>(kPos) += M.middleCols<3>(kColumns[c]) * b_[kRowPos][c].transpose();
    P.middleCols<3>(kVel) += M.middleCols<3>(kColumns[c]) * b_[kRowVel][c].transpose();
  }
  P.col(kPos + 2) -= (0.5 * h_ * h_) * M.col(kGravity);
  P.col(kVel + 2) -= h_ * M.col(kGravity);
  P.middleCols<3>(kAtt) = M.middleCols<3>(kAtt) * b_[kRowAtt][0].transpose();
  for (int c = 1; c < kGroups; ++c) {
    if (kTurns[c]) P.middleCols<3>(kAtt) += M.middleCols<3>(kColumns[c]) * b_[kRowAtt][c].transpose();
  }
  // Q: white specific-force noise integrated twice (Van Loan), rate noise once, bias walks.
  const double qa = n.accel_noise_density * n.accel_noise_density;
  const double h2 = h_ * h_;
  for (int i = 0; i < 3; ++i) {
    P(kPos + i, kPos + i) += qa * h2 * h_ / 3;
    P(kPos + i, kVel + i) += qa * h2 / 2;
    P(kVel + i, kPos + i) += qa * h2 / 2;
    P(kVel + i, kVel + i) += qa * h_;
    P(kAtt + i, kAtt + i) += n.gyro_noise_density * n.gyro_noise_density * h_;
    P(kAccelBias + i, kAccelBias + i) += n.accel_bias_walk * n.accel_bias_walk * h_;
    P(kGyroBias + i, kGyroBias + i) += n.gyro_bias_walk * n.gyro_bias_walk * h_;
  }
  P = 0.5 * (P + P.transpose()).eval();
}

void Transition::backPropagateInformation(ErrorCovariance& L) const {
  // Rows: M = Φᵀ Λ.
  ErrorCovariance M = L;
  M.middleRows<3>(kVel) += h_ * L.middleRows<3>(kPos);
  M.middleRows<3>(kAtt) = b_[kRowAtt][0].transpose() * L.middleRows<3>(kAtt);
  for (int c = 0; c < kGroups; ++c) {
    M.middleRows<3>(kColumns[c]) +=
        b_[kRowPos][c].transpose() * L.middleRows<3>(kPos) + b_[kRowVel][c].transpose() * L.middleRows<3>(kVel);
  }
  for (int c = 1; c < kGroups; ++c) {
    if (kTurns[c]) M.middleRows<3>(kColumns[c]) += b_[kRowAtt][c].transpose() * L.middleRows<3>(kAtt);
  }
  M.row(kGravity) -= (0.5 * h_ * h_) * L.row(kPos + 2) + h_ * L.row(kVel + 2);
  // Columns: Λ = M Φ.
  L = M;
  L.middleCols<3>(kVel) += h_ * M.middleCols<3>(kPos);
  L.middleCols<3>(kAtt) = M.middleCols<3>(kAtt) * b_[kRowAtt][0];
  for (int c = 0; c < kGroups; ++c) {
    L.middleCols<3>(kColumns[c]) += M.middleCols<3>(kPos) * b_[kRowPos][c] + M.middleCols<3>(kVel) * b_[kRowVel][c];
  }
  for (int c = 1; c < kGroups; ++c) {
    if (kTurns[c]) L.middleCols<3>(kColumns[c]) += M.middleCols<3>(kAtt) * b_[kRowAtt][c];
  }
  L.col(kGravity) -= (0.5 * h_ * h_) * M.col(kPos + 2) + h_ * M.col(kVel + 2);
  L = 0.5 * (L + L.transpose()).eval();
}

ErrorVector Transition::transposeTimes(const ErrorVector& l) const {
  ErrorVector out = l;
  out.segment<3>(kVel) += h_ * l.segment<3>(kPos);
  out.segment<3>(kAtt) = b_[kRowAtt][0].transpose() * l.segment<3>(kAtt);
  for (int c = 0; c < kGroups; ++c) {
    out.segment<3>(kColumns[c]) +=
        b_[kRowPos][c].transpose() * l.segment<3>(kPos) + b_[kRowVel][c].transpose() * l.segment<3>(kVel);
  }
  for (int c = 1; c < kGroups; ++c) {
    if (kTurns[c]) out.segment<3>(kColumns[c]) += b_[kRowAtt][c].transpose() * l.segment<3>(kAtt);
  }
  out[kGravity] -= 0.5 * h_ * h_ * l[kPos + 2] + h_ * l[kVel + 2];
  return out;
}

ErrorCovariance Transition::dense() const {
  ErrorCovariance F = ErrorCovariance::Identity();
  F.block<3, 3>(kPos, kVel) = h_ * Eigen::Matrix3d::Identity();
  for (int c = 0; c < kGroups; ++c) {
    F.block<3, 3>(kPos, kColumns[c]) = b_[kRowPos][c];
    F.block<3, 3>(kVel, kColumns[c]) = b_[kRowVel][c];
    F.block<3, 3>(kAtt, kColumns[c]) = b_[kRowAtt][c];
  }
  F(kPos + 2, kGravity) = -0.5 * h_ * h_;
  F(kVel + 2, kGravity) = -h_;
  return F;
}

IntervalMotion intervalMotion(const InertialSample& a, const InertialSample& b, const FilterState& x) {
  return intervalMotion(a, b, x.accel_bias_mps2, x.gyro_bias_radps, x.gyro_matrix_error, x.accel_matrix_error);
}

FilterState inject(const FilterState& x, const ErrorVector& dx) {
  FilterState out = x;
  out.nav.p_global_m += dx.segment<3>(kPos);
  out.nav.v_global_mps += dx.segment<3>(kVel);
  out.nav.q_global_imu = (x.nav.q_global_imu * rotationFromVector(dx.segment<3>(kAtt))).normalized();
  out.accel_bias_mps2 += dx.segment<3>(kAccelBias);
  out.gyro_bias_radps += dx.segment<3>(kGyroBias);
  out.accel_matrix_error += Eigen::Map<const Eigen::Matrix3d>(dx.data() + kAccelMatrix);
  out.gyro_matrix_error += Eigen::Map<const Eigen::Matrix3d>(dx.data() + kGyroMatrix);
  out.gravity_mps2 += dx[kGravity];
  return out;
}

ErrorVector difference(const FilterState& x, const FilterState& y) {
  ErrorVector dx;
  dx.segment<3>(kPos) = x.nav.p_global_m - y.nav.p_global_m;
  dx.segment<3>(kVel) = x.nav.v_global_mps - y.nav.v_global_mps;
  const Eigen::AngleAxisd turn(y.nav.q_global_imu.conjugate() * x.nav.q_global_imu);
  dx.segment<3>(kAtt) = turn.angle() * turn.axis();
  dx.segment<3>(kAccelBias) = x.accel_bias_mps2 - y.accel_bias_mps2;
  dx.segment<3>(kGyroBias) = x.gyro_bias_radps - y.gyro_bias_radps;
  Eigen::Map<Eigen::Matrix3d>(dx.data() + kAccelMatrix) = x.accel_matrix_error - y.accel_matrix_error;
  Eigen::Map<Eigen::Matrix3d>(dx.data() + kGyroMatrix) = x.gyro_matrix_error - y.gyro_matrix_error;
  dx[kGravity] = x.gravity_mps2 - y.gravity_mps2;
  return dx;
}

}  // namespace imutrace::nav
