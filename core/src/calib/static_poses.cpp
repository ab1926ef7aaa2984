#include "imutrace/calib/static_poses.hpp"

#include <algorithm>
#include <cmath>

#include "../statistics.hpp"

namespace imutrace {
namespace {

struct Window {
  std::size_t begin = 0, end = 0;
  double accel_spread = 0, gyro_spread = 0;
  Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero();
};

/// Largest per-axis standard deviation of samples [begin, end), and the mean.
double spread(const SensorStream& s, std::size_t begin, std::size_t end, Eigen::Vector3d& mean) {
  mean.setZero();
  for (std::size_t i = begin; i < end; ++i) mean += s.vector3(i);
  mean /= static_cast<double>(end - begin);
  Eigen::Vector3d sq = Eigen::Vector3d::Zero();
  for (std::size_t i = begin; i < end; ++i) sq += (s.vector3(i) - mean).cwiseAbs2();
  return std::sqrt(sq.maxCoeff() / static_cast<double>(end - begin));
}

}  // namespace

StaticDetection detectStaticPoses(const SensorStream& accel, const SensorStream* gyro, double min_pose_s) {
  StaticDetection out;
  const double period = accel.clock.period_s > 0 ? accel.clock.period_s : 0.01;
  const std::size_t width = std::max<std::size_t>(5, static_cast<std::size_t>(std::lround(0.5 / period)));
  const std::size_t n = gyro ? std::min(accel.size(), gyro->size()) : accel.size();
  std::vector<Window> windows;
  for (std::size_t begin = 0; begin + width <= n; begin += width) {
    Window w{begin, begin + width};
    Eigen::Vector3d mean;
    w.accel_spread = spread(accel, w.begin, w.end, mean);
    if (gyro) w.gyro_spread = spread(*gyro, w.begin, w.end, w.gyro_mean);
    windows.push_back(w);
  }
  if (windows.size() < 4) return out;
  std::vector<double> a, g;
  for (const auto& w : windows) a.push_back(w.accel_spread), g.push_back(w.gyro_spread);
  out.accel_window_noise = detail::quantile(a, 0.1);
  out.gyro_window_noise = detail::quantile(g, 0.1);
  // The rate of the quiet windows (the gyroscope's bias): a slow steady turn has little spread
  // but another mean.
  Eigen::Vector3d quiet_rate = Eigen::Vector3d::Zero();
  std::size_t quiet = 0;
  for (const auto& w : windows) {
    if (w.gyro_spread <= out.gyro_window_noise) quiet_rate += w.gyro_mean, ++quiet;
  }
  if (quiet > 0) quiet_rate /= static_cast<double>(quiet);
  const auto isStatic = [&](const Window& w) {
    const bool accel_still = w.accel_spread <= 3 * out.accel_window_noise;
    const bool gyro_still = !gyro || (w.gyro_spread <= 3 * out.gyro_window_noise &&
                                      (w.gyro_mean - quiet_rate).norm() <= 3 * out.gyro_window_noise);
    return accel_still && gyro_still;
  };
  const std::size_t min_windows =
      std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(min_pose_s / (period * static_cast<double>(width)))));
  for (std::size_t k = 0; k < windows.size();) {
    if (!isStatic(windows[k])) {
      ++k;
      continue;
    }
    std::size_t last = k;
    while (last + 1 < windows.size() && isStatic(windows[last + 1])) ++last;
    // The first and last windows may hold the start or end of a movement: left out.
    if (last - k + 1 >= min_windows + 2) {
      StaticPose pose;
      const std::size_t begin = windows[k + 1].begin, end = windows[last - 1].end;
      pose.start_s = accel.time_s[begin];
      pose.end_s = accel.time_s[end - 1];
      pose.samples = end - begin;
      for (std::size_t i = begin; i < end; ++i) {
        pose.accel_mean += accel.vector3(i);
        if (gyro) pose.gyro_mean += gyro->vector3(i);
      }
      pose.accel_mean /= static_cast<double>(pose.samples);
      pose.gyro_mean /= static_cast<double>(pose.samples);
      out.poses.push_back(pose);
    }
    k = last + 1;
  }
  return out;
}

}  // namespace imutrace
