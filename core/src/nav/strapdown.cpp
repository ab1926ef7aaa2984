#include "imutrace/nav/strapdown.hpp"

#include <algorithm>
#include <cmath>

namespace imutrace::nav {

Expected<std::vector<InertialSample>> inertialSamples(const Trial& trial) {
  const SensorStream* accel = trial.specificForce();
  const SensorStream* gyro = trial.angularRate();
  if (accel == nullptr || gyro == nullptr || accel->size() < 2 || gyro->size() < 2) {
    return Diagnostic{trial.name, 0,
                      "processing needs an accelerometer and a gyroscope (or a fusion recording's corrected "
                      "acceleration and angular velocity) with two samples or more"};
  }
  std::vector<InertialSample> out(accel->size());
  std::size_t j = 0;
  for (std::size_t i = 0; i < accel->size(); ++i) {
    const double t = accel->time_s[i];
    while (j + 2 < gyro->size() && gyro->time_s[j + 1] < t) ++j;
    const double t0 = gyro->time_s[j], t1 = gyro->time_s[j + 1];
    const double u = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);  // held at the ends, not extrapolated
    out[i].time_s = t;
    out[i].specific_force_imu_mps2 = accel->vector3(i);
    out[i].rate_imu_radps = (1 - u) * gyro->vector3(j) + u * gyro->vector3(j + 1);
  }
  return out;
}

Quaternion rotationFromVector(const Eigen::Vector3d& v) {
  const double angle_sq = v.squaredNorm();
  if (angle_sq < 0.05 * 0.05) {
    // Below 0.05 rad (most sample intervals, every correction) the series of cos(θ/2) and
    // sin(θ/2)/θ to x⁶, x = θ/2, are exact to 1e-17 and cost no sine.
    const double x2 = 0.25 * angle_sq;
    const double c = 1 - x2 / 2 * (1 - x2 / 12 * (1 - x2 / 30));
    const double s_over_angle = 0.5 * (1 - x2 / 6 * (1 - x2 / 20 * (1 - x2 / 42)));
    return {c, s_over_angle * v.x(), s_over_angle * v.y(), s_over_angle * v.z()};
  }
  const double angle = std::sqrt(angle_sq);
  const Eigen::Vector3d axis = v / angle;
  const double s = std::sin(0.5 * angle);
  return {std::cos(0.5 * angle), s * axis.x(), s * axis.y(), s * axis.z()};
}

IntervalMotion intervalMotion(const InertialSample& a, const InertialSample& b, const Eigen::Vector3d& accel_bias,
                              const Eigen::Vector3d& gyro_bias, const Eigen::Matrix3d& gyro_matrix_error,
                              const Eigen::Matrix3d& accel_matrix_error) {
  IntervalMotion m;
  const double h = b.time_s - a.time_s;
  m.h_s = h;
  const Eigen::Matrix3d gyro_matrix = Eigen::Matrix3d::Identity() + gyro_matrix_error;
  const Eigen::Matrix3d accel_matrix = Eigen::Matrix3d::Identity() + accel_matrix_error;
  m.rate_start_imu_radps = a.rate_imu_radps - gyro_bias, m.rate_end_imu_radps = b.rate_imu_radps - gyro_bias;
  m.force_start_imu_mps2 = a.specific_force_imu_mps2 - accel_bias;
  m.force_end_imu_mps2 = b.specific_force_imu_mps2 - accel_bias;
  const Eigen::Vector3d w0 = gyro_matrix * m.rate_start_imu_radps, w1 = gyro_matrix * m.rate_end_imu_radps;
  const Eigen::Vector3d f0 = accel_matrix * m.force_start_imu_mps2, f1 = accel_matrix * m.force_end_imu_mps2;
  const Eigen::Vector3d w_mid = 0.5 * (w0 + w1);
  // Rotation vectors of [0, h/2] and [0, h] for a rate linear in time, each with its coning term.
  const Eigen::Vector3d half = 0.125 * h * (3 * w0 + w1) + (h * h / 48) * w0.cross(w_mid);
  const Eigen::Vector3d full = h * w_mid + (h * h / 12) * w0.cross(w1);
  m.mean_rate_imu_radps = w_mid;
  m.q_start_mid = rotationFromVector(half);
  m.q_start_end = rotationFromVector(full);
  m.mean_force_imu_mps2 = 0.5 * (f0 + f1);
  const Eigen::Vector3d f_mid_start = m.q_start_mid * m.mean_force_imu_mps2;
  // Simpson's rule for ∫ f and for ∫ (h - t) f, in the body frame at the start.
  m.delta_v_start_mps = (h / 6) * (f0 + 4 * f_mid_start + m.q_start_end * f1);
  m.delta_p_start_m = (h * h / 6) * (f0 + 2 * f_mid_start);
  return m;
}

NavState propagate(const NavState& s, const IntervalMotion& m, const Eigen::Vector3d& g) {
  NavState out;
  const double h = m.h_s;
  out.q_global_imu = (s.q_global_imu * m.q_start_end).normalized();
  out.v_global_mps = s.v_global_mps + s.q_global_imu * m.delta_v_start_mps + g * h;
  out.p_global_m = s.p_global_m + s.v_global_mps * h + s.q_global_imu * m.delta_p_start_m + 0.5 * h * h * g;
  return out;
}

}  // namespace imutrace::nav
