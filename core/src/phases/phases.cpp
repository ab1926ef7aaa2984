#include "imutrace/phases/phases.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "../statistics.hpp"

namespace imutrace {
namespace {

constexpr std::array<std::pair<PhaseKind, std::string_view>, 6> kNames{
    {{PhaseKind::PriorStatic, "prior_static"},
     {PhaseKind::Dynamic, "dynamic"},
     {PhaseKind::FreeFall, "free_fall"},
     {PhaseKind::Impact, "impact"},
     {PhaseKind::PosteriorStatic, "posterior_static"},
     {PhaseKind::Handling, "handling"}}};

struct Window {
  double start_s = 0, end_s = 0;
  double accel_spread = 0, gyro_spread = 0, accel_norm = 0;
  Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero();
};

/// Runs of consecutive windows for which `test` holds: [first, last] window indices.
template <typename Test>
std::vector<std::pair<std::size_t, std::size_t>> runs(const std::vector<Window>& w, std::size_t from, std::size_t to,
                                                      Test&& test) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t k = from; k < to;) {
    if (!test(w[k])) {
      ++k;
      continue;
    }
    std::size_t last = k;
    while (last + 1 < to && test(w[last + 1])) ++last;
    out.emplace_back(k, last);
    k = last + 1;
  }
  return out;
}

}  // namespace

std::string_view phaseKindName(PhaseKind kind) {
  for (const auto& [k, name] : kNames)
    if (k == kind) return name;
  return "dynamic";
}

std::optional<PhaseKind> phaseKindFromName(std::string_view name) {
  for (const auto& [k, n] : kNames)
    if (n == name) return k;
  return std::nullopt;
}

void measurePhase(const Trial& trial, Phase& phase) {
  const auto over = [&](const SensorStream* s, auto&& f) {
    if (s == nullptr) return;
    const auto first = std::lower_bound(s->time_s.begin(), s->time_s.end(), phase.start_s);
    for (auto it = first; it != s->time_s.end() && *it < phase.end_s; ++it)
      f(s->vector3(static_cast<std::size_t>(it - s->time_s.begin())).norm());
  };
  double sum = 0, sum_sq = 0, count = 0;
  phase.accel_peak_mps2 = phase.gyro_peak_radps = 0;
  over(trial.find(SensorKind::Accelerometer), [&](double a) {
    sum += a, sum_sq += a * a, ++count;
    phase.accel_peak_mps2 = std::max(phase.accel_peak_mps2, a);
  });
  phase.accel_mean_mps2 = count > 0 ? sum / count : 0;
  phase.accel_std_mps2 =
      count > 1 ? std::sqrt(std::max(0.0, sum_sq / count - phase.accel_mean_mps2 * phase.accel_mean_mps2)) : 0;
  double gyro_sum = 0, gyro_count = 0;
  over(trial.find(SensorKind::Gyroscope), [&](double w) {
    gyro_sum += w, ++gyro_count;
    phase.gyro_peak_radps = std::max(phase.gyro_peak_radps, w);
  });
  phase.gyro_mean_radps = gyro_count > 0 ? gyro_sum / gyro_count : 0;
}

namespace {

/// The detection windows of a trial and the tests derived from its measured noise.
struct WindowAnalysis {
  std::vector<Window> windows;
  double a_noise = 0, g_noise = 0, gravity = 0, period = 0;
  Eigen::Vector3d rest_rate = Eigen::Vector3d::Zero();
  std::size_t min_static = 1;  ///< windows in the shortest static stretch

