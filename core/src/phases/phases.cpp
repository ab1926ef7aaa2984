#include "imutrace/phases/phases.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "imutrace/phases/stillness.hpp"

namespace imutrace {
namespace {

constexpr std::array<std::pair<PhaseKind, std::string_view>, 6> kNames{
    {{PhaseKind::PriorStatic, "prior_static"},
     {PhaseKind::Dynamic, "dynamic"},
     {PhaseKind::FreeFall, "free_fall"},
     {PhaseKind::Impact, "impact"},
     {PhaseKind::PosteriorStatic, "posterior_static"},
     {PhaseKind::Handling, "handling"}}};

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
  over(trial.specificForce(), [&](double a) {
    sum += a, sum_sq += a * a, ++count;
    phase.accel_peak_mps2 = std::max(phase.accel_peak_mps2, a);
  });
  phase.accel_mean_mps2 = count > 0 ? sum / count : 0;
  phase.accel_std_mps2 =
      count > 1 ? std::sqrt(std::max(0.0, sum_sq / count - phase.accel_mean_mps2 * phase.accel_mean_mps2)) : 0;
  double gyro_sum = 0, gyro_count = 0;
  over(trial.angularRate(), [&](double w) {
    gyro_sum += w, ++gyro_count;
    phase.gyro_peak_radps = std::max(phase.gyro_peak_radps, w);
  });
  phase.gyro_mean_radps = gyro_count > 0 ? gyro_sum / gyro_count : 0;
}

namespace {

/// Where phases can be set by hand, for the messages that refuse a detection.
constexpr const char* kByHand =
    " (phases can be set by hand: the workbench's Phases panel splits the recording at the time cursor, or the "
    "trial file's \"phases\")";

Expected<Stillness> trialStillness(const Trial& trial, const PhaseOptions& options) {
  const SensorStream* accel = trial.specificForce();
  const SensorStream* gyro = trial.angularRate();
  if (accel == nullptr || gyro == nullptr)
    return Diagnostic{trial.name, 0, "phases need an accelerometer and a gyroscope"};
  auto stillness = analyseStillness(*accel, gyro, {.window_s = options.window_s});
  if (!stillness) return Diagnostic{trial.name, 0, stillness.error().message + kByHand};
  return stillness;
}

std::size_t samplesIn(const SensorStream& accel, double seconds) {
  const double period = accel.clock.period_s > 0 ? accel.clock.period_s : 0.01;
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(seconds / period)));
}

}  // namespace

std::vector<std::pair<double, double>> stillStretches(const Trial& trial, const PhaseOptions& options) {
  const auto stillness = trialStillness(trial, options);
  if (!stillness) return {};
  const SensorStream& accel = *trial.specificForce();
  std::vector<std::pair<double, double>> out;
  for (const auto& [first, last] : runsOf(stillness->still, samplesIn(accel, options.min_static_s))) {
    out.emplace_back(accel.time_s[first], last + 1 < accel.size() ? accel.time_s[last + 1] : accel.time_s[last]);
  }
  return out;
}

Expected<std::vector<Phase>> detectPhases(const Trial& trial, const PhaseOptions& options) {
  const auto stillness = trialStillness(trial, options);
  if (!stillness) return stillness.error();
  const SensorStream& accel = *trial.specificForce();
  const std::size_t n = accel.size();
  const double period = accel.clock.period_s > 0 ? accel.clock.period_s : 0.01;
  const std::size_t min_static = samplesIn(accel, options.min_static_s);
  const auto at = [&](std::size_t k) { return k < n ? accel.time_s[k] : accel.time_s.back() + period; };

  std::vector<Phase> phases;
  const auto add = [&](PhaseKind kind, double start_s, double end_s) {
    if (end_s <= start_s) return;
    Phase p;
    p.kind = kind;
    p.start_s = start_s;
    p.end_s = end_s;
    measurePhase(trial, p);
    phases.push_back(p);
  };
  // Prior static: still from the first sample to the first that moves.
  const std::vector<bool>& still = stillness->still;
  const auto first_motion = static_cast<std::size_t>(std::find(still.begin(), still.end(), false) - still.begin());
  if (first_motion < min_static) {
    return Diagnostic{trial.name, 0,
                      std::string("no prior static phase: the recording does not start at rest") + kByHand};
  }
  if (first_motion == n) {
    add(PhaseKind::PriorStatic, at(0), at(n));
    return phases;
  }
  add(PhaseKind::PriorStatic, at(0), at(first_motion));
  // The longest free fall of a tenth of a second or more after the motion's start.
  std::vector<bool> falling = stillness->falling;
  std::fill(falling.begin(), falling.begin() + static_cast<std::ptrdiff_t>(first_motion), false);
  const auto falls = runsOf(falling, samplesIn(accel, options.min_fall_s));
  const auto longer = [](const auto& a, const auto& b) { return a.second - a.first < b.second - b.first; };
  const auto fall = std::max_element(falls.begin(), falls.end(), longer);
  // Posterior static: after a free fall, the first still stretch that follows it (the bucket);
  // otherwise the still stretch that reaches the end of the recording, or failing that the
  // longest (then handling follows) when more of the motion comes before it than after: taking
  // the IMU out is shorter than the trial, and a recording of an activity with pauses in it
  // (a participant standing up again and again) is motion to its end. An IMU moving at constant
  // velocity feels nothing, so "longest" alone could take a steady cruise for rest.
  std::vector<bool> still_after = still;
  const std::size_t search_from = fall != falls.end() ? fall->second + 1 : first_motion;
  std::fill(still_after.begin(), still_after.begin() + static_cast<std::ptrdiff_t>(search_from), false);
  const auto rests = runsOf(still_after, min_static);
  std::optional<std::pair<std::size_t, std::size_t>> posterior;
  if (!rests.empty()) {
    if (fall != falls.end()) {
      posterior = rests.front();
    } else if (rests.back().second + 1 == n) {
      posterior = rests.back();
    } else {
      const auto longest = *std::max_element(rests.begin(), rests.end(), longer);
      const auto moving = [&](std::size_t from, std::size_t to) {
        return std::count(still.begin() + static_cast<std::ptrdiff_t>(from),
                          still.begin() + static_cast<std::ptrdiff_t>(to), false);
      };
      if (moving(first_motion, longest.first) > moving(longest.second + 1, n)) posterior = longest;
    }
  }
  const double motion_end_s = at(posterior ? posterior->first : n);
  if (fall != falls.end()) {
    // The fall from where the magnitude crosses half of gravity, between samples (the exit).
    double fall_start_s = at(fall->first);
    const double half_g = 0.5 * stillness->gravity_mps2;
    if (fall->first > 0) {
      const double a = accel.vector3(fall->first - 1).norm(), b = accel.vector3(fall->first).norm();
      if (a > half_g && b < half_g)
        fall_start_s = at(fall->first - 1) + (at(fall->first) - at(fall->first - 1)) * (a - half_g) / (a - b);
    }
    add(PhaseKind::Dynamic, at(first_motion), fall_start_s);
    add(PhaseKind::FreeFall, fall_start_s, at(fall->second + 1));
    add(PhaseKind::Impact, at(fall->second + 1), motion_end_s);
  } else {
    add(PhaseKind::Dynamic, at(first_motion), motion_end_s);
  }
  if (!posterior) return phases;
  add(PhaseKind::PosteriorStatic, at(posterior->first), at(posterior->second + 1));
  add(PhaseKind::Handling, at(posterior->second + 1), at(n));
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
