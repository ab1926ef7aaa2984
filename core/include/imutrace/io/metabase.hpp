#pragma once
/// \file metabase.hpp
/// MetaWear/MetaBase CSV exports: one file per sensor, named
/// `LABEL_DEVICE_START_MAC_SENSOR_RATEHz_FIRMWARE.csv`, with a header like
/// `epoch (ms),time (-05:00),elapsed (s),x-axis (g),y-axis (g),z-axis (g)`. The iOS app writes
/// `epoc (ms),timestamp (-0700),...`. The epoch (Unix milliseconds, UTC) is the time base; the
/// local time column (whose offset label is often wrong) and `elapsed` (which restarts at 0 in
/// every file) are not used.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/io/import_options.hpp"
#include "imutrace/sensor.hpp"
#include "imutrace/stream.hpp"

namespace imutrace {

struct MetaBaseFileName {
  std::string label;           ///< e.g. "1", "A-bench-heavy2-rpe8" (trailing blanks trimmed)
  std::string device_name;     ///< e.g. "MetaWear"
  std::string start_local;     ///< session start, local time, e.g. "2019-09-14T13.41.43.335"
  std::string device_address;  ///< MAC without colons, e.g. "F1E55E2FE95F"
  std::string sensor;          ///< as written, e.g. "Accelerometer", "LinearAcceleration"
  double rate_hz = 0;          ///< nominal output rate
  std::string firmware;        ///< e.g. "1.4.5"

  /// The files of one recording share device and start time (not always the label).
  [[nodiscard]] std::string sessionKey() const { return start_local + "_" + device_address; }
  [[nodiscard]] SensorKind kind() const;
  /// Stable stream name: the kind's name, or the sensor in kebab case ("linear-acceleration").
  [[nodiscard]] std::string streamName() const;
};

/// Parses a file name (not a path); nothing if it does not follow the MetaBase pattern.
[[nodiscard]] std::optional<MetaBaseFileName> parseMetaBaseFileName(std::string_view file_name);

/// True for a first line that starts like a MetaBase header ("epoch (ms)," or "epoc (ms),").
[[nodiscard]] bool isMetaBaseHeader(std::string_view first_line);
/// True when the file at `path` starts with a MetaBase header (false when it cannot be read).
[[nodiscard]] bool fileHasMetaBaseHeader(const std::string& path);

/// Reads one MetaBase CSV: values converted to SI, raw epochs in seconds, provenance filled.
/// The clock is not fitted here (assembleTrial does it for all streams of a trial together).
[[nodiscard]] Expected<SensorStream> readMetaBaseCsv(const std::string& path, const ImportOptions& options = {});

/// Writing MetaBase exports (the simulator, and tests that build files as the apps write them).
enum class MetaBaseHeaderStyle {
  Android,  ///< `epoch (ms),time (+00:00),elapsed (s),...`, local time `2026-01-01T00:00:08.123`
  Ios,      ///< `epoc (ms),timestamp (+0000),elapsed (s),...`, local time `2026-01-01T00.00.08.123`
};

/// A value column as written: its header label and how SI values become the file's numbers.
struct MetaBaseColumn {
  std::string label;     ///< e.g. "x-axis (g)", "w (number)"
  double from_si = 1.0;  ///< file value = from_si · SI value
  int decimals = 3;      ///< digits after the point
};

/// The text of one export: epochs rounded to the millisecond, `values_si` row-major with one
/// value per column and sample, the local time column in UTC.
[[nodiscard]] std::string metabaseCsvText(std::span<const double> epochs_s, std::span<const double> values_si,
                                          const std::vector<MetaBaseColumn>& columns,
                                          MetaBaseHeaderStyle style = MetaBaseHeaderStyle::Android);

/// The file name of an export: LABEL_[DEVICE_]START_MAC_SENSOR[_RATEHz][_FIRMWARE].csv, with the
/// parts that are set (the inverse of parseMetaBaseFileName).
[[nodiscard]] std::string metabaseFileName(const MetaBaseFileName& name);

}  // namespace imutrace
