#include "imutrace/calib/allan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "imutrace/phases/stillness.hpp"

namespace imutrace {
namespace {

/// Points of the curve whose local log-log slope (to both neighbours) lies in [low, high].
std::vector<std::size_t> onSlope(const AllanCurve& c, std::size_t begin, std::size_t end, double low, double high) {
  std::vector<std::size_t> out;
  for (std::size_t i = begin; i < end; ++i) {
    const auto slope = [&](std::size_t a, std::size_t b) {
      return std::log(c.deviation[b] / c.deviation[a]) / std::log(c.tau_s[b] / c.tau_s[a]);
    };
    const double before = i > 0 ? slope(i - 1, i) : slope(i, i + 1);
    const double after = i + 1 < c.tau_s.size() ? slope(i, i + 1) : before;
    const double s = 0.5 * (before + after);
    if (s >= low && s <= high) out.push_back(i);
  }
  return out;
}

}  // namespace

AllanCurve allanDeviation(const std::vector<double>& samples, double period_s) {
  AllanCurve curve;
  const std::size_t n = samples.size();
  if (n < 30 || period_s <= 0) return curve;
  // Integrated signal θ_k = T Σ x; the mean is removed first to keep the sums small.
  double mean = 0;
  for (const double x : samples) mean += x;
  mean /= static_cast<double>(n);
  std::vector<double> theta(n + 1, 0.0);
  for (std::size_t k = 0; k < n; ++k) theta[k + 1] = theta[k] + (samples[k] - mean) * period_s;
  std::size_t previous = 0;
  for (double m_real = 1; m_real <= static_cast<double>(n) / 10; m_real *= std::pow(10.0, 0.1)) {
    const auto m = static_cast<std::size_t>(std::llround(m_real));
    if (m == previous) continue;
    previous = m;
    const double tau = static_cast<double>(m) * period_s;
    double sum = 0;
    const std::size_t terms = n + 1 - 2 * m;
    for (std::size_t k = 0; k < terms; ++k) {
      const double d = theta[k + 2 * m] - 2 * theta[k + m] + theta[k];
      sum += d * d;
    }
    curve.tau_s.push_back(tau);
    curve.deviation.push_back(std::sqrt(sum / (2 * tau * tau * static_cast<double>(terms))));
  }
  return curve;
}

AllanTerms fitAllanTerms(const AllanCurve& c, double record_s) {
  AllanTerms t;
  if (c.tau_s.size() < 3) {
    t.warnings.emplace_back("record too short for an Allan deviation (fewer than 30 samples)");
    return t;
  }
  const std::size_t lowest =
      static_cast<std::size_t>(std::min_element(c.deviation.begin(), c.deviation.end()) - c.deviation.begin());
  // White noise: the −½ slope before the minimum, read at τ = 1 s.
  std::vector<std::size_t> white = onSlope(c, 0, std::max<std::size_t>(lowest, 1), -0.75, -0.25);
  if (white.empty()) {
    white = {0};
    t.warnings.emplace_back("no −½ slope: white noise read at the shortest τ");
  }
  double log_n = 0;
  for (const std::size_t i : white) log_n += std::log(c.deviation[i] * std::sqrt(c.tau_s[i]));
  t.white_noise_density = std::exp(log_n / static_cast<double>(white.size()));
  // Bias instability: the flat bottom, if the curve turned up before the record ended.
  if (lowest + 1 < c.tau_s.size()) {
    t.bias_instability = c.deviation[lowest] / 0.664;
    t.bias_instability_tau_s = c.tau_s[lowest];
  } else {
    char text[160];
    std::snprintf(text, sizeof text, "record of %.0f s too short to reach the bias-instability floor", record_s);
    t.warnings.emplace_back(text);
  }
  // Rate random walk: the +½ slope after the minimum, read at τ = 3 s.
  const std::vector<std::size_t> walk = onSlope(c, lowest, c.tau_s.size(), 0.25, 0.75);
  if (walk.empty()) {
    // Each τ bounds K: σ(τ) ≥ K·√(τ/3) whatever else the curve holds.
    t.rate_random_walk_bound = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < c.tau_s.size(); ++i)
      t.rate_random_walk_bound = std::min(t.rate_random_walk_bound, c.deviation[i] / std::sqrt(c.tau_s[i] / 3));
    char text[200];
    std::snprintf(text, sizeof text,
                  "record of %.0f s too short for rate random walk (no +½ slope): the filter takes the most it "
                  "allows, %.3g (the signal's unit)/s/√Hz",
                  record_s, t.rate_random_walk_bound);
    t.warnings.emplace_back(text);
  } else {
    double log_k = 0;
    for (const std::size_t i : walk) log_k += std::log(c.deviation[i] / std::sqrt(c.tau_s[i] / 3));
    t.rate_random_walk = std::exp(log_k / static_cast<double>(walk.size()));
  }
  return t;
}

Expected<NoiseReport> identifyNoise(const Trial& trial) {
  NoiseReport report;
  report.source = trial.name;
  // The whole record is used: it must be motionless, or the curves describe the motion.
  // Even a few short movements raise the long cluster times: a record is motionless when
  // nearly every sample is still (phases/stillness.hpp).
  if (const SensorStream* accel = trial.specificForce()) {
    if (const auto stillness = analyseStillness(*accel, trial.angularRate())) {
      const auto still = static_cast<double>(std::count(stillness->still.begin(), stillness->still.end(), true));
      const double share = still / static_cast<double>(stillness->still.size());
      if (share < 0.99) {
        char text[200];
        std::snprintf(text, sizeof text,
                      "only %.1f %% of the record looks motionless: the curves may describe motion, not noise",
                      100 * share);
        report.warnings.emplace_back(text);
      }
    }
  }
  for (const SensorKind kind : {SensorKind::Accelerometer, SensorKind::Gyroscope}) {
    const SensorStream* s = trial.find(kind);
    if (s == nullptr || s->size() < 30) continue;
    NoiseReport::Sensor sensor;
    sensor.name = s->name;
    sensor.unit = s->unit;
    report.record_s = std::max(report.record_s, s->duration_s());
    for (std::size_t axis = 0; axis < 3; ++axis) {
      std::vector<double> x(s->size());
      for (std::size_t i = 0; i < s->size(); ++i) x[i] = s->value(i, axis);
      sensor.curves[axis] = allanDeviation(x, s->clock.period_s);
      sensor.terms[axis] = fitAllanTerms(sensor.curves[axis], s->duration_s());
    }
    report.sensors.push_back(std::move(sensor));
  }
  if (report.sensors.empty())
    return Diagnostic{trial.name, 0, "no accelerometer or gyroscope with at least 30 samples"};
  return report;
}

}  // namespace imutrace
