#pragma once
// Families of simulated epoch streams (one minute each) and how the clock model does on them,
// against the truth the stamping keeps: the rate, every gap's place and length, and the index
// of every sample. Used by test_clock_model (at the bounds) and bench_clock (figures).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include "imutrace/sim/epoch_stamping.hpp"
#include "imutrace/timing/clock_model.hpp"

namespace imutrace::test {

/// One family: how its streams are stamped (the seed, drift and stream length are drawn per run).
struct ClockFamily {
  std::string name;
  std::size_t packet = 1;    ///< samples per epoch
  double latency_max_s = 0;  ///< uniform latency from latency_min_s (one-sided)
  double latency_min_s = 0;
  double noise_sigma_s = 0;  ///< symmetric Gaussian noise
  bool round_to_ms = true;
  double loss_fraction = 0;
  std::size_t loss_run_max = 1;  ///< in packets
  double rate_hz = 100;
  double drift_ppm_max = 500;  ///< drawn uniformly within ±; 0 with rounding: epochs exactly on a grid
};

/// What the fits of a family's runs got right, summed over the runs.
struct ClockFigures {
  std::size_t runs = 0;
  double worst_rate_error = 0;  ///< relative
  std::size_t gaps = 0;         ///< true gaps
  std::size_t exact = 0;        ///< found with their place and length
  std::size_t length_right =
      0;  ///< the samples missing across them right (counted between the middles of the stretches around them)
  std::size_t invented = 0;         ///< found farther than the family's window from every true gap
  std::size_t ambiguous = 0;        ///< found and marked ambiguous
  std::size_t wrong_unflagged = 0;  ///< true gaps whose length is wrong with no ambiguous gap found around them
  std::size_t samples = 0, wrong_index = 0;

  [[nodiscard]] double lengthShare() const {
    return gaps == 0 ? 1.0 : static_cast<double>(length_right) / static_cast<double>(gaps);
  }
};

inline sim::StampingSpec stampingOf(const ClockFamily& f, unsigned seed) {
  std::mt19937 rng(seed * 7919u + 13u);
  sim::StampingSpec spec;
  spec.seed = seed;
  spec.rate_hz = f.rate_hz;
  spec.samples = static_cast<std::size_t>(60 * f.rate_hz);
  spec.drift_ppm =
      f.drift_ppm_max > 0 ? std::uniform_real_distribution<double>(-f.drift_ppm_max, f.drift_ppm_max)(rng) : 0.0;
  spec.burst = f.packet;
  spec.latency_min_s = f.latency_min_s;
  spec.latency_max_s = f.latency_max_s;
  spec.jitter_s = f.noise_sigma_s;
  spec.round_to_ms = f.round_to_ms;
  spec.loss_fraction = f.loss_fraction;
  spec.loss_run_max = f.loss_run_max;
  return spec;
}

/// How far (in samples) a found gap may be from a true one and still be that gap: the stamps'
/// noise blurs where a gap is by up to its spread in periods, and a packet's samples.
inline std::size_t placeWindow(const ClockFamily& f) {
  const double spread_s = f.latency_max_s - f.latency_min_s + 6 * f.noise_sigma_s;
  return f.packet * (2 + static_cast<std::size_t>(std::ceil(spread_s * f.rate_hz)));
}

/// Adds one run's figures (see ClockFigures).
inline void addRun(const sim::StampedEpochs& truth, const ClockFit& fit, std::size_t window, ClockFigures& figures) {
  ++figures.runs;
  figures.worst_rate_error = std::max(figures.worst_rate_error, std::abs(fit.period_s / truth.period_s - 1.0));
  const std::size_t n = truth.epochs_s.size();
  const std::vector<std::int64_t> index = fit.sampleIndices(n);
  figures.samples += n;
  for (std::size_t i = 0; i < n; ++i) figures.wrong_index += index[i] != truth.clock_index[i];
  std::map<std::size_t, const ClockDrop*> found;
  for (const ClockDrop& d : fit.drops) found[d.before_sample] = &d;
  // The stretches between true gaps, and their middles.
  std::vector<std::size_t> bounds{0};
  for (const ClockDrop& t : truth.drops) bounds.push_back(t.before_sample);
  bounds.push_back(n);
  const auto middle = [&](std::size_t j) { return (bounds[j] + bounds[j + 1]) / 2; };
  const auto fitted_missing = [&](std::size_t i) { return index[i] - static_cast<std::int64_t>(i); };
  for (std::size_t g = 0; g < truth.drops.size(); ++g) {
    const ClockDrop& t = truth.drops[g];
    ++figures.gaps;
    const auto it = found.find(t.before_sample);
    figures.exact += it != found.end() && it->second->missing == t.missing;
    const bool right = fitted_missing(middle(g + 1)) - fitted_missing(middle(g)) == t.missing;
    figures.length_right += right;
    bool flagged = false;
    for (auto f = found.lower_bound(middle(g)); f != found.end() && f->first <= middle(g + 1); ++f)
      flagged |= f->second->ambiguous;
    figures.wrong_unflagged += !right && !flagged;
  }
  for (const ClockDrop& d : fit.drops) {
    figures.ambiguous += d.ambiguous;
    const bool near_a_true_gap = std::any_of(truth.drops.begin(), truth.drops.end(), [&](const ClockDrop& t) {
      return (d.before_sample > t.before_sample ? d.before_sample - t.before_sample
                                                : t.before_sample - d.before_sample) <= window;
    });
    figures.invented += !near_a_true_gap;
  }
}

inline ClockFigures runFamily(const ClockFamily& f, unsigned seeds) {
  ClockFigures figures;
  for (unsigned seed = 1; seed <= seeds; ++seed) {
    const sim::StampedEpochs truth = sim::stampEpochs(stampingOf(f, seed));
    addRun(truth, fitClock(truth.epochs_s, {.nominal_rate_hz = f.rate_hz}), placeWindow(f), figures);
  }
  return figures;
}

inline std::string describe(const ClockFamily& f, const ClockFigures& r) {
  char line[400];
  std::snprintf(line, sizeof line, "%-46s %2zu  %9.3f  %5zu  %6.2f  %6.2f  %4zu  %4zu  %4zu  %7.4f", f.name.c_str(),
                r.runs, r.worst_rate_error * 1e6, r.gaps,
                r.gaps == 0 ? 100.0 : 100.0 * static_cast<double>(r.exact) / static_cast<double>(r.gaps),
                100 * r.lengthShare(), r.invented, r.ambiguous, r.wrong_unflagged,
                r.samples == 0 ? 0.0 : 100.0 * static_cast<double>(r.wrong_index) / static_cast<double>(r.samples));
  return line;
}

}  // namespace imutrace::test
