#include "imutrace/nav/magnet_peaks.hpp"

#include <algorithm>
#include <cmath>

namespace imutrace::nav {

std::vector<double> magnetField(const SensorStream& mag, const std::function<Quaternion(double)>& q_at,
                                const Eigen::Vector3d& earth) {
  std::vector<double> out(mag.size());
  for (std::size_t i = 0; i < mag.size(); ++i) {
    out[i] = (mag.vector3(i) - q_at(mag.time_s[i]).conjugate() * earth).norm();
  }
  return out;
}

namespace {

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
  constexpr double kUniformSigma = 0.28867513459;  // 1/√12: σ of a uniform position in one interval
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
      peak.timing_sigma_s = kUniformSigma * period;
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

}  // namespace imutrace::nav
