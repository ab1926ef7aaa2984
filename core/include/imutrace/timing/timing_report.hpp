#pragma once
/// \file timing_report.hpp
/// The timing-health report of a trial: per stream, what the clock model found and what a user
/// should worry about before integrating anything.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "imutrace/trial.hpp"

namespace imutrace {

struct StreamHealth {
  std::string sensor;  ///< stream name, e.g. "accelerometer"
  std::string file;
  std::size_t samples = 0;
  double duration_s = 0;
  double nominal_rate_hz = 0;  ///< from the file name; 0 when unknown
  double rate_hz = 0;          ///< fitted
  double drift_ppm = 0;        ///< fitted rate against nominal
  double jitter_ms = 0;        ///< RMS of the epoch residuals about the fitted clock
  std::size_t dropped = 0;
  std::size_t gaps = 0;
  double max_gap_s = 0;
  std::size_t duplicate_epochs = 0;
  std::size_t backward_steps = 0;  ///< epochs earlier than the one before (within the tolerance)
  std::size_t skipped_rows = 0;
  std::vector<std::size_t> first_skipped_lines;
  std::size_t saturated = 0;
  std::string timestamps;                ///< how the epochs scatter: "grid", "latency", "symmetric" (clock_model.hpp)
  double timestamp_noise_ms = 0;         ///< its scale (ClockFit::noise_scale_s)
  double offset_sigma_ms = 0;            ///< how well the stream's times are placed (ClockFit::offset_sigma_s)
  std::size_t ambiguous_gaps = 0;        ///< gaps whose length the epochs do not settle
  bool clock_wander = false;             ///< the clock's slow wander was followed
  std::optional<double> tick_offset_ms;  ///< against the first stream of its chip (when fitted with it)
  bool on_shared_ticks = false;
  std::vector<std::string> warnings;  ///< plain sentences
};

[[nodiscard]] StreamHealth streamHealth(const SensorStream& stream);
[[nodiscard]] std::vector<StreamHealth> timingHealth(const Trial& trial);

/// The keys of `imutrace-cli info --json` (documented in the README).
[[nodiscard]] nlohmann::json toJson(const StreamHealth& health);
/// A fixed-width table for terminals, one row per stream, warnings below it.
[[nodiscard]] std::string formatHealthTable(const std::vector<StreamHealth>& health);

}  // namespace imutrace
