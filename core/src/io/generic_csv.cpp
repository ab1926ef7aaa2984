#include "imutrace/io/generic_csv.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "../statistics.hpp"
#include "line_reader.hpp"
#include "text_fields.hpp"

namespace imutrace {
namespace {

using detail::LineReader;

constexpr std::size_t kSniffLines = 5;

char detectDelimiter(const std::vector<std::string>& lines) {
  for (const char candidate : {'\t', ';', ','}) {
    std::ptrdiff_t count = -1;
    bool consistent = true;
    for (const auto& l : lines) {
      const auto n = std::count(l.begin(), l.end(), candidate);
      if (n == 0 || (count >= 0 && n != count)) consistent = false;
      count = n;
    }
    if (consistent && count > 0) return candidate;
  }
  return ',';
}

bool allNumbers(const std::vector<std::string_view>& fields, bool decimal_comma) {
  double v = 0;
  for (const auto f : fields)
    if (!(decimal_comma ? detail::parseNumberDecimalComma(f, v) : detail::parseNumber(f, v))) return false;
  return true;
}

/// The kind a wide header's label names by keyword; nothing for other columns.
std::optional<SensorKind> kindOfLabel(const std::string& lower_name) {
  if (lower_name.find("quat") != std::string::npos) return SensorKind::OrientationQuaternion;
  if (lower_name.find("lin") != std::string::npos && lower_name.find("acc") != std::string::npos)
    return SensorKind::LinearAcceleration;
  if (lower_name.find("grav") != std::string::npos) return SensorKind::Gravity;
  if (lower_name.find("acc") != std::string::npos) return SensorKind::Accelerometer;
  if (lower_name.find("gyr") != std::string::npos) return SensorKind::Gyroscope;
  if (lower_name.find("mag") != std::string::npos) return SensorKind::Magnetometer;
  return std::nullopt;
}

/// The sensor a long format's row names: the kinds' own names in any spelling, and the short
/// names loggers use.
std::optional<SensorKind> kindOfTag(std::string_view tag) {
  if (const auto kind = sensorKindOfLabel(tag)) return kind;
  static const std::map<std::string, SensorKind, std::less<>> aliases{{"acc", SensorKind::Accelerometer},
                                                                      {"accel", SensorKind::Accelerometer},
                                                                      {"acceleration", SensorKind::Accelerometer},
                                                                      {"gyr", SensorKind::Gyroscope},
                                                                      {"gyro", SensorKind::Gyroscope},
                                                                      {"mag", SensorKind::Magnetometer},
                                                                      {"magn", SensorKind::Magnetometer},
                                                                      {"quat", SensorKind::OrientationQuaternion},
                                                                      {"euler", SensorKind::EulerAngles},
                                                                      {"linacc", SensorKind::LinearAcceleration},
                                                                      {"grav", SensorKind::Gravity},
                                                                      {"baro", SensorKind::Pressure},
                                                                      {"temp", SensorKind::Temperature}};
  const auto it = aliases.find(detail::lowercase(detail::trim(tag)));
  return it == aliases.end() ? std::nullopt : std::optional(it->second);
}

/// The axis a label names, at its end ("gyro_y") or its start ("x-acceleration"): 0-3 for w?,
/// x, y, z as `letters` orders them; -1 otherwise.
int axisOfLabel(const std::string& lower_name, std::string_view letters) {
  if (lower_name.empty()) return -1;
  const auto separator = [](char c) { return c == ' ' || c == '_' || c == '-' || c == '.'; };
  const auto at = [&](char c) {
    const std::size_t i = letters.find(c);
    return i == std::string_view::npos ? -1 : static_cast<int>(i);
  };
  const char last = lower_name.back();
  if (at(last) >= 0 && (lower_name.size() == 1 || separator(lower_name[lower_name.size() - 2]))) return at(last);
  const char first = lower_name.front();
  if (at(first) >= 0 && lower_name.size() > 1 && separator(lower_name[1])) return at(first);
  return -1;
}

/// The unit a name's suffix states: "epoch_ms", "elapsed-us", "time_s".
std::string unitSuffix(const std::string& lower_name) {
  for (const char* suffix : {"ms", "us", "ns", "s"}) {
    for (const char separator : {'_', '-', ' '}) {
      const std::string ending = std::string(1, separator) + suffix;
      if (lower_name.ends_with(ending)) return suffix;
    }
  }
  return {};
}

struct Header {
  std::vector<std::string> names;  ///< without units
  std::vector<std::string> units;
  std::vector<std::string> labels;  ///< as written
};

/// What the first lines and the given format say about the file.
struct CsvLayout {
  std::string path;
  char delimiter = ',';
  bool decimal_comma = false;
  bool has_header = false;
  std::size_t columns = 0;
  std::size_t header_line = 0;  ///< 0 without a header row
  Header header;                ///< empty without a header row

