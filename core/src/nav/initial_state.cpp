#include "imutrace/nav/initial_state.hpp"

#include "imutrace/nav/baseline.hpp"

namespace imutrace::nav {

namespace {

constexpr int kUnknowns = 31;
using Unknowns = Eigen::Matrix<double, kUnknowns, 1>;
using UnknownsMap = Eigen::Matrix<double, kErrorStates, kUnknowns>;
enum : int { zPos = 0, zVel = 3, zBias = 6, zYaw = 9, zGyroBias = 10, zAccelMatrix = 13, zGyroMatrix = 22 };

/// The error state as T z of the independent unknowns z = (δp, δv, δb_a, δψ, δb_g, δS_a, δS_g)
/// for a start levelled on the specific force f at rest, whose matrix error acts on `unscaled`
/// (the reading less the bias: δS_a (f̃ − b̂)), and whose readings were turned into the first
/// sample's frame over a mean `turned_for_s` (then δθ⊥ = turned_for_s · δb_g⊥).
UnknownsMap errorsOfUnknowns(const Eigen::Vector3d& f, const Eigen::Vector3d& unscaled, double turned_for_s) {
  UnknownsMap T = UnknownsMap::Zero();
  const Eigen::Vector3d u = f.normalized();
  T.block<3, 3>(kPos, zPos).setIdentity();
  T.block<3, 3>(kVel, zVel).setIdentity();
  T.block<3, 3>(kAccelBias, zBias).setIdentity();
  const Eigen::Matrix3d tilt_per_bias = skew(f) / f.squaredNorm();
  T.block<3, 3>(kAtt, zBias) = tilt_per_bias;
  T.block<1, 3>(kGravity, zBias) = -u.transpose();
  T.block<3, 1>(kAtt, zYaw) = u;
  T.block<3, 3>(kGyroBias, zGyroBias).setIdentity();
  T.block<3, 3>(kAtt, zGyroBias) = turned_for_s * (Eigen::Matrix3d::Identity() - u * u.transpose());
  T.block<9, 9>(kAccelMatrix, zAccelMatrix).setIdentity();
  T.block<9, 9>(kGyroMatrix, zGyroMatrix).setIdentity();
  // Column j of δS_a adds −unscaled_j times itself to the bias seen at rest.
  for (int j = 0; j < 3; ++j) {
    T.block<3, 3>(kAtt, zAccelMatrix + 3 * j) = -unscaled[j] * tilt_per_bias;
    T.block<1, 3>(kGravity, zAccelMatrix + 3 * j) = unscaled[j] * u.transpose();
  }
  return T;
}

}  // namespace

InitialState initialState(const Eigen::Vector3d& f, const Eigen::Vector3d& mean_rate, double yaw_rad,
                          const InitialUncertainty& sigma, const std::optional<KnownGravity>& gravity,
                          const SensorErrorEstimate& linearised_at) {
  Unknowns variance;
  variance << Eigen::Vector3d::Constant(sigma.position_m * sigma.position_m),
      Eigen::Vector3d::Constant(sigma.velocity_mps * sigma.velocity_mps),
      Eigen::Vector3d::Constant(sigma.accel_bias_mps2 * sigma.accel_bias_mps2), sigma.yaw_rad * sigma.yaw_rad,
      Eigen::Vector3d::Constant(sigma.gyro_bias_radps * sigma.gyro_bias_radps),
      Eigen::Matrix<double, 9, 1>::Constant(sigma.accel_matrix * sigma.accel_matrix),
      Eigen::Matrix<double, 9, 1>::Constant(sigma.gyro_matrix * sigma.gyro_matrix);
  Eigen::Matrix<double, kUnknowns, kUnknowns> D = variance.asDiagonal();
  Eigen::Vector3d bias = linearised_at.accel_bias_mps2;
  Eigen::Matrix3d matrix_error = linearised_at.accel_matrix_error;
  const Eigen::Vector3d linearised_force = (Eigen::Matrix3d::Identity() + matrix_error) * (f - bias);
  // The local gravity's magnitude tells the bias along it: z given |f̄| + δg = g (unless
  // nothing is uncertain).
  const Eigen::Matrix<double, 1, kUnknowns> h =
      errorsOfUnknowns(linearised_force, f - bias, sigma.rest_turned_for_s).row(kGravity);
  const double innovation_variance =
      gravity ? (h * D * h.transpose())(0, 0) + gravity->sigma_mps2 * gravity->sigma_mps2 : 0.0;
  if (innovation_variance > 0) {
    const Unknowns gain = D * h.transpose() / innovation_variance;
    const Unknowns z = gain * (gravity->mps2 - linearised_force.norm());
    D -= gain * h * D;
    D = 0.5 * (D + D.transpose()).eval();
    bias += z.segment<3>(zBias);
    matrix_error += Eigen::Map<const Eigen::Matrix3d>(z.data() + zAccelMatrix);
  }
  // The force at rest as the sensor's errors so far estimated correct it: the start levels it
  // and the covariance is linearised at it, as the motion's transitions will be. Linearised at
  // the raw reading instead, an uncalibrated bias of 0.5 m/s² along gravity (5 %) left 5 % of
  // the bias across gravity unexplained at the motion's start, and the first magnet pass took
  // that for a measurement of it (σ 0.35 → 0.15 m/s²; the pitch then 10 σ off).
  const Eigen::Vector3d force = (Eigen::Matrix3d::Identity() + matrix_error) * (f - bias);
  InitialState out;
  FilterState& x = out.state;
  x.nav.q_global_imu = levelAttitude(force, yaw_rad);
  x.gyro_bias_radps = mean_rate;
  x.accel_bias_mps2 = bias;
  x.accel_matrix_error = matrix_error;
  x.gyro_matrix_error = linearised_at.gyro_matrix_error;
  x.gravity_mps2 = force.norm();
  const UnknownsMap T = errorsOfUnknowns(force, f - bias, sigma.rest_turned_for_s);
  out.covariance = T * D * T.transpose();
  return out;
}

}  // namespace imutrace::nav
