#pragma once
/// \file generic_csv.hpp
/// Generic CSV files from loggers other than MetaBase: a time column and sensor columns. The
/// format can be given in full or detected: delimiter (comma, semicolon, tab), decimal comma,
/// header row, and the column mapping from header names such as `Time (s)`, `Accelerometer X
/// (g)`, `gyro_y [deg/s]`, `x-acceleration`, or, for a file of one sensor, plain `x (g)`, `y (g)`,
/// `z (g)` whose unit says which sensor it is. Columns are named by their header text, with or
/// without the unit, or by their 1-based number.
///
/// Time: in the unit the header or a name suffix gives (`time (ms)`, `epoch_ms`), else from the
/// values when they are Unix epochs (seconds, milliseconds, micro- or nanoseconds since 1970 are
/// told apart by their size), else seconds, unless the steps then look like whole milliseconds
/// (a rate under 1 Hz): that is refused, asking for the unit.
///
/// A long format, with a column naming each row's sensor (`utc_iso,epoch_ms,sensor,x,y,z`, rows
/// of `acc`, `gyro`, `mag` interleaved), is split into one stream per sensor (`sensor_column`, or
/// a column named `sensor`, `type` or `kind`), its value columns those named x, y, z or else the
/// three after it; the mapping then gives each sensor's unit only.
///
/// An accelerometer without a stated unit is read in g or m/s² as its magnitude at rest says
/// (near 1 or near 9.8), and a note says so; other sensors need their unit.

#include <optional>
#include <string>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/io/import_options.hpp"
#include "imutrace/stream.hpp"

namespace imutrace {

/// The columns of one sensor. Columns are header names (with or without their unit) or 1-based
/// column numbers.
struct CsvSensorColumns {
  SensorKind kind = SensorKind::Accelerometer;
  std::vector<std::string> columns;  ///< x, y, z (a quaternion: w, x, y, z; Euler angles: roll, pitch, yaw)
  std::string unit;                  ///< e.g. "g"; empty = the unit in the header label
};

struct GenericCsvFormat {
  char delimiter = 0;                     ///< ',', ';' or '\t'; 0 = detect
  std::optional<bool> decimal_comma;      ///< unset = detect (a ',' inside fields of a ';' or tab file)
  std::optional<bool> header;             ///< unset = detect (a first row that is not all numbers)
  std::string time_column;                ///< header name or 1-based number; empty = detect
  std::string time_unit;                  ///< s, ms, us, ns; empty = from the header, a name suffix or the values
  std::string sensor_column;              ///< long format: the column naming each row's sensor; empty = detect
  std::vector<CsvSensorColumns> sensors;  ///< empty = detect from the header names
};

/// The number of columns a sensor of `kind` is mapped with.
[[nodiscard]] std::size_t csvColumnsOf(SensorKind kind);

/// Reads the sensors of one generic CSV file; every returned stream has the file's time stamps
/// as raw epochs (seconds). A row is kept only when every mapped column holds a number.
[[nodiscard]] Expected<std::vector<SensorStream>> readGenericCsv(const std::string& path,
                                                                 const GenericCsvFormat& format = {},
                                                                 const ImportOptions& options = {});

}  // namespace imutrace
