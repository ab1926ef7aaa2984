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

}  // namespace imutrace::nav
