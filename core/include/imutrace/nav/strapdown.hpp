#pragma once
/// \file strapdown.hpp
/// Strapdown inertial navigation between two accelerometer samples (global frame Z up, see
/// conventions.hpp).
///
/// Each sample is the mean of its signal over its own interval, centred on its time. Between
/// samples k and k+1 the rate and the specific force are taken as linear through the two samples,
/// so the interval's mean rate is (ω_k + ω_k+1)/2, and the rotation vector of the interval gets
/// the coning term h²/12 · ω_k × ω_k+1 (exact for a linear rate, to second order). Velocity and
/// position use Simpson's rule over the interval with the attitude at its middle and end, which
/// takes care of sculling and of the rotation of the specific force within the interval.

#include <Eigen/Core>
#include <vector>

#include "imutrace/conventions.hpp"
#include "imutrace/diagnostic.hpp"
#include "imutrace/trial.hpp"

namespace imutrace::nav {

/// One accelerometer sample with the gyroscope at the same instant (same clock, see sensor.hpp).
struct InertialSample {
  double time_s = 0;
  Eigen::Vector3d specific_force_imu_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_imu_radps = Eigen::Vector3d::Zero();
};

/// The accelerometer samples of `trial` with the gyroscope interpolated linearly to their times.
/// Fails without both sensors.
[[nodiscard]] Expected<std::vector<InertialSample>> inertialSamples(const Trial& trial);

struct NavState {
  Quaternion q_global_imu = Quaternion::Identity();
  Eigen::Vector3d p_global_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_global_mps = Eigen::Vector3d::Zero();

  [[nodiscard]] bool allFinite() const {
    return q_global_imu.coeffs().allFinite() && p_global_m.allFinite() && v_global_mps.allFinite();
  }
};

/// The rotation of a rotation vector (axis × angle, radians) as a unit quaternion.
[[nodiscard]] Quaternion rotationFromVector(const Eigen::Vector3d& rotation_vector_rad);

/// What one interval's integration computed, also what the error-state transition needs.
struct IntervalMotion {
  double h_s = 0;                                                 ///< interval length
  Quaternion q_start_mid = Quaternion::Identity();                ///< body at mid-interval vs at start
  Quaternion q_start_end = Quaternion::Identity();                ///< body at end vs at start
  Eigen::Vector3d mean_force_imu_mps2 = Eigen::Vector3d::Zero();  ///< bias-corrected, at mid-interval
  Eigen::Vector3d mean_rate_imu_radps = Eigen::Vector3d::Zero();  ///< bias-corrected, over the interval
  // The readings at the interval's two ends less the biases, before the matrix errors' correction:
  // what those errors multiply (their transition weighs them).
  Eigen::Vector3d force_start_imu_mps2 = Eigen::Vector3d::Zero(), force_end_imu_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_start_imu_radps = Eigen::Vector3d::Zero(), rate_end_imu_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d delta_v_start_mps = Eigen::Vector3d::Zero();  ///< ∫ f dt in the start body frame
  Eigen::Vector3d delta_p_start_m = Eigen::Vector3d::Zero();    ///< ∫∫ f dt² in the start body frame
};

/// The interval between two samples, each corrected for the sensors' biases and matrix errors
/// (scale and misalignment): rate = (I + S_g)(measured − b_g), force = (I + S_a)(measured − b_a).
[[nodiscard]] IntervalMotion intervalMotion(const InertialSample& a, const InertialSample& b,
                                            const Eigen::Vector3d& accel_bias_mps2,
                                            const Eigen::Vector3d& gyro_bias_radps,
                                            const Eigen::Matrix3d& gyro_matrix_error = Eigen::Matrix3d::Zero(),
                                            const Eigen::Matrix3d& accel_matrix_error = Eigen::Matrix3d::Zero());

/// The state at the end of the interval from the state at its start.
[[nodiscard]] NavState propagate(const NavState& start, const IntervalMotion& interval,
                                 const Eigen::Vector3d& gravity_global_mps2);

}  // namespace imutrace::nav
