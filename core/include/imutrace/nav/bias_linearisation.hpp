#pragma once
/// \file bias_linearisation.hpp
/// The accelerometer bias the filter's transition is linearised at: first-estimate Jacobians
/// (Huang, Mourikis and Roumeliotis, "Observability-based rules for designing consistent EKF SLAM
/// estimators", IJRR 2010) for what the motion cannot tell, the current estimate for the rest.
///
/// The transition couples the attitude into velocity through the force less the bias. While the
/// IMU does not turn, a bias across gravity and a tilt are one unknown: only their sum moves the
/// estimate. Linearised at the current estimate, which every update moves a little with the
/// noise, the pair's direction turns from one interval to the next and the filter takes the
/// difference for information. On an uncalibrated straight rail that made the roll's σ fall from
/// 36 to 8 mrad in 10 s of steady motion, 67 mrad off (8 σ), and the tilts were within 3σ on 70
/// and 87 % of the motion; a 2 s stop on a rolling rail took the bias along the rail from σ 0.35
/// to 0.18 m/s² (its height 93 % within 3σ). Held at its first estimate the pair keeps its
/// direction, but where the IMU has turned the bias is told apart from the tilt and learnt, and a
/// first estimate 0.5 m/s² off then mis-states the coupling (a rolling rail ended 0.15 m off at
/// 12 σ after 7 wrong magnet fixes). So the bias is taken
/// - at its first estimate along the IMU axes that have not turned in the global frame since the
///   start: by the gyroscope's own turn (so the updates' moves of the attitude do not count), and
///   only over intervals turning faster than 0.01 rad/s (so its noise, 1.4 mrad/s a sample, and
///   its bias's error do not add up to a turn over a long rest: an hour of noise alone would
///   count as turned after 3 minutes);
/// - at its current estimate along the axes that have turned, in proportion to how far and how
///   long (an axis counts as half turned after 0.022 rad for 1 s, or 0.1 rad for 0.05 s), and
///   along gravity, which the local gravity's magnitude tells.

#include <Eigen/Core>

#include "imutrace/conventions.hpp"
#include "imutrace/nav/strapdown.hpp"

namespace imutrace::nav {

class BiasLinearisation {
 public:
  explicit BiasLinearisation(const Eigen::Vector3d& first_estimate_mps2) : first_(first_estimate_mps2) {}

  /// One interval's turn, corrected for the gyroscope's estimated errors.
  void turn(const IntervalMotion& interval);

  /// The bias to linearise at, given the current estimate and attitude.
  [[nodiscard]] Eigen::Vector3d at(const Eigen::Vector3d& estimate_mps2, const Quaternion& q_global_imu) const;

  /// How far each IMU direction counts as turned, 0 to 1 (a symmetric matrix in the IMU frame).
  [[nodiscard]] const Eigen::Matrix3d& turned() const { return turned_weight_; }

 private:
  Eigen::Vector3d first_;
  Quaternion turn_since_start_ = Quaternion::Identity();
  Eigen::Matrix3d swept_ = Eigen::Matrix3d::Zero();  ///< ∫ (R − I)ᵀ(R − I) dt of that turn, rad²·s
  Eigen::Matrix3d turned_weight_ = Eigen::Matrix3d::Zero();
};

}  // namespace imutrace::nav
