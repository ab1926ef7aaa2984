#pragma once
/// \file static_poses.hpp
/// The motionless stretches of a calibration recording: the still samples of the detector the
/// phases use (phases/stillness.hpp) in stretches of at least a pose's length, less a window at
/// each end (the end or start of a turn).

#include <Eigen/Core>
#include <vector>

#include "imutrace/stream.hpp"

namespace imutrace {

struct StaticPose {
  double start_s = 0, end_s = 0;  ///< trial time
  std::size_t samples = 0;
  Eigen::Vector3d accel_mean = Eigen::Vector3d::Zero();  ///< SI, as read (uncalibrated)
  Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero();
};

struct StaticDetection {
  std::vector<StaticPose> poses;
  double accel_window_noise = 0;  ///< spread of the quiet windows, m/s²
  double gyro_window_noise = 0;   ///< rad/s
};

/// `gyro` may be null (accelerometer-only recordings); its samples are taken by time.
[[nodiscard]] StaticDetection detectStaticPoses(const SensorStream& accel, const SensorStream* gyro,
                                                double min_pose_s = 1.0);

}  // namespace imutrace
