#include "imutrace/timing/timing_report.hpp"

#include <algorithm>

#include <cmath>
#include <cstdio>

namespace imutrace {
namespace {

std::string format(const char* pattern, auto... args) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, pattern, args...);
  return buffer;
}

}  // namespace

StreamHealth streamHealth(const SensorStream& s) {
  StreamHealth h;
  const ClockFit& c = s.clock;
  h.sensor = s.name;
  h.file = s.provenance.file;
  h.samples = s.size();
  h.duration_s = s.duration_s();
  h.nominal_rate_hz = s.provenance.nominal_rate_hz;
  h.rate_hz = c.rate_hz();
  h.drift_ppm = c.drift_ppm;
  h.jitter_ms = c.jitter_rms_s * 1e3;
  h.dropped = c.dropped;
  h.gaps = c.drops.size();
  h.max_gap_s = c.max_gap_s;
  h.duplicate_epochs = c.duplicate_epochs;
  h.backward_steps = c.backward_steps;
  h.skipped_rows = s.provenance.skipped_rows;
  for (const auto& d : s.provenance.skipped_examples) h.first_skipped_lines.push_back(d.line);
  h.saturated = s.saturated.size();
  h.timestamps = std::string(timestampNoiseName(c.noise));
  h.timestamp_noise_ms = c.noise_scale_s * 1e3;
  h.offset_sigma_ms = c.offset_sigma_s * 1e3;
  h.ambiguous_gaps = c.ambiguous_gaps;
  h.clock_wander = !c.wander_s.empty();
  if (c.tick_offset_s != 0 || c.on_shared_ticks) h.tick_offset_ms = c.tick_offset_s * 1e3;
  h.on_shared_ticks = c.on_shared_ticks;

  if (c.read_in_bursts) {
    h.warnings.emplace_back(
        "its epochs are the times a host read the sensor's buffer, sample after sample, not the times the samples were "
        "taken: the rate is the mean one, and no sample is taken as lost (losses are not looked for in such a "
        "stream)");
  } else if (c.fitted && c.period_s > 0 && c.jitter_rms_s > 0.25 * c.period_s) {
    h.warnings.push_back(
        format("epoch jitter %.1f ms is over a quarter of the %.1f ms sample period: only the "
               "corrected times are fit for integration",
               h.jitter_ms, c.period_s * 1e3));
  }
  if (h.dropped > 0) {
    h.warnings.push_back(format("%zu samples dropped in %zu gaps, the longest %.3f s", h.dropped, h.gaps, h.max_gap_s));
  }
  if (h.ambiguous_gaps > 0) {
    h.warnings.push_back(format(
        "%zu of the %zu gaps have a length the epochs do not settle (a sample more or less, or a packet earlier or "
        "later, is nearly as likely): the times after them may be a period off",
        h.ambiguous_gaps, h.gaps));
  }
  if (h.tick_offset_ms && !h.on_shared_ticks) {
    h.warnings.push_back(format(
        "its samples are %.1f ms off the ticks of the first stream of its chip: not put on them", *h.tick_offset_ms));
  }
  if (h.clock_wander) {
    h.warnings.push_back(
        "the clock wanders against the epochs' time base (a phone's clock against the board's): followed over the "
        "recording");
  }
  for (const auto& note : s.provenance.notes) h.warnings.push_back(note);
  if (h.nominal_rate_hz > 0 && std::abs(h.drift_ppm) > 2000) {
    h.warnings.push_back(format("measured rate %.3f Hz differs from the file name's %.3f Hz by %.2f %%", h.rate_hz,
                                h.nominal_rate_hz, h.drift_ppm * 1e-4));
  }
  if (h.saturated > 0)
    h.warnings.push_back(format("%zu samples at the range limit: the readings there are clipped", h.saturated));
  if (h.skipped_rows > 0) {
    h.warnings.push_back(format("%zu rows skipped, the first at line %zu", h.skipped_rows,
                                h.first_skipped_lines.empty() ? std::size_t{0} : h.first_skipped_lines.front()));
  }
  if (h.samples > 0 && h.duplicate_epochs * 100 > h.samples) {
    h.warnings.push_back(
        format("%zu samples share their epoch with the previous one: they arrived in bursts", h.duplicate_epochs));
  }
  if (!c.fitted) h.warnings.emplace_back("too few samples to fit a clock");
  return h;
}

std::vector<StreamHealth> timingHealth(const Trial& trial) {
  std::vector<StreamHealth> out;
  for (const auto& s : trial.streams) out.push_back(streamHealth(s));
  return out;
}

nlohmann::json toJson(const StreamHealth& h) {
  return {{"sensor", h.sensor},
          {"file", h.file},
          {"samples", h.samples},
          {"duration_s", h.duration_s},
          {"nominal_rate_hz", h.nominal_rate_hz > 0 ? nlohmann::json(h.nominal_rate_hz) : nlohmann::json(nullptr)},
          {"rate_hz", h.rate_hz},
          {"drift_ppm", h.drift_ppm},
          {"jitter_ms", h.jitter_ms},
          {"dropped", h.dropped},
          {"gaps", h.gaps},
          {"max_gap_s", h.max_gap_s},
          {"duplicate_epochs", h.duplicate_epochs},
          {"backward_steps", h.backward_steps},
          {"skipped_rows", h.skipped_rows},
          {"first_skipped_lines", h.first_skipped_lines},
          {"saturated", h.saturated},
          {"timestamps", h.timestamps},
          {"timestamp_noise_ms", h.timestamp_noise_ms},
          {"offset_sigma_ms", h.offset_sigma_ms},
          {"ambiguous_gaps", h.ambiguous_gaps},
          {"clock_wander", h.clock_wander},
          {"tick_offset_ms", h.tick_offset_ms ? nlohmann::json(*h.tick_offset_ms) : nlohmann::json(nullptr)},
          {"on_shared_ticks", h.on_shared_ticks},
          {"warnings", h.warnings}};
}

std::string formatHealthTable(const std::vector<StreamHealth>& health) {
  int width = 14;
  for (const auto& h : health) width = std::max(width, static_cast<int>(h.sensor.size()));
  std::string out =
      format("%-*s %8s %9s %9s %10s %9s %9s %-9s %7s %9s %6s %7s %5s\n", width, "sensor", "samples", "duration",
             "nominal", "rate", "drift", "jitter", "stamps", "dropped", "max gap", "dup", "skipped", "sat");
  out += format("%-*s %8s %9s %9s %10s %9s %9s %-9s %7s %9s %6s %7s %5s\n", width, "", "", "s", "Hz", "Hz", "ppm", "ms",
                "", "", "s", "", "", "");
  for (const auto& h : health) {
    const std::string nominal = h.nominal_rate_hz > 0 ? format("%.3f", h.nominal_rate_hz) : std::string("-");
    out += format("%-*s %8zu %9.3f %9s %10.4f %9.1f %9.3f %-9s %7zu %9.3f %6zu %7zu %5zu\n", width, h.sensor.c_str(),
                  h.samples, h.duration_s, nominal.c_str(), h.rate_hz, std::abs(h.drift_ppm) < 0.05 ? 0.0 : h.drift_ppm,
                  h.jitter_ms, h.timestamps.c_str(), h.dropped, h.max_gap_s, h.duplicate_epochs, h.skipped_rows,
                  h.saturated);
  }
  for (const auto& h : health) {
    for (const auto& w : h.warnings) out += "warning: " + h.sensor + ": " + w + "\n";
  }
  return out;
}

}  // namespace imutrace
