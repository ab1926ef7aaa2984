#pragma once
/// \file static_poses.hpp
/// Finding the motionless stretches of a recording. Windows of half a second are static when
/// their accelerometer and gyroscope spread stay within three times the spread of the quietest
/// tenth of all windows (the sensor's own noise, measured, not assumed) and their mean rate is
/// that of the quiet windows; consecutive static windows form a pose.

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

/// `gyro` may be null (accelerometer-only recordings); both streams must share a clock.
[[nodiscard]] StaticDetection detectStaticPoses(const SensorStream& accel, const SensorStream* gyro,
                                                double min_pose_s = 1.0);

}  // namespace imutrace
