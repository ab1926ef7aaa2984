#pragma once
/// \file generic_csv.hpp
/// Generic CSV files: one time column and any number of three-axis sensors, from loggers other
/// than MetaBase. The format can be given in full or detected: delimiter (comma, semicolon,
/// tab), decimal comma, header row, and the column mapping from header names such as
/// `Time (s)`, `Accelerometer X (g)`, `gyro_y [deg/s]`, or, for a file of one sensor, plain
/// `x (g)`, `y (g)`, `z (g)` whose unit says which sensor it is.

#include <optional>
#include <string>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/io/import_options.hpp"
#include "imutrace/stream.hpp"

namespace imutrace {

/// The columns of one sensor. Columns are header names or 1-based column numbers.
struct CsvSensorColumns {
  SensorKind kind = SensorKind::Accelerometer;
  std::vector<std::string> columns;  ///< three, in x, y, z order
  std::string unit;                  ///< e.g. "g"; empty = the unit in the header label
};

struct GenericCsvFormat {
  char delimiter = 0;                     ///< ',', ';' or '\t'; 0 = detect
  std::optional<bool> decimal_comma;      ///< unset = detect (a ',' inside fields of a ';' or tab file)
  std::optional<bool> header;             ///< unset = detect (a first row that is not all numbers)
  std::string time_column;                ///< header name or 1-based number; empty = detect
  std::string time_unit;                  ///< s, ms, us, ns; empty = from the header label, else s
  std::vector<CsvSensorColumns> sensors;  ///< empty = detect from the header names
};

/// Reads the sensors of one generic CSV file; every returned stream has the file's time stamps
/// as raw epochs (seconds). A row is kept only when every mapped column holds a number.
[[nodiscard]] Expected<std::vector<SensorStream>> readGenericCsv(const std::string& path,
                                                                 const GenericCsvFormat& format = {},
                                                                 const ImportOptions& options = {});

}  // namespace imutrace
