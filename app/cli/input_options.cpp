#include "input_options.hpp"

#include <tuple>

namespace imutrace::cli {

std::optional<GenericCsvFormat> InputOptions::csvFormat() const {
  GenericCsvFormat f;
  bool given = false;
  if (!delimiter.empty()) f.delimiter = delimiter == "tab" ? '\t' : delimiter[0], given = true;
  if (decimal_comma) f.decimal_comma = true, given = true;
  if (no_header) f.header = false, given = true;
  if (!time_column.empty()) f.time_column = time_column, given = true;
  if (!time_unit.empty()) f.time_unit = time_unit, given = true;
  if (!sensor_column.empty()) f.sensor_column = sensor_column, given = true;
  for (const auto& [kind, columns, unit] : {std::tuple{SensorKind::Accelerometer, &accel_columns, &accel_unit},
                                            std::tuple{SensorKind::Gyroscope, &gyro_columns, &gyro_unit},
                                            std::tuple{SensorKind::Magnetometer, &mag_columns, &mag_unit},
                                            std::tuple{SensorKind::OrientationQuaternion, &quat_columns, &euler_unit},
                                            std::tuple{SensorKind::EulerAngles, &euler_columns, &euler_unit}}) {
    // In a long format (a sensor column) a unit alone is a mapping.
    const bool unit_only = !sensor_column.empty() && !unit->empty() && kind != SensorKind::OrientationQuaternion;
    if (columns->empty() && !unit_only) continue;
    f.sensors.push_back({kind, *columns, kind == SensorKind::OrientationQuaternion ? std::string() : *unit});
    given = true;
  }
  return given ? std::optional(f) : std::nullopt;
}

ImportOptions InputOptions::importOptions() const {
  ImportOptions o;
  o.backwards_tolerance_s = backwards_tolerance_ms * 1e-3;
  o.calibrations_folder = calibrations;
  return o;
}

Expected<std::vector<Trial>> InputOptions::importAll() const {
  return importInputs(inputs, csvFormat(), importOptions(), scanOptions());
}

void addInputOptions(CLI::App& cmd, InputOptions& o, const std::string& what) {
  cmd.add_option("inputs", o.inputs, what)->required();
  cmd.add_flag("--recursive", o.recursive, "Search the folders' subfolders for exports too");
  cmd.add_option("--calibrations", o.calibrations,
                 "A folder of calibration files: each recording gets its board's (by MAC), the latest before it");
  cmd.add_option("--backwards-tolerance-ms", o.backwards_tolerance_ms, "Refuse epochs that step back by more than this")
      ->capture_default_str();
  auto* csv = cmd.add_option_group("generic CSV", "How a CSV that is not a MetaBase export is laid out");
  csv->add_option("--delimiter", o.delimiter, "',', ';' or 'tab' (default: detect)");
  csv->add_flag("--decimal-comma", o.decimal_comma, "',' is the decimal separator");
  csv->add_flag("--no-header", o.no_header, "The first row is data");
  csv->add_option("--time-column", o.time_column, "Time column: its header (with or without the unit) or number");
  csv->add_option("--time-unit", o.time_unit, "s, ms, us or ns (default: header, name, else from the values)");
  csv->add_option("--sensor-column", o.sensor_column, "Long format: the column naming each row's sensor");
  const auto columns = [&](const char* name, std::vector<std::string>& target, const char* help, int count) {
    csv->add_option(name, target, help)->delimiter(',')->expected(count);
  };
  columns("--accel-columns", o.accel_columns, "Accelerometer x,y,z columns", 3);
  columns("--gyro-columns", o.gyro_columns, "Gyroscope x,y,z columns", 3);
  columns("--mag-columns", o.mag_columns, "Magnetometer x,y,z columns", 3);
  columns("--quat-columns", o.quat_columns, "Orientation quaternion w,x,y,z columns", 4);
  columns("--euler-columns", o.euler_columns, "Euler angles roll,pitch,yaw columns", 3);
  csv->add_option("--accel-unit", o.accel_unit,
                  "Accelerometer unit, e.g. g or m/s^2 (default: header, else from the magnitude)");
  csv->add_option("--gyro-unit", o.gyro_unit, "Gyroscope unit, e.g. deg/s or rad/s");
  csv->add_option("--mag-unit", o.mag_unit, "Magnetometer unit, e.g. uT or T");
  csv->add_option("--euler-unit", o.euler_unit, "Euler angles' unit, deg or rad");
}

}  // namespace imutrace::cli