  [[nodiscard]] bool isStill(const Window& w) const {
    return w.accel_spread <= 4 * a_noise && w.gyro_spread <= 4 * g_noise &&
           (w.gyro_mean - rest_rate).norm() <= 4 * g_noise;
  }
  [[nodiscard]] bool isFalling(const Window& w) const { return w.accel_norm < 0.25 * gravity; }
};

Expected<WindowAnalysis> analyseWindows(const Trial& trial, const PhaseOptions& options) {
  const SensorStream* accel = trial.find(SensorKind::Accelerometer);
  const SensorStream* gyro = trial.find(SensorKind::Gyroscope);
  if (accel == nullptr || gyro == nullptr)
    return Diagnostic{trial.name, 0, "phases need an accelerometer and a gyroscope"};
  WindowAnalysis out;
  const double period = accel->clock.period_s > 0 ? accel->clock.period_s : 0.01;
  out.period = period;
  const std::size_t width = std::max<std::size_t>(4, static_cast<std::size_t>(std::lround(options.window_s / period)));
  std::vector<Window>& windows = out.windows;
  for (std::size_t begin = 0; begin + width <= accel->size(); begin += width) {
    Window w;
    w.start_s = accel->time_s[begin];
    w.end_s = accel->time_s[begin + width - 1] + period;
    Eigen::Vector3d a_mean = Eigen::Vector3d::Zero(), a_sq = Eigen::Vector3d::Zero();
    for (std::size_t i = begin; i < begin + width; ++i) a_mean += accel->vector3(i);
    a_mean /= static_cast<double>(width);
    for (std::size_t i = begin; i < begin + width; ++i) a_sq += (accel->vector3(i) - a_mean).cwiseAbs2();
    w.accel_spread = std::sqrt(a_sq.maxCoeff() / static_cast<double>(width));
    double norm = 0;
    for (std::size_t i = begin; i < begin + width; ++i) norm += accel->vector3(i).norm();
    w.accel_norm = norm / static_cast<double>(width);
    // The gyroscope samples of the same time span (its own clock).
    const auto g0 = std::lower_bound(gyro->time_s.begin(), gyro->time_s.end(), w.start_s);
    const auto g1 = std::lower_bound(g0, gyro->time_s.end(), w.end_s);
    const auto n = static_cast<std::size_t>(g1 - g0);
    if (n == 0) continue;
    const auto first = static_cast<std::size_t>(g0 - gyro->time_s.begin());
    Eigen::Vector3d g_sq = Eigen::Vector3d::Zero();
    for (std::size_t i = first; i < first + n; ++i) w.gyro_mean += gyro->vector3(i);
    w.gyro_mean /= static_cast<double>(n);
    for (std::size_t i = first; i < first + n; ++i) g_sq += (gyro->vector3(i) - w.gyro_mean).cwiseAbs2();
    w.gyro_spread = std::sqrt(g_sq.maxCoeff() / static_cast<double>(n));
    windows.push_back(w);
  }
  if (windows.size() < 8) return Diagnostic{trial.name, 0, "too short for phases (under 8 windows)"};

  std::vector<double> a_spread, g_spread;
  for (const auto& w : windows) a_spread.push_back(w.accel_spread), g_spread.push_back(w.gyro_spread);
  out.a_noise = detail::quantile(a_spread, 0.1);
  out.g_noise = detail::quantile(g_spread, 0.1);
  std::vector<double> still_norms;
  for (const auto& w : windows) {
    if (w.gyro_spread <= out.g_noise && w.accel_spread <= out.a_noise * 2)
      out.rest_rate += w.gyro_mean, still_norms.push_back(w.accel_norm);
  }
  if (still_norms.empty()) return Diagnostic{trial.name, 0, "no still window: no static phase to start from"};
  out.rest_rate /= static_cast<double>(still_norms.size());
  out.gravity = detail::quantile(still_norms, 0.5);
  out.min_static = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::ceil(options.min_static_s / (period * static_cast<double>(width)))));
  return out;
}

}  // namespace

std::vector<std::pair<double, double>> stillStretches(const Trial& trial, const PhaseOptions& options) {
  const auto analysis = analyseWindows(trial, options);
  if (!analysis) return {};
  const auto& w = analysis->windows;
  std::vector<std::pair<double, double>> out;
  for (const auto& [first, last] : runs(w, 0, w.size(), [&](const Window& x) { return analysis->isStill(x); })) {
    if (last - first + 1 >= analysis->min_static) out.emplace_back(w[first].start_s, w[last].end_s);
  }
  return out;
}

