#include "imutrace/sim/epoch_stamping.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace imutrace::sim {

StampedEpochs stampEpochs(const StampingSpec& spec) {
  StampedEpochs out;
  out.period_s = (1.0 / spec.rate_hz) * (1.0 + spec.drift_ppm * 1e-6);
  std::set<std::size_t> dropped;
  for (const auto& [first, length] : spec.drop_runs)
    for (std::size_t i = first; i < first + length; ++i) dropped.insert(i);
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> latency(spec.latency_min_s, spec.latency_max_s);
  std::normal_distribution<double> jitter(0.0, spec.jitter_s);
  const std::size_t burst = std::max<std::size_t>(1, spec.burst);
  if (spec.loss_fraction > 0) {
    // A run starts at a kept packet with probability q; f = q·E[L] / (1 + q·E[L]).
    const std::size_t longest = std::max<std::size_t>(1, spec.loss_run_max);
    const double mean_run = 0.5 * static_cast<double>(longest + 1);
    const double f = std::min(spec.loss_fraction, 0.9);
    std::bernoulli_distribution starts(std::min(1.0, f / (mean_run * (1 - f))));
    std::uniform_int_distribution<std::size_t> run(1, longest);
    const std::size_t packets = (spec.samples + burst - 1) / burst;
    for (std::size_t packet = 1; packet + 1 < packets;) {
      if (!starts(rng)) {
        ++packet;
        continue;
      }
      const std::size_t length = std::min(run(rng), packets - 1 - packet);
      for (std::size_t i = packet * burst; i < (packet + length) * burst; ++i) dropped.insert(i);
      packet += length + 1;  // a run is followed by a kept packet
    }
  }
  const auto keep = [&](std::size_t i, double arrival) {
    if (dropped.count(i) != 0) return;
    double e = spec.start_epoch_s + arrival;
    if (spec.round_to_ms) e = std::round(e * 1e3) * 1e-3;
    if (!out.clock_index.empty() && out.clock_index.back() + 1 != static_cast<std::int64_t>(i)) {
      out.drops.push_back({out.epochs_s.size(), static_cast<std::int64_t>(i) - out.clock_index.back() - 1});
    }
    out.epochs_s.push_back(e);
    out.clock_index.push_back(static_cast<std::int64_t>(i));
  };
  if (spec.host_read_interval_s > 0) {
    std::uniform_real_distribution<double> interval(0.5 * spec.host_read_interval_s, 1.5 * spec.host_read_interval_s);
    std::bernoulli_distribution stalls(0.02);
    std::uniform_real_distribution<double> stall(0.0, 5 * spec.host_read_interval_s);
    double read = interval(rng) - 0.5 * spec.host_read_interval_s;  // the first read, at a random phase
    for (std::size_t i = 0; i < spec.samples;) {
      double at = read;  // the samples taken by now are read one after another
      for (; i < spec.samples && static_cast<double>(i) * out.period_s <= read; ++i, at += spec.host_read_sample_s)
        keep(i, at);
      read = std::max(read + interval(rng) + (stalls(rng) ? stall(rng) : 0.0), at);
    }
    return out;
  }
  for (std::size_t packet = 0; packet * burst < spec.samples; ++packet) {
    const std::size_t first = packet * burst;
    const std::size_t last = std::min(first + burst, spec.samples) - 1;
    // One stamp a packet: on the arrival of its last sample, with the stamp's own noise.
    const double arrival = static_cast<double>(last) * out.period_s + (spec.latency_max_s > 0 ? latency(rng) : 0.0) +
                           (spec.jitter_s > 0 ? jitter(rng) : 0.0);
    for (std::size_t i = first; i <= last; ++i) keep(i, arrival);
  }
  return out;
}

}  // namespace imutrace::sim
