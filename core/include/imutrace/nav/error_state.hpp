#pragma once
/// \file error_state.hpp
/// The 34-dimensional error state of the filter and its transition over one sample interval
/// (Solà, "Quaternion kinematics for the error-state Kalman filter", 2017, §5 and §7, with the
/// attitude error local: q = q̂ ⊗ Exp(δθ)).
///
/// Order: δp (global, m), δv (global, m/s), δθ (IMU frame, rad), δb_a (m/s²), δb_g (rad/s),
/// δS_a and δS_g (the accelerometer's and the gyroscope's matrix errors, scale on the diagonal
/// and misalignment off it, column by column: what a calibration leaves, or all of it without
/// one; a turning IMU makes them errors in proportion to the force and the angle), δg (the
/// local gravity's magnitude, m/s²: at rest the accelerometer reads gravity plus its bias along
/// it, and only a turn tells the two apart, so an uncalibrated bias is not taken for gravity).
/// The transition is that of the discrete propagation in strapdown.hpp, linearised:
///   δp' = δp + h δv − R[Δp]× δθ + R (I + 2 R_mid) h²/6 δf − (h³/6) R[f̄]× δω − (h²/2) e_z δg
///   δv' = δv − R[Δv]× δθ + R (I + 4 R_mid + R_end) h/6 δf − (h²/2) R[f̄]× δω − h e_z δg
///   δθ' = R_endᵀ δθ + h δω
/// with δf = −δb_a + δS_a f̃ and δω = −δb_g + δS_g ω̃ the force's and the rate's errors (f̃, ω̃
/// the readings less the biases, weighed over the interval as the step integrates them), R the
/// attitude at the interval's start, Δv, Δp the integrated specific force in that frame, R_mid,
/// R_end the body's turn to the middle and the end of the interval, f̄ and ω̄ its mean force and
/// rate. Its blocks are applied directly, never as a dense 34×34 product.

#include <Eigen/Core>

#include "imutrace/nav/strapdown.hpp"

namespace imutrace::nav {

inline constexpr int kErrorStates = 34;
using ErrorVector = Eigen::Matrix<double, kErrorStates, 1>;
using ErrorCovariance = Eigen::Matrix<double, kErrorStates, kErrorStates>;

/// First index of each block in the error state.
/// The matrix errors are stored column by column (column j of δS at kAccelMatrix + 3j).
enum ErrorBlock : int {
  kPos = 0,
  kVel = 3,
  kAtt = 6,
  kAccelBias = 9,
  kGyroBias = 12,
  kAccelMatrix = 15,
  kGyroMatrix = 24,
  kGravity = 33
};

/// White-noise densities of the process (continuous time, SI).
struct ProcessNoise {
  double accel_noise_density = 0;  ///< m/s²/√Hz
  double gyro_noise_density = 0;   ///< rad/s/√Hz
  double accel_bias_walk = 0;      ///< m/s²/√s
  double gyro_bias_walk = 0;       ///< rad/s/√s
};

/// The transition of the error state over one interval or several in a row, kept as its 3×3
/// blocks: rows p, v, θ against the column groups θ, b_a, b_g and the three columns of each of
/// δS_a and δS_g, plus p's dependence on v and on g (the duration alone). The sensor errors and
/// gravity map to themselves and θ depends on none of b_a, δS_a and g, so the product of two
/// transitions has the same form; the filter composes the samples of a short stretch this way
/// and propagates the covariance once for the stretch.
class Transition {
 public:
  /// The identity (no time).
  Transition();
  Transition(const Quaternion& q_global_imu_start, const IntervalMotion& interval);

  /// This transition followed by `next`: next · this.
  [[nodiscard]] Transition then(const Transition& next) const;
  [[nodiscard]] double duration_s() const { return h_; }

  /// P ← Φ P Φᵀ + Q, with Q of the noise densities over the whole duration; P stays symmetric.
  void propagateCovariance(ErrorCovariance& P, const ProcessNoise& noise) const;
  /// Λ ← Φᵀ Λ Φ (the smoother's backward step of the information matrix).
  void backPropagateInformation(ErrorCovariance& Lambda) const;
  /// Φᵀ λ.
  [[nodiscard]] ErrorVector transposeTimes(const ErrorVector& lambda) const;
  /// Φ as a dense matrix (for tests).
  [[nodiscard]] ErrorCovariance dense() const;

 private:
  enum Row { kRowPos, kRowVel, kRowAtt };
  static constexpr int kGroups = 9;
  static constexpr int kColumns[kGroups] = {kAtt,         kAccelBias,       kGyroBias,
                                            kAccelMatrix, kAccelMatrix + 3, kAccelMatrix + 6,
                                            kGyroMatrix,  kGyroMatrix + 3,  kGyroMatrix + 6};
  /// The groups that turn the attitude (θ itself aside): the rate's errors.
  static constexpr bool kTurns[kGroups] = {false, false, true, false, false, false, true, true, true};
  double h_ = 0;                   ///< δp from δv: the duration
  Eigen::Matrix3d b_[3][kGroups];  ///< row (p, v, θ) from column group (θ, b_a, b_g, δS_a, δS_g)
};

/// The nominal state of the filter.
struct FilterState {
  NavState nav;
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  /// rate = (I + S_g)(measured − b_g): scale on the diagonal, misalignment off it.
  Eigen::Matrix3d gyro_matrix_error = Eigen::Matrix3d::Zero();
  /// force = (I + S_a)(measured − b_a).
  Eigen::Matrix3d accel_matrix_error = Eigen::Matrix3d::Zero();
  double gravity_mps2 = kStandardGravity_mps2;  ///< the local gravity's magnitude
};

/// The interval between two samples, corrected by the state's sensor errors.
[[nodiscard]] IntervalMotion intervalMotion(const InertialSample& a, const InertialSample& b, const FilterState& x);

/// x ⊕ δx: the nominal state corrected by an error estimate.
[[nodiscard]] FilterState inject(const FilterState& x, const ErrorVector& dx);

/// x ⊖ y: the error that takes y to x (inverse of inject, for tests and the smoother's checks).
[[nodiscard]] ErrorVector difference(const FilterState& x, const FilterState& y);

/// Skew-symmetric matrix: skew(a) b = a × b.
[[nodiscard]] Eigen::Matrix3d skew(const Eigen::Vector3d& a);

}  // namespace imutrace::nav