Expected<std::vector<Phase>> detectPhases(const Trial& trial, const PhaseOptions& options) {
  const auto analysis = analyseWindows(trial, options);
  if (!analysis) return analysis.error();
  const SensorStream* accel = trial.find(SensorKind::Accelerometer);
  const std::vector<Window>& windows = analysis->windows;
  const double period = analysis->period;
  const std::size_t min_static = analysis->min_static;
  const auto isStill = [&](const Window& w) { return analysis->isStill(w); };
  const auto isFalling = [&](const Window& w) { return analysis->isFalling(w); };

  std::vector<Phase> phases;
  const auto add = [&](PhaseKind kind, double start, double end) {
    if (end <= start) return;
    Phase p;
    p.kind = kind;
    p.start_s = start;
    p.end_s = end;
    measurePhase(trial, p);
    phases.push_back(p);
  };
  // Prior static: still from the first window on.
  std::size_t motion = 0;
  while (motion < windows.size() && isStill(windows[motion])) ++motion;
  if (motion < min_static)
    return Diagnostic{trial.name, 0, "no prior static phase: the recording does not start at rest"};
  const double start = accel->time_s.front(), end = accel->time_s.back() + period;
  if (motion == windows.size()) {
    add(PhaseKind::PriorStatic, start, end);
    return phases;
  }
  add(PhaseKind::PriorStatic, start, windows[motion].start_s);
  // Posterior static: after a free fall, the first still stretch that follows it (the bucket);
  // otherwise the still stretch that reaches the end of the recording, or failing that the
  // longest (then handling follows). An IMU moving at constant velocity feels nothing, so
  // "longest" alone could take a steady cruise for rest.
  const auto longer = [](const auto& a, const auto& b) { return a.second - a.first < b.second - b.first; };
  const auto falls = runs(windows, motion, windows.size(), isFalling);
  const auto fall = std::max_element(falls.begin(), falls.end(), longer);
  const std::size_t search_from = fall != falls.end() ? fall->second + 1 : motion;
  auto still = runs(windows, search_from, windows.size(), isStill);
  still.erase(
      std::remove_if(still.begin(), still.end(), [&](const auto& r) { return r.second - r.first + 1 < min_static; }),
      still.end());
  const bool has_posterior = !still.empty();
  std::pair<std::size_t, std::size_t> posterior{windows.size(), windows.size()};
  if (has_posterior) {
    if (fall != falls.end()) {
      posterior = still.front();
    } else if (still.back().second + 1 == windows.size()) {
      posterior = still.back();
    } else {
      posterior = *std::max_element(still.begin(), still.end(), longer);
    }
  }
  const std::size_t motion_end = posterior.first;
  const double motion_end_s = has_posterior ? windows[motion_end].start_s : end;
  if (fall != falls.end()) {
    add(PhaseKind::Dynamic, windows[motion].start_s, windows[fall->first].start_s);
    add(PhaseKind::FreeFall, windows[fall->first].start_s, windows[fall->second].end_s);
    add(PhaseKind::Impact, windows[fall->second].end_s, motion_end_s);
  } else {
    add(PhaseKind::Dynamic, windows[motion].start_s, motion_end_s);
  }
  if (!has_posterior) return phases;
  add(PhaseKind::PosteriorStatic, windows[posterior.first].start_s,
      posterior.second + 1 < windows.size() ? windows[posterior.second + 1].start_s : end);
  if (posterior.second + 1 < windows.size()) add(PhaseKind::Handling, windows[posterior.second + 1].start_s, end);
  return phases;
}

Expected<std::vector<Phase>> trialPhases(const Trial& trial, const std::vector<Phase>& manual,
                                         const PhaseOptions& options) {
  if (manual.empty()) return detectPhases(trial, options);
  std::vector<Phase> phases = manual;
  for (Phase& p : phases) measurePhase(trial, p);
  return phases;
}

}  // namespace imutrace
