#pragma once
/// \file conventions.hpp
/// The conventions of imutrace, stated once. Every other file relies on them and
/// tests/core/test_conventions.cpp pins each statement.
///
/// Units
///   SI inside: metres, seconds, m/s², rad/s, tesla, pascal, kelvin. Conversion from file units
///   (g, deg/s, µT, ...) happens at import, in units.hpp, and nowhere else. Names carry their unit
///   where it is not obvious: `accel_mps2`, `gyro_radps`, `mag_T`, `rate_hz`, `time_s`.
///
/// Frames
///   global: right-handed, Z up (gravity is (0, 0, -g) in it); the origin is the IMU's rest
///           position before the motion. The path's direction is data (the trial file), never a
///           constant: the thesis puts its pipe along Y and its rail along X.
///   imu:    the sensor's own axes, as printed on the board.
///
/// Rotations
///   Hamilton quaternions, scalar first when written out (w, x, y, z). Names put the target frame
///   first: `q_global_imu` maps IMU vectors into the global frame, v_global = q_global_imu * v_imu,
///   so chains read q_a_c = q_a_b * q_b_c. Kinematics: q̇_global_imu = ½ q_global_imu ⊗ (0, ω_imu).
///   Trap: Eigen::Quaterniond(w, x, y, z) takes w first, but coeffs() stores (x, y, z, w).
///
/// Time
///   Times are seconds since the trial origin: the epoch of the first accelerometer row (a fusion
///   recording's corrected acceleration stands in for it; if a trial has neither, the earliest
///   first row of any stream). Raw epochs are kept as read, in seconds of their own time base
///   (Unix time for MetaBase).

#include <Eigen/Geometry>

namespace imutrace {

/// Standard gravity, used only to convert readings in g; the local gravity of a trial is estimated.
inline constexpr double kStandardGravity_mps2 = 9.80665;
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegree_rad = kPi / 180;  ///< one degree, in radians

/// A rotation from `From` to `To` frame: the type name says which way it maps.
using Quaternion = Eigen::Quaterniond;

/// Builds a Hamilton quaternion from its components, scalar first.
inline Quaternion quaternionFromWxyz(double w, double x, double y, double z) {
  return {w, x, y, z};
}

/// Components scalar first (w, x, y, z): the order used in every file imutrace writes.
inline Eigen::Vector4d toWxyz(const Quaternion& q) {
  return {q.w(), q.x(), q.y(), q.z()};
}

/// Gravity in the global frame for a local gravity magnitude g (Z up, so it points down).
inline Eigen::Vector3d gravity_global_mps2(double g_mps2) {
  return {0.0, 0.0, -g_mps2};
}

}  // namespace imutrace
