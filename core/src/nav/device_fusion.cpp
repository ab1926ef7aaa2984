#include "imutrace/nav/device_fusion.hpp"

#include <algorithm>
#include <cmath>

#include "imutrace/conventions.hpp"

namespace imutrace::nav {
namespace {

/// A stream's value at time t, linear between samples (held at the ends).
Eigen::VectorXd valueAt(const SensorStream& s, double t, std::size_t& cursor) {
  const std::size_t n = s.size(), c = s.channels();
  while (cursor + 2 < n && s.time_s[cursor + 1] <= t) ++cursor;
  const std::size_t next = std::min(cursor + 1, n - 1);
  const double t0 = s.time_s[cursor], t1 = s.time_s[next];
  const double u = t1 > t0 ? std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) : 0.0;
  Eigen::VectorXd v(static_cast<Eigen::Index>(c));
  for (std::size_t k = 0; k < c; ++k)
    v[static_cast<Eigen::Index>(k)] = (1 - u) * s.value(cursor, k) + u * s.value(next, k);
  return v;
}

/// The board's attitude (its q_board_imu) at time t: its quaternions, spherically between samples.
Quaternion boardAttitude(const SensorStream& q, double t, std::size_t& cursor) {
  const std::size_t n = q.size();
  while (cursor + 2 < n && q.time_s[cursor + 1] <= t) ++cursor;
  const std::size_t next = std::min(cursor + 1, n - 1);
  const auto at = [&](std::size_t i) {
    return quaternionFromWxyz(q.value(i, 0), q.value(i, 1), q.value(i, 2), q.value(i, 3)).normalized();
  };
  const double t0 = q.time_s[cursor], t1 = q.time_s[next];
  const double u = t1 > t0 ? std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) : 0.0;
  return at(cursor).slerp(u, at(next));
}

double headingOf(const Quaternion& q_global_imu) {
  const Eigen::Matrix3d r = q_global_imu.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

double wrapped(double angle) {
  return std::remainder(angle, 2 * kPi);
}

}  // namespace

std::optional<DeviceFusion> deviceFusion(const Trial& trial, const Trajectory& reference, std::size_t motion_start,
                                         double comparison_window_s) {
  const SensorStream* quaternion = trial.find(SensorKind::OrientationQuaternion);
  if (quaternion == nullptr || quaternion->size() < 2 || reference.size() < 2) return std::nullopt;
  DeviceFusion out;
  const std::size_t n = reference.size();
  motion_start = std::min(motion_start, n - 1);

  // The board's reference frame turned onto the global one where the motion starts.
  std::size_t cursor = 0;
  const double t_align = reference.time_s[motion_start];
  out.q_global_board =
      (reference.states[motion_start].q_global_imu * boardAttitude(*quaternion, t_align, cursor).conjugate())
          .normalized();

  // Tilt and heading against the reference at each of its samples.
  cursor = 0;
  std::vector<Quaternion> q_global_imu(n);
  out.time_s = reference.time_s;
  out.tilt_difference_rad.resize(n);
  out.heading_difference_rad.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    q_global_imu[k] = out.q_global_board * boardAttitude(*quaternion, reference.time_s[k], cursor);
    const Quaternion& q_ref = reference.states[k].q_global_imu;
    const Eigen::Vector3d up_board = q_global_imu[k].conjugate() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d up_ref = q_ref.conjugate() * Eigen::Vector3d::UnitZ();
    out.tilt_difference_rad[k] = std::atan2(up_board.cross(up_ref).norm(), up_board.dot(up_ref));
    out.heading_difference_rad[k] = wrapped(headingOf(q_global_imu[k]) - headingOf(q_ref));
  }
  double mean = 0;
  std::size_t counted = 0;
  for (std::size_t k = motion_start; k < n && reference.time_s[k] <= t_align + comparison_window_s; ++k, ++counted)
    mean += out.heading_difference_rad[k];
  if (counted > 0) {
    mean /= static_cast<double>(counted);
    for (double& h : out.heading_difference_rad) h = wrapped(h - mean);
  }

  // The trajectory from the linear acceleration (or the corrected one less gravity).
  const SensorStream* linear = trial.find(SensorKind::LinearAcceleration);
  const SensorStream* corrected = trial.find(SensorKind::CorrectedAcceleration);
  const SensorStream* gravity = trial.find(SensorKind::Gravity);
  if (linear == nullptr && (corrected == nullptr || gravity == nullptr)) return out;
  Trajectory& t = out.trajectory;
  t.time_s = reference.time_s;
  t.states.resize(n);
  t.accel_global_mps2.assign(n, Eigen::Vector3d::Zero());
  std::size_t c_linear = 0, c_corrected = 0, c_gravity = 0;
  for (std::size_t k = 0; k < n; ++k) {
    t.states[k].q_global_imu = q_global_imu[k];
    if (k < motion_start) continue;  // at rest before the motion, as the other solutions
    const double time = reference.time_s[k];
    const Eigen::Vector3d a_imu =
        linear ? Eigen::Vector3d(valueAt(*linear, time, c_linear))
               : Eigen::Vector3d(valueAt(*corrected, time, c_corrected) - valueAt(*gravity, time, c_gravity));
    t.accel_global_mps2[k] = q_global_imu[k] * a_imu;
  }
  for (std::size_t k = motion_start + 1; k < n; ++k) {
    const double h = t.time_s[k] - t.time_s[k - 1];
    NavState& s = t.states[k];
    const NavState& before = t.states[k - 1];
    s.v_global_mps = before.v_global_mps + 0.5 * h * (t.accel_global_mps2[k - 1] + t.accel_global_mps2[k]);
    s.p_global_m = before.p_global_m + 0.5 * h * (before.v_global_mps + s.v_global_mps);
  }
  return out;
}

}  // namespace imutrace::nav
