#pragma once
/// \file stream.hpp
/// One sensor stream of a trial: values in SI, raw epochs, corrected times, provenance.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/sensor.hpp"
#include "imutrace/timing/clock_model.hpp"

namespace imutrace {

/// The file line of every sample, stored as runs of consecutive lines (a new run starts after
/// each skipped or blank line), so it costs almost nothing for clean files.
class LineMap {
 public:
  void append(std::size_t sample, std::uint32_t line);
  [[nodiscard]] std::uint32_t lineOf(std::size_t sample) const;

 private:
  struct Run {
    std::size_t first_sample;
    std::uint32_t first_line;
  };
  std::vector<Run> runs_;
};

/// Where a stream came from. Line numbers are 1-based lines of `file`.
struct StreamProvenance {
  std::string file;                          ///< path as given to the importer
  std::string format;                        ///< "metabase" or "csv"
  std::string device_address;                ///< MAC from the MetaBase file name, e.g. "F1E55E2FE95F"
  std::string firmware;                      ///< e.g. "1.4.5"
  std::string session;                       ///< the file name's leading label, e.g. "1" or "A-bench-heavy2"
  std::string session_start;                 ///< local start time from the file name, e.g. "2019-09-14T13.41.43.335"
  double nominal_rate_hz = 0;                ///< from the file name; 0 when unknown
  std::string raw_unit;                      ///< unit label of the value columns as written in the file
  LineMap lines;                             ///< file line of every kept sample
  std::vector<std::string> notes;            ///< what the importer inferred (a unit not stated, rows left out)
  std::size_t skipped_rows = 0;              ///< rows that could not be used
  std::vector<Diagnostic> skipped_examples;  ///< the first few of them, with their reasons
};

struct SensorStream {
  SensorKind kind = SensorKind::Other;
  std::string name;                        ///< sensorKindName(kind), or the file's own for Other
  std::vector<std::string> channel_names;  ///< e.g. {"x", "y", "z"} or {"pressure"}
  std::string unit;                        ///< SI unit of `values`, e.g. "m/s^2"
  std::vector<double> raw_epoch_s;         ///< time stamps as read, in their own time base
  std::vector<double> time_s;              ///< clock-corrected, seconds since the trial origin
  std::vector<double> values;              ///< row-major, channels() values per sample, SI
  ClockFit clock;                          ///< fit of raw_epoch_s, see clock_model.hpp
  std::vector<std::size_t> saturated;      ///< samples with a channel at the sensor's range limit (as read)
  /// A fitted calibration was applied to `values` (a fusion recording's corrected streams are
  /// the board's own calibration: see Trial::usesCorrectedStreams).
  bool calibrated = false;
  /// That calibration measured the scale and misalignment too, not the bias alone
  /// (SensorCalibration::matrix_fitted).
  bool matrix_calibrated = false;
  StreamProvenance provenance;

  [[nodiscard]] std::size_t size() const { return raw_epoch_s.size(); }
  [[nodiscard]] std::size_t channels() const { return channel_names.size(); }
  [[nodiscard]] double value(std::size_t sample, std::size_t channel) const {
    return values[sample * channels() + channel];
  }
  /// The three channels of sample i; only for three-axis streams.
  [[nodiscard]] Eigen::Vector3d vector3(std::size_t i) const { return Eigen::Vector3d::Map(&values[i * 3]); }
  [[nodiscard]] double duration_s() const { return size() < 2 ? 0.0 : time_s.back() - time_s.front(); }
};

}  // namespace imutrace
