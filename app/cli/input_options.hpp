#pragma once
// The options every command that reads recordings takes: how folders are searched, where the
// boards' calibrations are, and how a generic CSV is laid out.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "imutrace/io/generic_csv.hpp"
#include "imutrace/io/import_options.hpp"
#include "imutrace/io/recordings.hpp"

namespace imutrace::cli {

struct InputOptions {
  std::vector<std::string> inputs;
  bool recursive = false;
  std::string calibrations;
  double backwards_tolerance_ms = 100;
  // Generic CSV.
  std::string delimiter;
  bool decimal_comma = false;
  bool no_header = false;
  std::string time_column, time_unit, sensor_column;
  std::vector<std::string> accel_columns, gyro_columns, mag_columns, quat_columns, euler_columns;
  std::string accel_unit, gyro_unit, mag_unit, euler_unit;

  /// The generic-CSV format the options describe; nothing when none was given (then detect).
  [[nodiscard]] std::optional<GenericCsvFormat> csvFormat() const;
  [[nodiscard]] ImportOptions importOptions() const;
  [[nodiscard]] ScanOptions scanOptions() const { return {.recursive = recursive}; }
  /// The trials the inputs hold (see importInputs).
  [[nodiscard]] Expected<std::vector<Trial>> importAll() const;
};

/// Adds the inputs (positional, `what` says what they may be) and the options above.
void addInputOptions(CLI::App& command, InputOptions& options, const std::string& what);

}  // namespace imutrace::cli
