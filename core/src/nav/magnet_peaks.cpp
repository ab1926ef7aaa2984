#include "imutrace/nav/magnet_peaks.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "imutrace/nav/baseline.hpp"

namespace imutrace::nav {

namespace {

/// |m_imu − q_imu_global · earth_global| at each magnetometer sample, tesla.
std::vector<double> magnetField(const SensorStream& mag, const Trajectory& attitude, const Eigen::Vector3d& earth) {
  std::vector<double> out(mag.size());
  for (std::size_t i = 0; i < mag.size(); ++i) {
    out[i] = (mag.vector3(i) - attitudeAt(attitude, mag.time_s[i]).conjugate() * earth).norm();
  }
  return out;
}

/// The local maxima of field[first..last] that stand out by `prominence` above the lowest point
/// between them and any higher maximum of the run (or its ends): one per pass, also when two
/// passes merge into one run (the IMU stopping near a magnet and coming back over it).
std::vector<std::size_t> prominentMaxima(const std::vector<double>& field, std::size_t first, std::size_t last,
                                         double prominence) {
  std::vector<std::size_t> maxima;
  for (std::size_t j = first; j <= last; ++j) {
    const bool rises = j == first || field[j] >= field[j - 1];
    const bool falls = j == last || field[j] > field[j + 1];
    if (!rises || !falls) continue;
    double left_low = field[j], right_low = field[j];
    bool left_higher = false, right_higher = false;
    for (std::size_t i = j; i-- > first;) {
      if (field[i] > field[j]) {
        left_higher = true;
        break;
      }
      left_low = std::min(left_low, field[i]);
    }
    for (std::size_t i = j + 1; i <= last; ++i) {
      if (field[i] >= field[j]) {
        right_higher = true;
        break;
      }
      right_low = std::min(right_low, field[i]);
    }
    // The run's highest point always counts; another one needs a deep enough dip towards it.
    const double base = std::max(left_higher ? left_low : -INFINITY, right_higher ? right_low : -INFINITY);
    if (!left_higher && !right_higher) {
      maxima.push_back(j);
    } else if (field[j] - base >= prominence) {
      maxima.push_back(j);
    }
  }
  return maxima;
}

}  // namespace

std::vector<MagnetPeak> detectMagnetPeaks(const std::vector<double>& t, const std::vector<double>& field,
                                          double threshold) {
  std::vector<MagnetPeak> peaks;
  const std::size_t n = std::min(t.size(), field.size());
  if (n < 2) return peaks;
  const double period = (t[n - 1] - t[0]) / static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n;) {
    if (field[i] <= threshold) {
      ++i;
      continue;
    }
    std::size_t last = i;
    while (last + 1 < n && field[last + 1] > threshold) ++last;
    for (const std::size_t top : prominentMaxima(field, i, last, threshold)) {
      MagnetPeak peak;
      peak.samples = last - i + 1;
      peak.excess_T = field[top];
      peak.time_s = t[top];
      peak.timing_sigma_s = kWithinIntervalSigma * period;
      if (top > 0 && top + 1 < n) {
        const double y0 = field[top - 1], y1 = field[top], y2 = field[top + 1];
        const double curvature = y0 - 2 * y1 + y2;
        const double h = 0.5 * (t[top + 1] - t[top - 1]);
        if (curvature < 0) peak.time_s += h * std::clamp(0.5 * (y0 - y2) / curvature, -0.5, 0.5);
        // A parabola through three samples of a pass places its vertex to a small part of a sample.
        if (peak.samples >= 3) peak.timing_sigma_s = 0.05 * h;
      }
      peaks.push_back(peak);
    }
    i = last + 1;
  }
  return peaks;
}

std::optional<MagnetsField> magnetsField(const SensorStream& mag, const Trajectory& baseline, double rest_until_s) {
  Eigen::Vector3d earth = Eigen::Vector3d::Zero(), mean = Eigen::Vector3d::Zero();
  std::size_t resting = 0;
  for (; resting < mag.size() && mag.time_s[resting] <= rest_until_s; ++resting) {
    earth += attitudeAt(baseline, mag.time_s[resting]) * mag.vector3(resting);
    mean += mag.vector3(resting);
  }
  if (resting < 2) return std::nullopt;
  earth /= static_cast<double>(resting);
  mean /= static_cast<double>(resting);
  MagnetsField out;
  out.field_T = magnetField(mag, baseline, earth);
  double noise_sq = 0;
  Eigen::Vector3d component_sq = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < resting; ++i) {
    noise_sq += out.field_T[i] * out.field_T[i];
    component_sq += (mag.vector3(i) - mean).cwiseAbs2();
  }
  out.threshold_T = std::max(10 * std::sqrt(noise_sq / static_cast<double>(resting)), 0.1 * earth.norm());
  out.reading_noise_T = std::sqrt(component_sq.maxCoeff() / static_cast<double>(resting - 1));
  return out;
}

bool magnetometerStandsStill(const SensorStream& mag, double reading_noise_T, double from_s, double to_s) {
  Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY), high = -low;
  std::size_t n = 0;
  for (std::size_t i = 0; i < mag.size(); ++i) {
    if (mag.time_s[i] < from_s || mag.time_s[i] > to_s) continue;
    low = low.cwiseMin(mag.vector3(i));
    high = high.cwiseMax(mag.vector3(i));
    ++n;
  }
  constexpr std::size_t kMinSamples = 5;
  return n >= kMinSamples && (high - low).maxCoeff() <= 8 * reading_noise_T;
}

bool magnetometerConfirmsStill(const SensorStream& mag, const MagnetsField& f, double from_s, double to_s) {
  for (std::size_t i = 0; i < mag.size(); ++i) {
    if (mag.time_s[i] >= from_s && mag.time_s[i] <= to_s && f.field_T[i] <= f.threshold_T) return false;
  }
  return magnetometerStandsStill(mag, f.reading_noise_T, from_s, to_s);
}

Association associate(const std::vector<double>& landmarks, double predicted_m, double sigma_m, double gate) {
  std::vector<double> by_distance = landmarks;
  std::sort(by_distance.begin(), by_distance.end(),
            [&](double a, double b) { return std::abs(a - predicted_m) < std::abs(b - predicted_m); });
  std::ostringstream why;
  if (by_distance.empty() || std::abs(by_distance[0] - predicted_m) > gate * sigma_m) {
    why << "no landmark within " << gate << " σ (" << gate * sigma_m << " m) of the predicted " << predicted_m << " m";
    return {std::nullopt, why.str()};
  }
  const auto z = [&](double d) { return (d - predicted_m) / sigma_m; };
  constexpr double kLikelihoodRatio = 100;
  if (by_distance.size() > 1 && std::abs(z(by_distance[1])) <= gate &&
      z(by_distance[1]) * z(by_distance[1]) - z(by_distance[0]) * z(by_distance[0]) < 2 * std::log(kLikelihoodRatio)) {
    why << "ambiguous: landmarks at " << by_distance[0] << " and " << by_distance[1] << " m both within " << gate
        << " σ of the predicted " << predicted_m << " m";
    return {std::nullopt, why.str()};
  }
  return {by_distance[0], ""};
}

}  // namespace imutrace::nav
