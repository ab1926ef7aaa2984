#include "imutrace/nav/baseline.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace imutrace::nav {

std::optional<double> Trajectory::firstNonFinite() const {
  for (std::size_t k = 0; k < size(); ++k) {
    bool finite = states[k].allFinite() && accel_global_mps2[k].allFinite();
    if (!sigma_position_m.empty()) finite = finite && sigma_position_m[k].allFinite();
    if (!sigma_velocity_mps.empty()) finite = finite && sigma_velocity_mps[k].allFinite();
    if (!sigma_attitude_rad.empty()) finite = finite && sigma_attitude_rad[k].allFinite();
    if (!finite) return time_s[k];
  }
  return std::nullopt;
}

Quaternion levelAttitude(const Eigen::Vector3d& f, double yaw) {
  const double roll = std::atan2(f.y(), f.z());
  const double pitch = std::atan2(-f.x(), std::hypot(f.y(), f.z()));
  return Quaternion(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

Trajectory integrateBaseline(const std::vector<InertialSample>& samples, std::size_t motion_start,
                             const Quaternion& q_initial, const Eigen::Vector3d& gyro_bias, double gravity_mps2) {
  Trajectory t;
  const std::size_t n = samples.size();
  t.time_s.resize(n);
  t.states.resize(n);
  t.accel_global_mps2.resize(n);
  const Eigen::Vector3d g = gravity_global_mps2(gravity_mps2);
  NavState s;
  s.q_global_imu = q_initial;
  for (std::size_t k = 0; k < n; ++k) {
    t.time_s[k] = samples[k].time_s;
    t.states[k] = s;
    t.accel_global_mps2[k] = s.q_global_imu * samples[k].specific_force_imu_mps2 + g;
    if (k + 1 < n && k >= motion_start) {
      s = propagate(s, intervalMotion(samples[k], samples[k + 1], Eigen::Vector3d::Zero(), gyro_bias), g);
    }
  }
  return t;
}

std::optional<double> headingCorrection(const Eigen::Vector3d& moved, const Eigen::Vector3d& d) {
  const Eigen::Vector2d moved_h = moved.head<2>(), path_h = d.head<2>();
  if (moved_h.norm() < 1e-3 || path_h.norm() < 0.1 * d.norm()) return std::nullopt;
  return std::remainder(std::atan2(path_h.y(), path_h.x()) - std::atan2(moved_h.y(), moved_h.x()), 2 * kPi);
}

void turnHeading(Trajectory& t, double yaw) {
  const Quaternion turn(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  for (std::size_t k = 0; k < t.size(); ++k) {
    NavState& s = t.states[k];
    s.q_global_imu = turn * s.q_global_imu;
    s.p_global_m = turn * s.p_global_m;
    s.v_global_mps = turn * s.v_global_mps;
    t.accel_global_mps2[k] = turn * t.accel_global_mps2[k];
  }
}

Quaternion attitudeAt(const Trajectory& t, double time_s) {
  const auto it = std::upper_bound(t.time_s.begin(), t.time_s.end(), time_s);
  if (it == t.time_s.begin()) return t.states.front().q_global_imu;
  if (it == t.time_s.end()) return t.states.back().q_global_imu;
  const auto k = static_cast<std::size_t>(it - t.time_s.begin());
  const double u = (time_s - t.time_s[k - 1]) / (t.time_s[k] - t.time_s[k - 1]);
  return t.states[k - 1].q_global_imu.slerp(u, t.states[k].q_global_imu);
}

}  // namespace imutrace::nav
