#include "imutrace/nav/bias_linearisation.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace imutrace::nav {

namespace {

/// ∫ (R − I)ᵀ(R − I) dt at which an axis counts as half turned, rad²·s.
constexpr double kHalfTurned_rad2s = 5e-4;
/// Slower intervals are no turn: the gyroscope's noise and its bias's error, not the IMU.
constexpr double kTurning_radps = 0.01;

}  // namespace

void BiasLinearisation::turn(const IntervalMotion& interval) {
  if (interval.mean_rate_imu_radps.norm() > kTurning_radps)
    turn_since_start_ = (turn_since_start_ * interval.q_start_end).normalized();
  const Eigen::Matrix3d moved = turn_since_start_.toRotationMatrix() - Eigen::Matrix3d::Identity();
  swept_ += interval.h_s * moved.transpose() * moved;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(swept_);
  turned_weight_.setZero();
  for (int i = 0; i < 3; ++i) {
    const double swept = std::max(0.0, axes.eigenvalues()[i]);
    turned_weight_ +=
        swept / (swept + kHalfTurned_rad2s) * axes.eigenvectors().col(i) * axes.eigenvectors().col(i).transpose();
  }
}

Eigen::Vector3d BiasLinearisation::at(const Eigen::Vector3d& estimate_mps2, const Quaternion& q_global_imu) const {
  const Eigen::Vector3d learnt = estimate_mps2 - first_;
  const Eigen::Vector3d unturned = learnt - turned_weight_ * learnt;
  const Eigen::Vector3d up_imu = q_global_imu.conjugate() * Eigen::Vector3d::UnitZ();
  return first_ + turned_weight_ * learnt + up_imu * up_imu.dot(unturned);
}

}  // namespace imutrace::nav
