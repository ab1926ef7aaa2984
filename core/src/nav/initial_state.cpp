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
  // The error state as T z of independent unknowns z = (δp, δv, δb_a, δψ, δb_g, δS_a, δS_g), so
  // P = T D Tᵀ.
  constexpr int kUnknowns = 31;
  enum : int { zPos = 0, zVel = 3, zBias = 6, zYaw = 9, zGyroBias = 10, zAccelMatrix = 13, zGyroMatrix = 22 };
  Eigen::Matrix<double, kErrorStates, kUnknowns> T = Eigen::Matrix<double, kErrorStates, kUnknowns>::Zero();
  Eigen::Matrix<double, kUnknowns, 1> variance;
  const Eigen::Vector3d u = f.normalized();
  T.block<3, 3>(kPos, zPos).setIdentity();
  T.block<3, 3>(kVel, zVel).setIdentity();
  T.block<3, 3>(kAccelBias, zBias).setIdentity();
  const Eigen::Matrix3d tilt_per_bias = skew(f) / f.squaredNorm();
  T.block<3, 3>(kAtt, zBias) = tilt_per_bias;
  T.block<1, 3>(kGravity, zBias) = -u.transpose();
  T.block<3, 1>(kAtt, zYaw) = u;
  T.block<3, 3>(kGyroBias, zGyroBias).setIdentity();
  T.block<9, 9>(kAccelMatrix, zAccelMatrix).setIdentity();
  T.block<9, 9>(kGyroMatrix, zGyroMatrix).setIdentity();
  // Column j of δS_a adds −f̄_j times itself to the bias seen at rest.
  for (int j = 0; j < 3; ++j) {
    T.block<3, 3>(kAtt, zAccelMatrix + 3 * j) = -f[j] * tilt_per_bias;
    T.block<1, 3>(kGravity, zAccelMatrix + 3 * j) = f[j] * u.transpose();
  }
  variance << Eigen::Vector3d::Constant(sigma.position_m * sigma.position_m),
      Eigen::Vector3d::Constant(sigma.velocity_mps * sigma.velocity_mps),
      Eigen::Vector3d::Constant(sigma.accel_bias_mps2 * sigma.accel_bias_mps2), sigma.yaw_rad * sigma.yaw_rad,
      Eigen::Vector3d::Constant(sigma.gyro_bias_radps * sigma.gyro_bias_radps),
      Eigen::Matrix<double, 9, 1>::Constant(sigma.accel_matrix * sigma.accel_matrix),
      Eigen::Matrix<double, 9, 1>::Constant(sigma.gyro_matrix * sigma.gyro_matrix);
  out.covariance = T * variance.asDiagonal() * T.transpose();
  return out;
}

}  // namespace imutrace::nav
