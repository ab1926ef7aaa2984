#pragma once
// Synthetic MetaBase-like epochs with known truth: period, drift, millisecond rounding, Bluetooth
// bursts (a packet of samples stamped at once, late) and dropped packets.

#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include "imutrace/clock_model.hpp"

namespace imutrace::test {

struct EpochSpec {
  double rate_hz = 100;          ///< nominal
  double drift_ppm = 0;          ///< true period = nominal period · (1 + drift)
  double start_epoch_s = 1.6e9;  ///< Unix-like, to exercise double precision
  std::size_t samples = 60000;   ///< generated before drops
  bool round_to_ms = true;
  std::size_t burst = 1;                        ///< samples per packet, all stamped at the packet's arrival
  double latency_min_s = 0, latency_max_s = 0;  ///< arrival after the packet's last sample
  double jitter_s = 0;                          ///< Gaussian noise on each stamp (before rounding)
  std::vector<std::pair<std::size_t, std::size_t>> drop_runs;  ///< (first index, length), on the clock
  unsigned seed = 1;
};

struct SyntheticEpochs {
  std::vector<double> epochs_s;
  std::vector<std::int64_t> clock_index;  ///< truth
  std::vector<ClockDrop> drops;           ///< truth, in the ClockFit convention
  double period_s = 0;
};

inline SyntheticEpochs makeEpochs(const EpochSpec& spec) {
  SyntheticEpochs out;
  out.period_s = (1.0 / spec.rate_hz) * (1.0 + spec.drift_ppm * 1e-6);
  std::set<std::size_t> dropped;
  for (const auto& [first, length] : spec.drop_runs)
    for (std::size_t i = first; i < first + length; ++i) dropped.insert(i);
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> latency(spec.latency_min_s, spec.latency_max_s);
  std::normal_distribution<double> jitter(0.0, spec.jitter_s);
  for (std::size_t packet = 0; packet * spec.burst < spec.samples; ++packet) {
    const std::size_t first = packet * spec.burst;
    const std::size_t last = std::min(first + spec.burst, spec.samples) - 1;
    const double arrival = static_cast<double>(last) * out.period_s + latency(rng);
    for (std::size_t i = first; i <= last; ++i) {
      if (dropped.count(i) != 0) continue;
      double t = spec.burst > 1 ? arrival : static_cast<double>(i) * out.period_s;
      if (spec.jitter_s > 0) t += jitter(rng);
      double e = spec.start_epoch_s + t;
      if (spec.round_to_ms) e = std::round(e * 1e3) * 1e-3;
      if (!out.clock_index.empty() && out.clock_index.back() + 1 != static_cast<std::int64_t>(i)) {
        out.drops.push_back({out.epochs_s.size(), static_cast<std::int64_t>(i) - out.clock_index.back() - 1});
      }
      out.epochs_s.push_back(e);
      out.clock_index.push_back(static_cast<std::int64_t>(i));
    }
  }
  return out;
}

}  // namespace imutrace::test
