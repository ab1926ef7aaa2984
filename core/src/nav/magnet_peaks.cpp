#include "imutrace/nav/magnet_peaks.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "imutrace/nav/baseline.hpp"

namespace imutrace::nav {

namespace {

/// The Earth's field (global frame) and the reading's constant offset (IMU frame) as the
/// magnetometer reads them: m_imu = q_imu_global · earth_global + offset_imu.
struct FieldModel {
  Eigen::Vector3d earth_global = Eigen::Vector3d::Zero();
  Eigen::Vector3d offset_imu = Eigen::Vector3d::Zero();
};

/// |m_imu − q_imu_global · earth_global − offset_imu| at each magnetometer sample, tesla.
std::vector<double> magnetField(const SensorStream& mag, const Trajectory& attitude, const FieldModel& model) {
  std::vector<double> out(mag.size());
  for (std::size_t i = 0; i < mag.size(); ++i) {
    out[i] = (mag.vector3(i) - attitudeAt(attitude, mag.time_s[i]).conjugate() * model.earth_global - model.offset_imu)
                 .norm();
  }
  return out;
}

double median(std::vector<double> v) {
  const auto middle = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), middle, v.end());
  return *middle;
}

/// The reading's offset fitted over the whole trial, the Earth's field then the rest's reading
/// less it: an uncalibrated magnetometer's hard-iron offset turns with the IMU while the Earth's
/// field does not, and the rest's reading alone cannot tell them apart, so every turn away from
/// the rest's attitude showed a part of the offset (up to 2×) as a magnets' field, read as
/// passes. With the model exact at the rest, a sample's residual is the rest model's less
/// (I − R_imu_global(t)·R_global_imu(rest))·offset, zero at the rest's attitude: least squares
/// for the offset over the samples the magnets leave alone (trimmed again and again at four times
/// the median residual of the turning samples, which the passes, being short, do not move), each
/// weighted by how fast the IMU turned (full from 25 °/s: samples at one attitude repeat one
/// equation with one soft-iron and attitude error, and a stop beside a magnet would pull the
/// offset onto its field), the offset drawn towards zero by its prior σ where the turns cannot
/// tell it (along the one axis a carriage rolls about).
constexpr double kTurnRateForFullWeight_radps = 25 * kDegree_rad;
constexpr double kLeastWeight = 0.02;

FieldModel fitOffset(const SensorStream& mag, const Trajectory& attitude, std::size_t resting,
                     const FieldModel& from_rest, double offset_sigma_T, double reading_noise_T) {
  const std::size_t n = mag.size();
  std::vector<Eigen::Quaterniond> q_global_imu(n);
  for (std::size_t i = 0; i < n; ++i) q_global_imu[i] = attitudeAt(attitude, mag.time_s[i]);
  Eigen::Matrix3d rest_to_global = Eigen::Matrix3d::Zero();  // the mean over the rest
  for (std::size_t i = 0; i < resting; ++i)
    rest_to_global += q_global_imu[i].toRotationMatrix() / static_cast<double>(resting);
  std::vector<Eigen::Matrix3d> sensitivity(n);  // of the residual to the offset
  std::vector<Eigen::Vector3d> unexplained(n);  // by the rest's model
  std::vector<double> weight(n, kLeastWeight);
  std::vector<std::size_t> turning;  // the samples weighted above the least
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Matrix3d to_imu = q_global_imu[i].conjugate().toRotationMatrix();
    sensitivity[i] = Eigen::Matrix3d::Identity() - to_imu * rest_to_global;
    unexplained[i] = mag.vector3(i) - to_imu * from_rest.earth_global;
    const double dt = i > 0 ? mag.time_s[i] - mag.time_s[i - 1] : 0.0;
    if (dt > 0) {
      const double rate = q_global_imu[i - 1].angularDistance(q_global_imu[i]) / dt;
      weight[i] = std::clamp(rate / kTurnRateForFullWeight_radps, kLeastWeight, 1.0);
      if (weight[i] > kLeastWeight) turning.push_back(i);
    }
  }
  if (turning.empty()) return from_rest;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  constexpr int kTrimRounds = 6;
  for (int round = 0; round < kTrimRounds; ++round) {
    std::vector<double> residual(n);
    for (std::size_t i = 0; i < n; ++i) residual[i] = (unexplained[i] - sensitivity[i] * offset).norm();
    // Over the samples that turned: at the rest's attitude the residual is zero whatever the
    // offset, and long rests would set the trim at the noise and cut away every turn.
    std::vector<double> turning_residual;
    for (const std::size_t i : turning) turning_residual.push_back(residual[i]);
    const double typical = median(turning_residual);
    const double keep_below = std::max(4 * typical, 10 * reading_noise_T);
    // The residual's σ per axis (the median of a 3-D Gaussian's norm is 1.54 σ) weighs the
    // samples against the prior: the soft iron and the attitude's drift, not the reading's noise,
    // are what the model leaves, and a fit that trusted each sample to its noise would take a
    // drift of a few milliradians for a hundred µT of offset. (10 nT at least: noise-free data.)
    constexpr double kLeastResidualSigma_T = 1e-8;
    const double residual_sigma = std::max({typical / 1.54, reading_noise_T, kLeastResidualSigma_T});
    Eigen::Matrix3d normal = std::pow(residual_sigma / offset_sigma_T, 2) * Eigen::Matrix3d::Identity();
    Eigen::Vector3d right = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      if (residual[i] > keep_below) continue;
      normal += weight[i] * sensitivity[i].transpose() * sensitivity[i];
      right += weight[i] * sensitivity[i].transpose() * unexplained[i];
    }
    const Eigen::Vector3d next = normal.ldlt().solve(right);
    if (!next.allFinite()) return from_rest;
    offset = next;
  }
  return {from_rest.earth_global - rest_to_global * offset, offset};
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
      peak.sample_interval_s = period;
      if (top > 0 && top + 1 < n) {
        const double y0 = field[top - 1], y1 = field[top], y2 = field[top + 1];
        const double curvature = y0 - 2 * y1 + y2;
        const double h = 0.5 * (t[top + 1] - t[top - 1]);
        peak.sample_interval_s = h;
        if (curvature < 0) peak.time_s += h * std::clamp(0.5 * (y0 - y2) / curvature, -0.5, 0.5);
        // A flat top (a clipped reading: the top sample equals a neighbour) has no vertex: it is
        // timed within its sample.
        peak.interpolated = peak.samples >= 3 && curvature < 0 && y0 != y1 && y2 != y1;
      }
      peaks.push_back(peak);
    }
    i = last + 1;
  }
  return peaks;
}

