#pragma once
/// \file trial.hpp
/// A trial: the sensor streams of one recording, on one time axis (see conventions.hpp).

#include <string>
#include <string_view>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/io/import_options.hpp"
#include "imutrace/stream.hpp"

namespace imutrace {

struct Trial {
  std::string name;
  double origin_epoch_s = 0;  ///< raw epoch of time 0: the first accelerometer row (see assembleTrial)
  std::vector<SensorStream> streams;
  std::vector<Diagnostic> warnings;  ///< things a user should know, none of them fatal
  std::string calibration;           ///< the calibration file applied to the values; empty if none

  [[nodiscard]] const SensorStream* find(SensorKind kind) const;
  /// The inertial inputs: the raw sensors, or those a fusion recording corrected (the board's
  /// own calibration applied: the only raw-like streams it has). Null when there is neither.
  [[nodiscard]] const SensorStream* specificForce() const;  ///< accelerometer or corrected acceleration
  [[nodiscard]] const SensorStream* angularRate() const;    ///< gyroscope or corrected angular velocity
  [[nodiscard]] const SensorStream* magneticField() const;  ///< magnetometer or corrected magnetic field
  /// True when the inertial inputs are a fusion recording's corrected streams.
  [[nodiscard]] bool usesCorrectedStreams() const;
};

/// Checks the streams, fits their clocks (one oscillator per clock group, see sensor.hpp), sets
/// the origin (the first row of Trial::specificForce(), else the earliest first sample of any
/// stream) and every sample's corrected time, and finds the samples at the range limit.
/// Refuses epochs that run backwards by more than options.backwards_tolerance_s and two streams
/// of the same sensor.
[[nodiscard]] Expected<Trial> assembleTrial(std::string name, std::vector<SensorStream> streams,
                                            const ImportOptions& options = {});

/// Indices of the samples with a channel at the full-scale limit of the sensor's range (the
/// smallest standard BMI160/BMM150 range that holds the stream's largest value); none for other
/// kinds.
[[nodiscard]] std::vector<std::size_t> samplesAtRangeLimit(const SensorStream& stream);

}  // namespace imutrace
