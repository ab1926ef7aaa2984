#include "imutrace/calib/static_poses.hpp"

#include <algorithm>

#include "imutrace/phases/stillness.hpp"

namespace imutrace {

StaticDetection detectStaticPoses(const SensorStream& accel, const SensorStream* gyro, double min_pose_s) {
  StaticDetection out;
  const auto stillness = analyseStillness(accel, gyro);
  if (!stillness) return out;
  out.accel_window_noise = stillness->accel_noise_mps2;
  out.gyro_window_noise = stillness->gyro_noise_radps;
  const double period = accel.clock.period_s > 0 ? accel.clock.period_s : 0.01;
  // The first and last window of a still stretch may hold the end or start of a turn: left out.
  const std::size_t trim = stillness->window_samples;
  const auto shortest = static_cast<std::size_t>(min_pose_s / period) + 2 * trim;
  for (const auto& [first, last] : runsOf(stillness->still, shortest)) {
    StaticPose pose;
    const std::size_t begin = first + trim, end = last + 1 - trim;
    pose.start_s = accel.time_s[begin];
    pose.end_s = accel.time_s[end - 1];
    pose.samples = end - begin;
    for (std::size_t i = begin; i < end; ++i) pose.accel_mean += accel.vector3(i);
    pose.accel_mean /= static_cast<double>(pose.samples);
    if (gyro) {
      // The gyroscope's samples of the same time span, on its own clock.
      const auto g0 = std::lower_bound(gyro->time_s.begin(), gyro->time_s.end(), pose.start_s);
      const auto g1 = std::upper_bound(g0, gyro->time_s.end(), pose.end_s);
      for (auto it = g0; it != g1; ++it)
        pose.gyro_mean += gyro->vector3(static_cast<std::size_t>(it - gyro->time_s.begin()));
      if (g1 > g0) pose.gyro_mean /= static_cast<double>(g1 - g0);
    }
    out.poses.push_back(pose);
  }
  return out;
}

}  // namespace imutrace