double passTimingSigma_s(const MagnetPeak& peak, double along_speed_mps, double offset_m) {
  const double h = peak.sample_interval_s;
  if (!peak.interpolated) return kWithinIntervalSigma * h;
  // The vertex's RMS error in samples against the offset in samples travelled (a = offset / (v h)),
  // computed over 201 phases of the samples about the peak; beyond the table it falls as 1/a².
  struct Row {
    double offset_samples, rms_samples;
  };
  static constexpr std::array<Row, 8> kVertexError{
      {{0.1, 0.217}, {0.3, 0.198}, {0.5, 0.168}, {0.7, 0.137}, {1.0, 0.097}, {1.5, 0.057}, {2.0, 0.036}, {3.0, 0.018}}};
  const double a = offset_m / std::max(along_speed_mps * h, 1e-9);
  double rms = kVertexError.front().rms_samples;
  if (a >= kVertexError.back().offset_samples) {
    rms = kVertexError.back().rms_samples * std::pow(kVertexError.back().offset_samples / a, 2);
  } else {
    for (std::size_t i = 1; i < kVertexError.size(); ++i) {
      const Row& lo = kVertexError[i - 1];
      const Row& hi = kVertexError[i];
      if (a > hi.offset_samples) continue;
      const double w = std::clamp((a - lo.offset_samples) / (hi.offset_samples - lo.offset_samples), 0.0, 1.0);
      rms = lo.rms_samples + w * (hi.rms_samples - lo.rms_samples);
      break;
    }
  }
  return rms * h;
}

std::optional<MagnetsField> magnetsField(const SensorStream& mag, const Trajectory& baseline, double rest_until_s,
                                         double offset_sigma_T) {
  FieldModel from_rest;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::size_t resting = 0;
  for (; resting < mag.size() && mag.time_s[resting] <= rest_until_s; ++resting) {
    from_rest.earth_global += attitudeAt(baseline, mag.time_s[resting]) * mag.vector3(resting);
    mean += mag.vector3(resting);
  }
  if (resting < 2) return std::nullopt;
  from_rest.earth_global /= static_cast<double>(resting);
  mean /= static_cast<double>(resting);
  MagnetsField out;
  const std::vector<double> at_rest = magnetField(mag, baseline, from_rest);
  double noise_sq = 0;
  Eigen::Vector3d component_sq = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < resting; ++i) {
    noise_sq += at_rest[i] * at_rest[i];
    component_sq += (mag.vector3(i) - mean).cwiseAbs2();
  }
  out.reading_noise_T = std::sqrt(component_sq.maxCoeff() / static_cast<double>(resting - 1));
  const FieldModel model = offset_sigma_T > 0
                               ? fitOffset(mag, baseline, resting, from_rest, offset_sigma_T, out.reading_noise_T)
                               : from_rest;
  out.field_T = offset_sigma_T > 0 ? magnetField(mag, baseline, model) : at_rest;
  out.offset_T = model.offset_imu;
  // A tenth of the field the rest reads: the fitted Earth's field may take a poorly told offset.
  out.threshold_T =
      std::max(10 * std::sqrt(noise_sq / static_cast<double>(resting)), 0.1 * from_rest.earth_global.norm());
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
