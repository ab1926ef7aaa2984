#include "imutrace/nav/rest_stillness.hpp"

#include <algorithm>
#include <cmath>

namespace imutrace::nav {

RestStillness restStillness(const std::vector<InertialSample>& samples, std::size_t first, std::size_t last,
                            double accel_noise_density, double gyro_noise_density) {
  RestStillness out;
  if (last <= first || last >= samples.size()) return out;
  const double n = static_cast<double>(last - first + 1);
  Eigen::Vector3d& force_mean = out.mean_force_imu_mps2;
  Eigen::Vector3d& rate_mean = out.mean_rate_imu_radps;
  for (std::size_t k = first; k <= last; ++k) {
    force_mean += samples[k].specific_force_imu_mps2;
    rate_mean += samples[k].rate_imu_radps;
  }
  force_mean /= n;
  rate_mean /= n;
  Eigen::Vector3d force_variance = Eigen::Vector3d::Zero(), rate_variance = Eigen::Vector3d::Zero();
  for (std::size_t k = first; k <= last; ++k) {
    force_variance += (samples[k].specific_force_imu_mps2 - force_mean).cwiseAbs2() / n;
    rate_variance += (samples[k].rate_imu_radps - rate_mean).cwiseAbs2() / n;
  }
  out.force_spread_mps2 = std::sqrt(force_variance.maxCoeff());
  out.rate_spread_radps = std::sqrt(rate_variance.maxCoeff());
  // White noise of density N per √Hz, sampled at f: N √f per sample.
  const double rate_hz = (n - 1) / std::max(samples[last].time_s - samples[first].time_s, 1e-9);
  out.force_noise_mps2 = accel_noise_density * std::sqrt(rate_hz);
  out.rate_noise_radps = gyro_noise_density * std::sqrt(rate_hz);
  return out;
}

std::pair<std::size_t, std::size_t> unturnedPart(const std::vector<InertialSample>& samples, std::size_t first,
                                                 std::size_t last, double gyro_noise_density) {
  if (last >= samples.size() || last < first + 7) return {first, last};
  const std::size_t quarter = (last - first + 1) / 4;
  const std::size_t middle_first = first + quarter, middle_last = last - quarter;
  const double middle_n = static_cast<double>(middle_last - middle_first + 1);
  Eigen::Vector3d middle_rate = Eigen::Vector3d::Zero();
  for (std::size_t k = middle_first; k <= middle_last; ++k) middle_rate += samples[k].rate_imu_radps;
  middle_rate /= middle_n;
  // The small angle turned since the first sample, about each axis.
  std::vector<Eigen::Vector3d> angle(last - first + 1, Eigen::Vector3d::Zero());
  for (std::size_t k = first + 1; k <= last; ++k) {
    const double h = samples[k].time_s - samples[k - 1].time_s;
    angle[k - first] =
        angle[k - first - 1] + h * (0.5 * (samples[k - 1].rate_imu_radps + samples[k].rate_imu_radps) - middle_rate);
  }
  Eigen::Vector3d middle_angle = Eigen::Vector3d::Zero();
  for (std::size_t k = middle_first; k <= middle_last; ++k) middle_angle += angle[k - first];
  middle_angle /= middle_n;
  double sum_sq = 0;
  for (std::size_t k = middle_first; k <= middle_last; ++k) sum_sq += (angle[k - first] - middle_angle).squaredNorm();
  // At least the gyroscope's own random walk from the middle to an end (a quantised reading that
  // holds still has no RMS to speak of).
  const double walk_rad = gyro_noise_density * std::sqrt(0.5 * (samples[last].time_s - samples[first].time_s));
  const double bound = kUnturnedWithinRms * std::max(std::sqrt(sum_sq / middle_n), walk_rad);
  const auto strays = [&](std::size_t k) { return (angle[k - first] - middle_angle).norm() > bound; };
  std::size_t from = middle_first, to = middle_last;
  while (from > first && !strays(from - 1)) --from;
  while (to < last && !strays(to + 1)) ++to;
  return {from, to};
}

FirstFrameRest firstFrameRest(const std::vector<InertialSample>& samples, std::size_t first, std::size_t last,
                              const Eigen::Vector3d& gyro_bias_imu_radps) {
  FirstFrameRest out;
  if (last <= first || last >= samples.size()) return out;
  // Each reading in the first sample's frame; their mean, and their first second's.
  std::vector<Eigen::Vector3d> force_first(last - first + 1);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), early = Eigen::Vector3d::Zero();
  std::size_t early_n = 0;
  Quaternion q_first_k = Quaternion::Identity();
  for (std::size_t k = first; k <= last; ++k) {
    const double t = samples[k].time_s - samples[first].time_s;
    if (k > first) {
      const double h = samples[k].time_s - samples[k - 1].time_s;
      const Eigen::Vector3d mean_rate = 0.5 * (samples[k - 1].rate_imu_radps + samples[k].rate_imu_radps);
      q_first_k = (q_first_k * rotationFromVector(h * (mean_rate - gyro_bias_imu_radps))).normalized();
    }
    force_first[k - first] = q_first_k * samples[k].specific_force_imu_mps2;
    mean += force_first[k - first];
    if (t <= FirstFrameRest::kDirectionSpan_s) {
      early += force_first[k - first];
      out.mean_time_s += t;
      ++early_n;
    }
  }
  const double n = static_cast<double>(force_first.size());
  mean /= n;
  out.mean_time_s /= static_cast<double>(early_n);
  // The direction from the first second, where an error of the bias has turned the readings
  // less; the magnitude from the whole rest (rest_stillness.hpp).
  out.level_force_imu_mps2 = mean.norm() * early.normalized();
  // The velocity from the first sample's: the running integral of the force less its mean, in
  // that frame (where gravity stands still); its RMS, of the axis that moves most.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero(), sum_sq = Eigen::Vector3d::Zero();
  for (std::size_t i = 1; i < force_first.size(); ++i) {
    const double h = samples[first + i].time_s - samples[first + i - 1].time_s;
    velocity += 0.5 * h * (force_first[i - 1] + force_first[i] - 2 * mean);
    sum_sq += velocity.cwiseAbs2();
  }
  out.velocity_spread_mps = std::sqrt(sum_sq.maxCoeff() / n);
  return out;
}

}  // namespace imutrace::nav