  /// "columns: 1 'time (s)', 2 'x (g)', ..." or "4 columns, no header row".
  [[nodiscard]] std::string columnList() const {
    if (!has_header) return std::to_string(columns) + " columns, no header row";
    std::string out = "columns:";
    for (std::size_t i = 0; i < header.labels.size(); ++i) {
      if (i == 16) return out + " ...";
      out += (i > 0 ? ", " : " ") + std::to_string(i + 1) + " '" + detail::excerpt(header.labels[i]) + "'";
    }
    return out;
  }
  /// A mapping problem, said with the columns the file has.
  [[nodiscard]] Diagnostic problem(const std::string& what) const {
    return {path, header_line, what + " (" + columnList() + ")"};
  }

  /// Index of a column given by its header text (with or without the unit, any case) or its
  /// 1-based number.
  [[nodiscard]] std::optional<std::size_t> find(const std::string& ref) const {
    double number = 0;
    if (detail::parseNumber(ref, number) && number >= 1 && number <= static_cast<double>(columns) &&
        number == static_cast<double>(static_cast<std::size_t>(number))) {
      return static_cast<std::size_t>(number) - 1;
    }
    const std::string wanted = detail::lowercase(detail::trim(ref));
    for (std::size_t i = 0; i < header.names.size(); ++i) {
      if (detail::lowercase(header.labels[i]) == wanted || detail::lowercase(header.names[i]) == wanted) return i;
    }
    return std::nullopt;
  }
};

CsvLayout detectLayout(const std::string& path, const std::vector<std::string>& lines,
                       const std::vector<std::size_t>& line_numbers, const GenericCsvFormat& format) {
  CsvLayout layout;
  layout.path = path;
  layout.delimiter = format.delimiter != 0 ? format.delimiter : detectDelimiter(lines);
  const std::string& first_data = lines[lines.size() > 1 ? 1 : 0];
  layout.decimal_comma =
      format.decimal_comma.value_or(layout.delimiter != ',' && first_data.find(',') != std::string::npos);
  std::vector<std::string_view> fields;
  detail::splitFields(lines[0], layout.delimiter, fields);
  layout.columns = fields.size();
  // A header: a first row that is not all numbers (a long format's rows hold a name too, so
  // the second row is asked when it has the same non-numbers).
  layout.has_header = format.header.value_or(!allNumbers(fields, layout.decimal_comma));
  if (layout.has_header) {
    layout.header_line = line_numbers[0];
    for (const auto f : fields) {
      std::string_view name, unit;
      detail::splitLabelUnit(f, name, unit);
      layout.header.names.emplace_back(name);
      layout.header.units.emplace_back(unit);
      layout.header.labels.emplace_back(detail::trim(f));
    }
  }
  return layout;
}

struct TimeColumn {
  std::size_t column = 0;
  std::string unit;  ///< empty: to be told from the values
};

Expected<TimeColumn> mapTime(const CsvLayout& layout, const GenericCsvFormat& format) {
  TimeColumn time;
  const Header& header = layout.header;
  if (!format.time_column.empty()) {
    const auto found = layout.find(format.time_column);
    if (!found) return layout.problem("no time column '" + format.time_column + "'");
    time.column = *found;
  } else if (layout.has_header) {
    const auto it = std::find_if(header.names.begin(), header.names.end(), [](const std::string& n) {
      const std::string l = detail::lowercase(n);
      return l.starts_with("time") || l == "t" || l.starts_with("epoch") || l.starts_with("epoc") ||
             l.starts_with("elapsed");
    });
    if (it == header.names.end())
      return layout.problem(
          "no time column found (a header starting \"time\", \"epoch\" or \"elapsed\", or \"t\"): name it, "
          "e.g. \"time_column\": \"1\" in the trial file's entry of the sensor, or --time-column 1 on the command "
          "line");
    time.column = static_cast<std::size_t>(it - header.names.begin());
  }
  time.unit = format.time_unit;
  if (time.unit.empty() && layout.has_header) {
    time.unit = !header.units[time.column].empty() ? header.units[time.column]
                                                   : unitSuffix(detail::lowercase(header.names[time.column]));
  }
  if (!time.unit.empty()) {
    const auto conversion = unitConversion(time.unit);
    if (!conversion || conversion->quantity != Quantity::Time) {
      return Diagnostic{layout.path, layout.header_line,
                        "unknown time unit '" + time.unit + "' (expected s, ms, us or ns)"};
    }
  }
  return time;
}

struct MappedSensor {
  SensorKind kind;
  std::vector<std::size_t> columns;
  std::string unit;  ///< empty: the accelerometer's, told from its magnitude
};

/// The unit of a mapped sensor: as given, or the header's; an accelerometer's may stay open.
std::optional<Diagnostic> settleUnit(const CsvLayout& layout, MappedSensor& sensor, std::string unit) {
  if (unit.empty() && layout.has_header) unit = layout.header.units[sensor.columns[0]];
  const std::string what = std::string(sensorKindName(sensor.kind));
  if (unit.empty() && sensorQuantity(sensor.kind) == Quantity::Dimensionless) unit = "number";
  if (unit.empty()) {
    if (sensorQuantity(sensor.kind) == Quantity::Acceleration) return std::nullopt;  // told from its magnitude
    return layout.problem("no unit for the " + what + " columns: give it, e.g. --" +
                          (sensor.kind == SensorKind::Gyroscope ? std::string("gyro-unit deg/s") : "mag-unit uT"));
  }
  const auto conversion = unitConversion(unit);
  if (!conversion) return layout.problem("unknown unit '" + unit + "' for the " + what);
  if (conversion->quantity != sensorQuantity(sensor.kind)) {
    return layout.problem("unit '" + unit + "' measures " + std::string(quantityName(conversion->quantity)) +
                          ", not what the " + what + " measures");
  }
  sensor.unit = unit;
  return std::nullopt;
}

/// The long format's sensor column: as given, or one named sensor, type or kind.
Expected<std::optional<std::size_t>> mapSensorColumn(const CsvLayout& layout, const GenericCsvFormat& format) {
  if (!format.sensor_column.empty()) {
    const auto found = layout.find(format.sensor_column);
    if (!found) return layout.problem("no sensor column '" + format.sensor_column + "'");
    return std::optional(*found);
  }
  if (!layout.has_header) return std::optional<std::size_t>{};
  for (std::size_t c = 0; c < layout.columns; ++c) {
    const std::string l = detail::lowercase(layout.header.names[c]);
    if (l == "sensor" || l == "sensor_type" || l == "type" || l == "kind") return std::optional(c);
  }
  return std::optional<std::size_t>{};
}

/// Sensor columns: as given, or found by their header names.
Expected<std::vector<MappedSensor>> mapSensors(const CsvLayout& layout, const GenericCsvFormat& format,
                                               std::optional<std::size_t> sensor_column) {
  std::vector<MappedSensor> sensors;
  const Header& header = layout.header;
  for (const auto& s : format.sensors) {
    if (sensor_column) break;  // a long format's mapping gives units only
    const std::string what = std::string(sensorKindName(s.kind));
    if (s.columns.size() != csvColumnsOf(s.kind))
      return layout.problem(what + ": expected " + std::to_string(csvColumnsOf(s.kind)) + " columns");
    MappedSensor m{s.kind, {}, {}};
    for (const auto& ref : s.columns) {
      const auto found = layout.find(ref);
      if (!found) return layout.problem("no column '" + ref + "' for the " + what);
      m.columns.push_back(*found);
    }
    if (auto error = settleUnit(layout, m, s.unit)) return *error;
    sensors.push_back(m);
  }
  if (!format.sensors.empty() && !sensor_column) return sensors;
  if (sensor_column) {
    // Long format: every row's sensor in the same value columns, x y z by name or the three after
    // the sensor column; each kind then by the rows' names (mapped when read).
    std::vector<std::size_t> xyz(3, layout.columns);
    for (std::size_t c = 0; c < layout.columns && layout.has_header; ++c) {
      std::string l = detail::lowercase(header.names[c]);
      if (l.ends_with("-axis")) l.resize(l.size() - 5);
      if (l.size() == 1 && axisOfLabel(l, "xyz") >= 0) xyz[static_cast<std::size_t>(axisOfLabel(l, "xyz"))] = c;
    }
    if (std::count(xyz.begin(), xyz.end(), layout.columns) > 0) {
      if (*sensor_column + 3 >= layout.columns)
        return layout.problem("long format: no x, y, z columns after the sensor column");
      xyz = {*sensor_column + 1, *sensor_column + 2, *sensor_column + 3};
    }
    sensors.push_back({SensorKind::Other, xyz, {}});  // the kind is each row's
    return sensors;
  }
  if (layout.has_header) {
    for (const SensorKind kind :
         {SensorKind::Accelerometer, SensorKind::Gyroscope, SensorKind::Magnetometer, SensorKind::LinearAcceleration,
          SensorKind::Gravity, SensorKind::OrientationQuaternion}) {
      const std::string_view letters = kind == SensorKind::OrientationQuaternion ? "wxyz" : "xyz";
      std::vector<std::optional<std::size_t>> cols(letters.size());
      for (std::size_t c = 0; c < layout.columns; ++c) {
        const std::string l = detail::lowercase(header.names[c]);
        const int axis = axisOfLabel(l, letters);
        if (axis >= 0 && kindOfLabel(l) == kind && !cols[static_cast<std::size_t>(axis)])
          cols[static_cast<std::size_t>(axis)] = c;
      }
      if (std::all_of(cols.begin(), cols.end(), [](const auto& c) { return c.has_value(); })) {
        MappedSensor m{kind, {}, {}};
        for (const auto& c : cols) m.columns.push_back(*c);
        if (auto error = settleUnit(layout, m, "")) return *error;
        sensors.push_back(m);
      }
    }
    // Euler angles by their names.
    std::vector<std::optional<std::size_t>> rpy(3);
    for (std::size_t c = 0; c < layout.columns; ++c) {
      const std::string l = detail::lowercase(header.names[c]);
      for (std::size_t a = 0; a < 3; ++a)
        if (l == std::array<const char*, 3>{"roll", "pitch", "yaw"}[a] && !rpy[a]) rpy[a] = c;
    }
    if (rpy[0] && rpy[1] && rpy[2]) {
      MappedSensor m{SensorKind::EulerAngles, {*rpy[0], *rpy[1], *rpy[2]}, {}};
      if (auto error = settleUnit(layout, m, "")) return *error;
      sensors.push_back(m);
    }
  }
  if (sensors.empty() && layout.has_header) {
    // No sensor named: columns called just x, y, z (or "x-axis") tell their kind by their unit.
    std::vector<std::optional<std::size_t>> cols(3);
    for (std::size_t c = 0; c < layout.columns; ++c) {
      std::string l = detail::lowercase(header.names[c]);
      if (l.ends_with("-axis")) l.resize(l.size() - 5);
      if (l.size() == 1 && axisOfLabel(l, "xyz") >= 0) cols[static_cast<std::size_t>(axisOfLabel(l, "xyz"))] = c;
    }
    const auto conversion = cols[0] ? unitConversion(header.units[*cols[0]]) : std::nullopt;
    for (const SensorKind kind : {SensorKind::Accelerometer, SensorKind::Gyroscope, SensorKind::Magnetometer}) {
      if (cols[0] && cols[1] && cols[2] && conversion && conversion->quantity == sensorQuantity(kind)) {
        MappedSensor m{kind, {*cols[0], *cols[1], *cols[2]}, {}};
        if (auto error = settleUnit(layout, m, "")) return *error;
        sensors.push_back(m);
      }
    }
  }
  if (sensors.empty()) {
    return layout.problem(
        "no sensor columns: name them in the header (e.g. 'Accelerometer X (g)') or map them, e.g. "
        "--accel-columns 2,3,4 --accel-unit g");
  }
  return sensors;
}

/// Channel names of a kind as the CSV maps it.
std::vector<std::string> channelsOf(SensorKind kind) {
  if (kind == SensorKind::OrientationQuaternion) return {"w", "x", "y", "z"};
  if (kind == SensorKind::EulerAngles) return {"roll", "pitch", "yaw"};
  return {"x", "y", "z"};
}

/// The time unit of stamps given without one: Unix epochs by their size, else seconds, unless
/// the steps are then a second or more (whole milliseconds, most likely): refused.
Expected<double> timeScale(const CsvLayout& layout, const TimeColumn& time, const std::vector<double>& stamps) {
  if (!time.unit.empty()) return unitConversion(time.unit)->scale;
  const double first = std::abs(stamps.front());
  if (first >= 1e17) return 1e-9;
  if (first >= 1e14) return 1e-6;
  if (first >= 1e11) return 1e-3;
  if (first >= 1e8) return 1.0;  // Unix seconds
  std::vector<double> steps;
  for (std::size_t i = 1; i < stamps.size(); i += std::max<std::size_t>(1, stamps.size() / 4096))
    if (stamps[i] > stamps[i - 1]) steps.push_back(stamps[i] - stamps[i - 1]);
  const double step = detail::median(steps);
  if (step >= 1.0) {
    const std::string name =
        layout.has_header ? "'" + layout.header.labels[time.column] + "'" : std::to_string(time.column + 1);
    char text[200];
    std::snprintf(text, sizeof text,
                  "time column %s has no unit and steps of %g: in seconds that is under 1 Hz; give the unit, e.g. "
                  "--time-unit ms",
                  name.c_str(), step);
    return layout.problem(text);
  }
  return 1.0;
}

/// g or m/s² for an acceleration without a stated unit, from its median magnitude.
Expected<std::string> accelerationUnit(const CsvLayout& layout, SensorKind kind, const std::vector<double>& values) {
  std::vector<double> norms;
  for (std::size_t i = 0; i + 2 < values.size(); i += 3 * std::max<std::size_t>(1, values.size() / 3 / 4096))
    norms.push_back(std::hypot(values[i], values[i + 1], values[i + 2]));
  const double m = detail::median(norms);
  // Linear acceleration has no gravity in it: its scale is not in its magnitude.
  if (kind == SensorKind::Accelerometer || kind == SensorKind::Gravity || kind == SensorKind::CorrectedAcceleration) {
    if (m > 0.5 && m < 2.0) return std::string("g");
    if (m > 4.9 && m < 19.6) return std::string("m/s^2");
  }
  char text[200];
  std::snprintf(
      text, sizeof text,
      "no unit for the %s and its magnitude (median %.3g) says neither g nor m/s^2: give it, e.g. --accel-unit g",
      std::string(sensorKindName(kind)).c_str(), m);
  return layout.problem(text);
}

}  // namespace

std::size_t csvColumnsOf(SensorKind kind) {
  return kind == SensorKind::OrientationQuaternion ? 4 : 3;
}

Expected<std::vector<SensorStream>> readGenericCsv(const std::string& path, const GenericCsvFormat& format,
                                                   const ImportOptions& options) {
  auto opened = LineReader::open(path);
  if (!opened) return opened.error();
  LineReader& reader = *opened;

  // Keep the first non-empty lines to detect the format, then read on.
  std::vector<std::string> sniff;
  std::vector<std::size_t> sniff_numbers;
  LineReader::Line line;
  while (sniff.size() < kSniffLines && reader.next(line)) {
    if (line.too_long)
      return Diagnostic{path, line.number, "line longer than 1 MiB: this is not a CSV of sensor samples"};
    if (detail::trim(line.text).empty()) continue;
    sniff.emplace_back(line.text);
    sniff_numbers.push_back(line.number);
  }
  if (sniff.empty()) return Diagnostic{path, 0, "empty file: expected CSV rows of a time and sensor columns"};
  if (sniff.front().find('\0') != std::string::npos) {
    return Diagnostic{path, sniff_numbers.front(),
                      "binary data (a zero byte), not CSV text: expected rows of a time and sensor columns"};
  }

  const CsvLayout layout = detectLayout(path, sniff, sniff_numbers, format);
  const auto time = mapTime(layout, format);
  if (!time) return time.error();
  const auto sensor_column = mapSensorColumn(layout, format);
  if (!sensor_column) return sensor_column.error();
  const auto mapped = mapSensors(layout, format, *sensor_column);
  if (!mapped) return mapped.error();
  const bool long_format = sensor_column->has_value();

  // The streams as read, in file units: in a long format one per sensor its rows name.
  struct Raw {
    MappedSensor sensor;
    std::vector<double> stamps, values;
    std::vector<std::pair<std::size_t, std::uint32_t>> lines;  ///< (sample, line) of each row
  };
  std::vector<Raw> raws;
  if (!long_format)
    for (const auto& s : *mapped) raws.push_back({s, {}, {}, {}});
  std::map<std::string, int, std::less<>> tags;  // a long format's row name → index in raws, or -1
  std::map<std::string, std::size_t> unread;     // names of sensors not read, with their rows
  std::size_t skipped = 0;
  std::vector<Diagnostic> examples;
  const auto skip = [&](std::size_t number, std::string message) {
    if (skipped++ < options.reported_rows) examples.push_back({path, number, std::move(message)});
  };
  const auto parse = [&](std::string_view f, double& v) {
    return layout.decimal_comma ? detail::parseNumberDecimalComma(f, v) : detail::parseNumber(f, v);
  };
  std::vector<std::string_view> fields;
  std::vector<double> row;
  const auto readInto = [&](Raw& raw, double t, std::size_t number) {
    row.clear();
    for (const std::size_t c : raw.sensor.columns) {
      double v = 0;
      if (!parse(fields[c], v)) {
        skip(number,
             "column " + std::to_string(c + 1) + " is not a finite number: '" + detail::excerpt(fields[c]) + "'");
        return false;
      }
      row.push_back(v);
    }
    raw.lines.emplace_back(raw.stamps.size(), static_cast<std::uint32_t>(number));
    raw.stamps.push_back(t);
    raw.values.insert(raw.values.end(), row.begin(), row.end());
    return true;
  };
  const auto processRow = [&](std::string_view text, std::size_t number) {
    detail::splitFields(text, layout.delimiter, fields);
    if (fields.size() != layout.columns) {
      skip(number, "expected " + std::to_string(layout.columns) + " fields, found " + std::to_string(fields.size()));
      return;
    }
    double t = 0;
    if (!parse(fields[time->column], t)) {
      skip(number, "time is not a number: '" + detail::excerpt(fields[time->column]) + "'");
      return;
    }
    if (!long_format) {
      // Every sensor's columns must hold numbers for the row to count.
      for (const Raw& raw : raws) {
        for (const std::size_t c : raw.sensor.columns) {
          double v = 0;
          if (!parse(fields[c], v)) {
            skip(number,
                 "column " + std::to_string(c + 1) + " is not a finite number: '" + detail::excerpt(fields[c]) + "'");
            return;
          }
        }
      }
      for (Raw& raw : raws) readInto(raw, t, number);
      return;
    }
    const std::string_view tag = fields[**sensor_column];
    auto it = tags.find(tag);
    if (it == tags.end()) {
      const auto kind = kindOfTag(tag);
      int index = -1;
      if (kind && csvColumnsOf(*kind) == mapped->front().columns.size()) {
        MappedSensor s = mapped->front();
        s.kind = *kind;
        raws.push_back({s, {}, {}, {}});
        index = static_cast<int>(raws.size() - 1);
      }
      it = tags.emplace(std::string(tag), index).first;
    }
    if (it->second < 0) {
      ++unread[it->first];
      return;
    }
    readInto(raws[static_cast<std::size_t>(it->second)], t, number);
  };
  for (std::size_t i = layout.has_header ? 1 : 0; i < sniff.size(); ++i) processRow(sniff[i], sniff_numbers[i]);
  while (reader.next(line)) {
    if (line.too_long) {
      skip(line.number, "line longer than 1 MiB");
    } else if (!detail::trim(line.text).empty()) {
      processRow(line.text, line.number);
    }
  }
  if (reader.readError()) return Diagnostic{path, 0, "read error"};
  raws.erase(std::remove_if(raws.begin(), raws.end(), [](const Raw& r) { return r.stamps.empty(); }), raws.end());
  if (raws.empty()) {
    std::string message = "no usable rows";
    if (!examples.empty())
      message +=
          " (first problem: line " + std::to_string(examples.front().line) + ": " + examples.front().message + ")";
    return Diagnostic{path, 0, message};
  }

  std::vector<SensorStream> streams;
  for (Raw& raw : raws) {
    MappedSensor& sensor = raw.sensor;
    std::vector<std::string> notes;
    if (sensor.unit.empty()) {
      if (long_format) {
        // The unit given for this kind, else as for a wide file.
        for (const auto& given : format.sensors)
          if (given.kind == sensor.kind) sensor.unit = given.unit;
      }
      if (sensor.unit.empty() && sensorQuantity(sensor.kind) != Quantity::Acceleration) {
        if (auto error = settleUnit(layout, sensor, "")) return *error;
      }
      if (sensor.unit.empty()) {
        const auto unit = accelerationUnit(layout, sensor.kind, raw.values);
        if (!unit) return unit.error();
        sensor.unit = *unit;
        notes.push_back("the " + std::string(sensorKindName(sensor.kind)) + "'s unit is not stated: read as " + *unit +
                        " (its magnitude at rest)");
      }
    }
    const auto conversion = unitConversion(sensor.unit);
    if (!conversion || conversion->quantity != sensorQuantity(sensor.kind)) {
      return layout.problem("unit '" + sensor.unit + "' does not fit the " + std::string(sensorKindName(sensor.kind)));
    }
    const auto scale = timeScale(layout, *time, raw.stamps);
    if (!scale) return scale.error();
    SensorStream stream;
    stream.kind = sensor.kind;
    stream.name = std::string(sensorKindName(stream.kind));
    stream.channel_names = channelsOf(sensor.kind);
    stream.unit = conversion->si_unit;
    stream.provenance.file = path;
    stream.provenance.format = "csv";
    stream.provenance.raw_unit = sensor.unit;
    stream.provenance.notes = std::move(notes);
    stream.provenance.skipped_rows = skipped;
    stream.provenance.skipped_examples = examples;
    for (const auto& [sample, number] : raw.lines) stream.provenance.lines.append(sample, number);
    stream.raw_epoch_s.reserve(raw.stamps.size());
    for (const double t : raw.stamps) stream.raw_epoch_s.push_back(t * *scale);
    stream.values.reserve(raw.values.size());
    for (const double v : raw.values) stream.values.push_back(conversion->scale * v + conversion->offset);
    streams.push_back(std::move(stream));
  }
  if (!unread.empty()) {
    std::string note = "rows of sensors not read:";
    for (const auto& [tag, rows] : unread) note += " '" + tag + "' (" + std::to_string(rows) + ")";
    streams.front().provenance.notes.push_back(note);
  }
  return streams;
}

}  // namespace imutrace
