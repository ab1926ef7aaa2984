#pragma once
/// \file epoch_stamping.hpp
/// How MetaBase stamps samples, for the simulator and the tests: the sensor's own clock (period
/// and drift), millisecond rounding, Bluetooth packets (a run of samples stamped at once, on
/// arrival, so late and never early), jitter, and lost packets; or a host that polls the
/// sensor's buffer now and then and stamps each sample as it reads it (a logger on an MPU6050).

#include <cstdint>
#include <utility>
#include <vector>

#include "imutrace/timing/clock_model.hpp"

namespace imutrace::sim {

struct StampingSpec {
  double rate_hz = 100;          ///< nominal
  double drift_ppm = 0;          ///< true period = nominal period · (1 + drift)
  double start_epoch_s = 1.6e9;  ///< epoch of clock index 0 (before latency and rounding)
  std::size_t samples = 60000;   ///< on the clock, before drops
  bool round_to_ms = true;
  std::size_t burst = 1;                        ///< samples per packet, stamped on the packet's arrival
  double latency_min_s = 0, latency_max_s = 0;  ///< arrival after the packet's last sample
  double jitter_s = 0;                          ///< Gaussian noise on each packet's stamp (before rounding)
  std::vector<std::pair<std::size_t, std::size_t>> drop_runs;  ///< (first clock index, length)
  /// Random losses besides drop_runs: this share of the samples, in runs of 1 to loss_run_max
  /// whole packets (uniform), never the first or the last packet.
  double loss_fraction = 0;
  std::size_t loss_run_max = 1;
  /// > 0: no packets; a host reads the sensor's buffer every this long on average (uniform
  /// between half and one and a half of it, one read in fifty delayed by up to five times it
  /// more), stamping each sample as it reads it, `host_read_sample_s` (≥ 0) after the previous.
  double host_read_interval_s = 0;
  double host_read_sample_s = 0.0022;
  unsigned seed = 1;
};

struct StampedEpochs {
  std::vector<double> epochs_s;           ///< one per kept sample
  std::vector<std::int64_t> clock_index;  ///< truth: the clock index of each kept sample
  std::vector<ClockDrop> drops;           ///< truth, in the ClockFit convention
  double period_s = 0;                    ///< true period
};

[[nodiscard]] StampedEpochs stampEpochs(const StampingSpec& spec);

}  // namespace imutrace::sim
