#pragma once
/// \file initial_state.hpp
/// The filter's state and covariance at the first sample, from the mean specific force f̄ and
/// rate ω̄ of the prior static phase.
///
/// The attitude is levelled on f̄ and the gravity's magnitude set to |f̄|, so the state explains
/// the rest exactly whatever the accelerometer's bias b: with q = q̂ ⊗ Exp(δθ) and the truth at
/// rest R (f̄ − b) = g e_z, to first order
///   δθ = [f̄]× b / |f̄|² + û δψ,   δg = −ûᵀ b,   û = f̄ / |f̄|,
/// where b = δb_a − δS_a f̄ is what the accelerometer's bias and matrix error add to f̄ at rest,
/// i.e. a bias across gravity is a tilt of the levelled attitude and a bias along it is a
/// difference in gravity, each known only with the other. The covariance carries exactly that
/// correlation (a bias σ of 0.3 m/s², an uncalibrated BMI160's, is then no acceleration error at
/// the start, only one that appears when the IMU turns); without it an independent tilt would
/// claim a horizontal acceleration error of √2 σ at rest, and a bias along gravity learnt at rest
/// would be taken as known.
///
/// When the local gravity is known (to the Earth's range), it tells the bias along it: the
/// unknowns are conditioned on |f̄| + δg = g first, and the start is then levelled on f̄ as their
/// estimate corrects it, and linearised there (where the motion's transitions will be).

#include <Eigen/Core>
#include <optional>

#include "imutrace/nav/error_state.hpp"

namespace imutrace::nav {

/// σ of what the prior static phase cannot tell.
struct InitialUncertainty {
  double position_m = 0;
  double velocity_mps = 0;
  double accel_bias_mps2 = 0;
  double gyro_bias_radps = 0;  ///< about the mean rate at rest
  double accel_matrix = 0;     ///< of each element of S_a (scale and misalignment)
  double gyro_matrix = 0;      ///< of each element of S_g
  double yaw_rad = 0;          ///< about gravity
  /// For a rest held by hand, levelled on its readings turned into its first sample's frame by the
  /// gyroscope less its bias (FirstFrameRest): the mean time from the first of the readings its
  /// direction is taken from, by which an error of that bias tilts the start. 0: a still rest.
  double rest_turned_for_s = 0;
};

/// The sensors' errors a start is linearised at: none on a first run. A later run starts near
/// where the previous run's smoothed estimate put them at the first sample, having learnt them
/// from the whole motion, with the same σ about that point (process.cpp, nextLinearisation).
struct SensorErrorEstimate {
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
  Eigen::Matrix3d accel_matrix_error = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d gyro_matrix_error = Eigen::Matrix3d::Zero();
};

/// What is known of the local gravity's magnitude (the Earth's range, or a value given).
struct KnownGravity {
  double mps2 = 0;
  double sigma_mps2 = 0;
};

struct InitialState {
  FilterState state;
  ErrorCovariance covariance = ErrorCovariance::Zero();
};

[[nodiscard]] InitialState initialState(const Eigen::Vector3d& mean_force_imu_mps2,
                                        const Eigen::Vector3d& mean_rate_imu_radps, double yaw_rad,
                                        const InitialUncertainty& sigma,
                                        const std::optional<KnownGravity>& gravity = std::nullopt,
                                        const SensorErrorEstimate& linearised_at = {});

}  // namespace imutrace::nav
