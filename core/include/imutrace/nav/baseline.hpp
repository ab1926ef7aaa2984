#pragma once
/// \file baseline.hpp
/// The thesis's base algorithm (ch. 4), done right: level the IMU from the mean specific force of
/// the prior static phase (roll = atan2(f_y, f_z), pitch = atan2(−f_x, √(f_y² + f_z²))), take the
/// gyroscope's bias as its mean rate there, integrate attitude, velocity and position with the
/// strapdown of strapdown.hpp on the corrected sample times from the start of the motion, and
/// turn the heading so that the first part of the motion runs along the path (thesis ch. 5 uses
/// the first second). No filter.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "imutrace/nav/strapdown.hpp"

namespace imutrace::nav {

/// A trajectory at the accelerometer's samples.
struct Trajectory {
  std::vector<double> time_s;
  std::vector<NavState> states;
  std::vector<Eigen::Vector3d> accel_global_mps2;   ///< kinematic acceleration, gravity removed
  std::vector<Eigen::Vector3d> sigma_position_m;    ///< per axis; empty when there is no uncertainty
  std::vector<Eigen::Vector3d> sigma_velocity_mps;  ///< per axis; empty when there is no uncertainty
  /// About the global x, y and z axes (two tilts and the heading); empty when there is no
  /// uncertainty.
  std::vector<Eigen::Vector3d> sigma_attitude_rad;

  [[nodiscard]] std::size_t size() const { return time_s.size(); }
  /// The time of the first sample with a value that is not a finite number, if any.
  [[nodiscard]] std::optional<double> firstNonFinite() const;
};

/// The attitude that levels a mean specific force, with the given heading (rotation about Z).
[[nodiscard]] Quaternion levelAttitude(const Eigen::Vector3d& mean_specific_force_imu, double yaw_rad);

/// Strapdown integration from rest at the origin, starting at sample `motion_start` (before it
/// the IMU is held at rest in the initial attitude: integrating the prior static phase would only
/// add the gyroscope's angle random walk, tilting gravity into the horizontal).
[[nodiscard]] Trajectory integrateBaseline(const std::vector<InertialSample>& samples, std::size_t motion_start,
                                           const Quaternion& q_initial, const Eigen::Vector3d& gyro_bias_radps,
                                           double gravity_mps2);

/// The heading correction (about Z) that turns the horizontal part of a displacement onto the
/// horizontal part of `direction_global`; none when either is too short to give a heading
/// (under 1 mm, or a vertical path).
[[nodiscard]] std::optional<double> headingCorrection(const Eigen::Vector3d& displacement_global_m,
                                                      const Eigen::Vector3d& direction_global);

/// The attitude of a trajectory at any time, between its samples by spherical interpolation.
[[nodiscard]] Quaternion attitudeAt(const Trajectory& trajectory, double time_s);

/// Turns a trajectory about the global Z axis through the origin.
void turnHeading(Trajectory& trajectory, double yaw_rad);

}  // namespace imutrace::nav
