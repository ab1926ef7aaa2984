#include "imutrace/trial.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <span>
#include <vector>

#include "imutrace/conventions.hpp"

namespace imutrace {
namespace {

/// The first sample whose time is not finite or lies more than 30 years from the median time.
std::optional<std::size_t> timeFarFromTheOthers(const std::vector<double>& times_s) {
  constexpr double kLongestRecording_s = 1e9;  // about 31 years
  if (times_s.empty()) return std::nullopt;
  std::vector<double> sorted = times_s;
  const auto middle = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), middle, sorted.end());
  const double median = *middle;
  for (std::size_t i = 0; i < times_s.size(); ++i)
    if (!(std::abs(times_s[i] - median) <= kLongestRecording_s)) return i;  // NaN too
  return std::nullopt;
}

}  // namespace

const SensorStream* Trial::find(SensorKind kind) const {
  for (const auto& s : streams)
    if (s.kind == kind) return &s;
  return nullptr;
}

const SensorStream* Trial::specificForce() const {
  const SensorStream* raw = find(SensorKind::Accelerometer);
  return raw ? raw : find(SensorKind::CorrectedAcceleration);
}

const SensorStream* Trial::angularRate() const {
  const SensorStream* raw = find(SensorKind::Gyroscope);
  return raw ? raw : find(SensorKind::CorrectedAngularVelocity);
}

const SensorStream* Trial::magneticField() const {
  const SensorStream* raw = find(SensorKind::Magnetometer);
  return raw ? raw : find(SensorKind::CorrectedMagneticField);
}

bool Trial::usesCorrectedStreams() const {
  const SensorStream* a = specificForce();
  return a != nullptr && a->kind == SensorKind::CorrectedAcceleration;
}

std::vector<std::size_t> samplesAtRangeLimit(const SensorStream& stream) {
  constexpr double g = kStandardGravity_mps2;
  constexpr double deg = kDegree_rad;
  std::vector<double> ranges;  // full-scale limits in SI
  switch (stream.kind) {
    case SensorKind::Accelerometer:
      ranges = {2 * g, 4 * g, 8 * g, 16 * g};
      break;
    case SensorKind::Gyroscope:
      ranges = {125 * deg, 250 * deg, 500 * deg, 1000 * deg, 2000 * deg};
      break;
    case SensorKind::Magnetometer:
      ranges = {1300e-6, 2500e-6};
      break;
    default:
      return {};
  }
  constexpr double kMargin = 1e-3;  // 16-bit outputs stop one LSB short of the nominal range
  double largest = 0;
  for (const double v : stream.values) largest = std::max(largest, std::abs(v));
  const auto range = std::find_if(ranges.begin(), ranges.end(), [&](double r) { return largest <= r * (1 + kMargin); });
  if (range == ranges.end()) return {};
  const double limit = *range * (1 - kMargin);
  std::vector<std::size_t> at_limit;
  const std::size_t channels = stream.channels();
  for (std::size_t i = 0; i < stream.size(); ++i) {
    for (std::size_t c = 0; c < channels; ++c) {
      if (std::abs(stream.values[i * channels + c]) >= limit) {
        at_limit.push_back(i);
        break;
      }
    }
  }
  return at_limit;
}

Expected<Trial> assembleTrial(std::string name, std::vector<SensorStream> streams, const ImportOptions& options) {
  Trial trial;
  trial.name = std::move(name);
  for (std::size_t i = 0; i < streams.size(); ++i) {
    const SensorStream& s = streams[i];
    for (std::size_t j = 0; j < i; ++j) {
      if (streams[j].name == s.name) {
        return Diagnostic{s.provenance.file, 0,
                          "a second " + s.name + " stream; the first is " + streams[j].provenance.file};
      }
    }
    // A recording's rows lie within years of each other: a time far from the middle one is a
    // corrupt field (and would overflow the clock model's count of periods).
    if (const auto far = timeFarFromTheOthers(s.raw_epoch_s)) {
      return Diagnostic{s.provenance.file, s.provenance.lines.lineOf(*far),
                        "a time more than 30 years from the recording's others; expected the times of one recording"};
    }
    if (const auto back = firstBackwardJump(s.raw_epoch_s, options.backwards_tolerance_s)) {
      const double latest =
          *std::max_element(s.raw_epoch_s.begin(), s.raw_epoch_s.begin() + static_cast<std::ptrdiff_t>(*back));
      const double step_ms = (latest - s.raw_epoch_s[*back]) * 1e3;
      return Diagnostic{s.provenance.file, s.provenance.lines.lineOf(*back),
                        "time runs backwards by " + std::to_string(std::lround(step_ms)) +
                            " ms; expected epochs in order (tolerance " +
                            std::to_string(std::lround(options.backwards_tolerance_s * 1e3)) + " ms)"};
    }
  }

  std::map<int, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < streams.size(); ++i) groups[clockGroup(streams[i].kind)].push_back(i);
  for (const auto& [group, members] : groups) {
    std::vector<std::span<const double>> epochs;
    std::vector<ClockOptions> clock_options;
    std::vector<ClockFit> fits(members.size());
    for (const std::size_t i : members) {
      epochs.emplace_back(streams[i].raw_epoch_s);
      clock_options.push_back(options.clock);
      clock_options.back().nominal_rate_hz = streams[i].provenance.nominal_rate_hz;
    }
    if (group == clockGroup(SensorKind::Other)) {
      for (std::size_t m = 0; m < members.size(); ++m) fits[m] = fitClock(epochs[m], clock_options[m]);
    } else {
      fitSharedClock(epochs, clock_options, fits);
    }
    for (std::size_t m = 0; m < members.size(); ++m) streams[members[m]].clock = std::move(fits[m]);
  }

  const auto inertial = [&](SensorKind kind) {
    return std::find_if(streams.begin(), streams.end(), [&](const auto& s) { return s.kind == kind; });
  };
  auto accel = inertial(SensorKind::Accelerometer);
  if (accel == streams.end()) accel = inertial(SensorKind::CorrectedAcceleration);
  if (accel != streams.end()) {
    trial.origin_epoch_s = accel->raw_epoch_s.front();
  } else if (!streams.empty()) {
    trial.origin_epoch_s = std::min_element(streams.begin(), streams.end(), [](const auto& a, const auto& b) {
                             return a.raw_epoch_s.front() < b.raw_epoch_s.front();
                           })->raw_epoch_s.front();
    trial.warnings.push_back({"", 0, "no accelerometer: time 0 is the earliest first sample of any stream"});
  }
  for (SensorStream& s : streams) {
    s.time_s.resize(s.size());
    // Subtract the origin first: epochs near 1.6e9 s leave only 0.2 µs of resolution in a double.
    ClockFit relative = s.clock;
    relative.offset_epoch_s -= trial.origin_epoch_s;
    const std::vector<std::int64_t> index = s.clock.sampleIndices(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) s.time_s[i] = relative.epochOf(static_cast<double>(index[i]));
    s.saturated = samplesAtRangeLimit(s);
  }
  trial.streams = std::move(streams);
  return trial;
}

}  // namespace imutrace
