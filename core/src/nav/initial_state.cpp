#include "imutrace/nav/initial_state.hpp"

#include "imutrace/nav/baseline.hpp"

namespace imutrace::nav {

InitialState initialState(const Eigen::Vector3d& f, const Eigen::Vector3d& mean_rate, double yaw_rad,
                          const InitialUncertainty& sigma) {
  InitialState out;
  FilterState& x = out.state;
  x.nav.q_global_imu = levelAttitude(f, yaw_rad);
  x.gyro_bias_radps = mean_rate;
  x.gravity_mps2 = f.norm();
  // The error state as T z of independent unknowns z = (δp, δv, b, δψ, δb_g, δs_g), so P = T D Tᵀ.
  constexpr int kUnknowns = 16;
  enum : int { zPos = 0, zVel = 3, zBias = 6, zYaw = 9, zGyroBias = 10, zGyroScale = 13 };
  Eigen::Matrix<double, kErrorStates, kUnknowns> T = Eigen::Matrix<double, kErrorStates, kUnknowns>::Zero();
  Eigen::Matrix<double, kUnknowns, 1> variance;
  const Eigen::Vector3d u = f.normalized();
  T.block<3, 3>(kPos, zPos).setIdentity();
  T.block<3, 3>(kVel, zVel).setIdentity();
  T.block<3, 3>(kAccelBias, zBias).setIdentity();
  T.block<3, 3>(kAtt, zBias) = skew(f) / f.squaredNorm();
  T.block<1, 3>(kGravity, zBias) = -u.transpose();
  T.block<3, 1>(kAtt, zYaw) = u;
  T.block<3, 3>(kGyroBias, zGyroBias).setIdentity();
  T.block<3, 3>(kGyroScale, zGyroScale).setIdentity();
  variance << Eigen::Vector3d::Constant(sigma.position_m * sigma.position_m),
      Eigen::Vector3d::Constant(sigma.velocity_mps * sigma.velocity_mps),
      Eigen::Vector3d::Constant(sigma.accel_bias_mps2 * sigma.accel_bias_mps2), sigma.yaw_rad * sigma.yaw_rad,
      Eigen::Vector3d::Constant(sigma.gyro_bias_radps * sigma.gyro_bias_radps),
      Eigen::Vector3d::Constant(sigma.gyro_scale * sigma.gyro_scale);
  out.covariance = T * variance.asDiagonal() * T.transpose();
  return out;
}

}  // namespace imutrace::nav
