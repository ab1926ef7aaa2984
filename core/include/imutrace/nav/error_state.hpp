#pragma once
/// \file error_state.hpp
/// The 19-dimensional error state of the filter and its transition over one sample interval
/// (Solà, "Quaternion kinematics for the error-state Kalman filter", 2017, §5 and §7, with the
/// attitude error local: q = q̂ ⊗ Exp(δθ)).
///
/// Order: δp (global, m), δv (global, m/s), δθ (IMU frame, rad), δb_a (m/s²), δb_g (rad/s),
/// δs_g (gyroscope scale, per axis: what a calibration leaves, which a spinning IMU turns into
/// attitude error in proportion to the angle turned), δg (the local gravity's magnitude, m/s²:
/// at rest the accelerometer reads gravity plus its bias along it, and only a turn tells the
/// two apart, so an uncalibrated bias is not taken for gravity).
/// The transition is that of the discrete propagation in strapdown.hpp, linearised:
///   δp' = δp + h δv − R[Δp]× δθ − R (I + 2 R_mid) h²/6 δb_a − (h²/2) e_z δg
///   δv' = δv − R[Δv]× δθ − R (I + 4 R_mid + R_end) h/6 δb_a + (h²/2) R[f̄]× (δb_g − diag(ω̄) δs_g) − h e_z δg
///   δθ' = R_endᵀ δθ − h δb_g + h diag(ω̄) δs_g
/// with R the attitude at the interval's start, Δv, Δp the integrated specific force in that
/// frame, R_mid, R_end the body's turn to the middle and the end of the interval and ω̄ its mean
/// rate. Its blocks
/// are applied directly, never as a dense 15×15 product.

#include <Eigen/Core>

#include "imutrace/nav/strapdown.hpp"

namespace imutrace::nav {

inline constexpr int kErrorStates = 19;
using ErrorVector = Eigen::Matrix<double, kErrorStates, 1>;
using ErrorCovariance = Eigen::Matrix<double, kErrorStates, kErrorStates>;

/// First index of each block in the error state.
enum ErrorBlock : int { kPos = 0, kVel = 3, kAtt = 6, kAccelBias = 9, kGyroBias = 12, kGyroScale = 15, kGravity = 18 };

/// White-noise densities of the process (continuous time, SI).
struct ProcessNoise {
  double accel_noise_density = 0;  ///< m/s²/√Hz
  double gyro_noise_density = 0;   ///< rad/s/√Hz
  double accel_bias_walk = 0;      ///< m/s²/√s
  double gyro_bias_walk = 0;       ///< rad/s/√s
};

/// The transition of the error state over one interval or several in a row, kept as its blocks:
/// rows p, v, θ against columns θ, b_a, b_g, s_g, plus p's dependence on v and on g (the
/// duration alone). The biases, scales and gravity map to themselves and θ never depends on b_a
/// or g, so the product of two transitions has the same form; the filter composes the samples of a short stretch this
/// way and propagates the covariance once for the stretch.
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
  static constexpr int kColumns[4] = {kAtt, kAccelBias, kGyroBias, kGyroScale};
  double h_ = 0;             ///< δp from δv: the duration
  Eigen::Matrix3d b_[3][4];  ///< row (p, v, θ) from column (θ, b_a, b_g, s_g)
};

/// The nominal state of the filter.
struct FilterState {
  NavState nav;
  Eigen::Vector3d accel_bias_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_bias_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_scale = Eigen::Vector3d::Zero();  ///< rate = (1 + s) ⊙ (measured − bias)
  double gravity_mps2 = kStandardGravity_mps2;           ///< the local gravity's magnitude
};

/// x ⊕ δx: the nominal state corrected by an error estimate.
[[nodiscard]] FilterState inject(const FilterState& x, const ErrorVector& dx);

/// x ⊖ y: the error that takes y to x (inverse of inject, for tests and the smoother's checks).
[[nodiscard]] ErrorVector difference(const FilterState& x, const FilterState& y);

/// Skew-symmetric matrix: skew(a) b = a × b.
[[nodiscard]] Eigen::Matrix3d skew(const Eigen::Vector3d& a);

}  // namespace imutrace::nav
