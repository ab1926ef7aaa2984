#include "imutrace/nav/error_state.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace imutrace::nav {

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

Transition::Transition(const Quaternion& q, const IntervalMotion& m) : h_(m.h_s) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Matrix3d R_mean = R * m.q_start_mid.toRotationMatrix();
  pos_att_ = -R * skew(m.delta_p_start_m);
  // The bias's blocks are Simpson's weights of the interval's turning, as in the integration.
  const Eigen::Matrix3d R_end = m.q_start_end.toRotationMatrix();
  pos_ba_ = -(h_ * h_ / 6) * (R + 2 * R_mean);
  vel_att_ = -R * skew(m.delta_v_start_mps);
  vel_ba_ = -(h_ / 6) * (R + 4 * R_mean + R * R_end);
  // A rate error turns the specific force within the interval: (h²/2) R[f̄]× per rad/s.
  vel_bg_ = (0.5 * h_ * h_) * R * skew(m.mean_force_imu_mps2);
  vel_scale_ = -vel_bg_ * m.mean_rate_imu_radps.asDiagonal();
  att_att_ = R_end.transpose();
  att_scale_ = h_ * m.mean_rate_imu_radps;
}

void Transition::propagateCovariance(ErrorCovariance& P, const ProcessNoise& n) const {
  // Rows: M = Φ P.
  ErrorCovariance M = P;
  M.middleRows<3>(kPos) +=
      h_ * P.middleRows<3>(kVel) + pos_att_ * P.middleRows<3>(kAtt) + pos_ba_ * P.middleRows<3>(kAccelBias);
  M.middleRows<3>(kVel) += vel_att_ * P.middleRows<3>(kAtt) + vel_ba_ * P.middleRows<3>(kAccelBias) +
                           vel_bg_ * P.middleRows<3>(kGyroBias) + vel_scale_ * P.middleRows<3>(kGyroScale);
  M.middleRows<3>(kAtt) = att_att_ * P.middleRows<3>(kAtt) - h_ * P.middleRows<3>(kGyroBias) +
                          att_scale_.asDiagonal() * P.middleRows<3>(kGyroScale);
  // Columns: P = M Φᵀ.
  P = M;
  P.middleCols<3>(kPos) += h_ * M.middleCols<3>(kVel) + M.middleCols<3>(kAtt) * pos_att_.transpose() +
                           M.middleCols<3>(kAccelBias) * pos_ba_.transpose();
    P.middleCols<3>(kVel) += M.middleCols<3>(kAtt) * vel_att_.transpose() +
                           M.middleCols<3>(kAccelBias) * vel_ba_.transpose() +
                           M.middleCols<3>(kGyroBias) * vel_bg_.transpose() +
                           M.middleCols<3>(kGyroScale) * vel_scale_.transpose();
  P.middleCols<3>(kAtt) = M.middleCols<3>(kAtt) * att_att_.transpose() - h_ * M.middleCols<3>(kGyroBias) +
                          M.middleCols<3>(kGyroScale) * att_scale_.asDiagonal();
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
  M.middleRows<3>(kAtt) = pos_att_.transpose() * L.middleRows<3>(kPos) + vel_att_.transpose() * L.middleRows<3>(kVel) +
                          att_att_.transpose() * L.middleRows<3>(kAtt);
  M.middleRows<3>(kAccelBias) +=
      pos_ba_.transpose() * L.middleRows<3>(kPos) + vel_ba_.transpose() * L.middleRows<3>(kVel);
  M.middleRows<3>(kGyroBias) += vel_bg_.transpose() * L.middleRows<3>(kVel) - h_ * L.middleRows<3>(kAtt);
  M.middleRows<3>(kGyroScale) +=
      vel_scale_.transpose() * L.middleRows<3>(kVel) + att_scale_.asDiagonal() * L.middleRows<3>(kAtt);
  // Columns: Λ = M Φ.
  L = M;
  L.middleCols<3>(kVel) += h_ * M.middleCols<3>(kPos);
  L.middleCols<3>(kAtt) =
      M.middleCols<3>(kPos) * pos_att_ + M.middleCols<3>(kVel) * vel_att_ + M.middleCols<3>(kAtt) * att_att_;
  L.middleCols<3>(kAccelBias) += M.middleCols<3>(kPos) * pos_ba_ + M.middleCols<3>(kVel) * vel_ba_;
  L.middleCols<3>(kGyroBias) += M.middleCols<3>(kVel) * vel_bg_ - h_ * M.middleCols<3>(kAtt);
  L.middleCols<3>(kGyroScale) += M.middleCols<3>(kVel) * vel_scale_ + M.middleCols<3>(kAtt) * att_scale_.asDiagonal();
  L = 0.5 * (L + L.transpose()).eval();
}

ErrorVector Transition::transposeTimes(const ErrorVector& l) const {
  ErrorVector out = l;
  out.segment<3>(kVel) += h_ * l.segment<3>(kPos);
  out.segment<3>(kAtt) = pos_att_.transpose() * l.segment<3>(kPos) + vel_att_.transpose() * l.segment<3>(kVel) +
                         att_att_.transpose() * l.segment<3>(kAtt);
  out.segment<3>(kAccelBias) += pos_ba_.transpose() * l.segment<3>(kPos) + vel_ba_.transpose() * l.segment<3>(kVel);
  out.segment<3>(kGyroBias) += vel_bg_.transpose() * l.segment<3>(kVel) - h_ * l.segment<3>(kAtt);
  out.segment<3>(kGyroScale) +=
      vel_scale_.transpose() * l.segment<3>(kVel) + att_scale_.cwiseProduct(l.segment<3>(kAtt));
  return out;
}

ErrorCovariance Transition::dense() const {
  ErrorCovariance F = ErrorCovariance::Identity();
  F.block<3, 3>(kPos, kVel) = h_ * Eigen::Matrix3d::Identity();
  F.block<3, 3>(kPos, kAtt) = pos_att_;
  F.block<3, 3>(kPos, kAccelBias) = pos_ba_;
  F.block<3, 3>(kVel, kAtt) = vel_att_;
  F.block<3, 3>(kVel, kAccelBias) = vel_ba_;
  F.block<3, 3>(kVel, kGyroBias) = vel_bg_;
  F.block<3, 3>(kVel, kGyroScale) = vel_scale_;
  F.block<3, 3>(kAtt, kAtt) = att_att_;
  F.block<3, 3>(kAtt, kGyroBias) = -h_ * Eigen::Matrix3d::Identity();
  F.block<3, 3>(kAtt, kGyroScale) = att_scale_.asDiagonal();
  return F;
}

FilterState inject(const FilterState& x, const ErrorVector& dx) {
  FilterState out = x;
  out.nav.p_global_m += dx.segment<3>(kPos);
  out.nav.v_global_mps += dx.segment<3>(kVel);
  out.nav.q_global_imu = (x.nav.q_global_imu * rotationFromVector(dx.segment<3>(kAtt))).normalized();
  out.accel_bias_mps2 += dx.segment<3>(kAccelBias);
  out.gyro_bias_radps += dx.segment<3>(kGyroBias);
  out.gyro_scale += dx.segment<3>(kGyroScale);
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
  dx.segment<3>(kGyroScale) = x.gyro_scale - y.gyro_scale;
  return dx;
}

}  // namespace imutrace::nav
