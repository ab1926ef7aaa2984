#include "imutrace/io/generic_csv.hpp"

#include <algorithm>
#include <array>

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

/// The kind a header label names, by keyword; nothing for other columns.
std::optional<SensorKind> kindOfLabel(const std::string& lower_name) {
  if (lower_name.find("acc") != std::string::npos) return SensorKind::Accelerometer;
  if (lower_name.find("gyr") != std::string::npos) return SensorKind::Gyroscope;
  if (lower_name.find("mag") != std::string::npos) return SensorKind::Magnetometer;
  return std::nullopt;
}

/// 0, 1, 2 for a name ending in x, y, z (after separators); -1 otherwise.
int axisOfLabel(const std::string& lower_name) {
  if (lower_name.empty()) return -1;
  const char last = lower_name.back();
  if (last < 'x' || last > 'z') return -1;
  if (lower_name.size() > 1) {
    const char before = lower_name[lower_name.size() - 2];
    if (before != ' ' && before != '_' && before != '-' && before != '.') return -1;
  }
  return last - 'x';
}

struct Header {
  std::vector<std::string> names;  ///< without units
  std::vector<std::string> units;
};

/// Index of a column given by header name (case-insensitive) or 1-based number.
std::optional<std::size_t> findColumn(const Header& header, std::size_t columns, const std::string& ref) {
  double number = 0;
  if (detail::parseNumber(ref, number) && number >= 1 && number <= static_cast<double>(columns) &&
      number == static_cast<double>(static_cast<std::size_t>(number))) {
    return static_cast<std::size_t>(number) - 1;
  }
  for (std::size_t i = 0; i < header.names.size(); ++i) {
    if (detail::lowercase(header.names[i]) == detail::lowercase(ref)) return i;
  }
  return std::nullopt;
}

struct MappedSensor {
  SensorKind kind;
  std::array<std::size_t, 3> columns;
  UnitConversion conversion;
  std::string raw_unit;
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

  /// A mapping problem, said with what the file looks like.
  [[nodiscard]] Diagnostic problem(const std::string& what) const {
    return {path, header_line,
            what + " (columns: " + std::to_string(columns) + (has_header ? ", header found" : ", no header row") + ")"};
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
  layout.has_header = format.header.value_or(!allNumbers(fields, layout.decimal_comma));
  if (layout.has_header) {
    layout.header_line = line_numbers[0];
    for (const auto f : fields) {
      std::string_view name, unit;
      detail::splitLabelUnit(f, name, unit);
      layout.header.names.emplace_back(name);
      layout.header.units.emplace_back(unit);
    }
  }
  return layout;
}

struct TimeColumn {
  std::size_t column = 0;
  UnitConversion conversion;
};

Expected<TimeColumn> mapTime(const CsvLayout& layout, const GenericCsvFormat& format) {
  TimeColumn time;
  const Header& header = layout.header;
  if (!format.time_column.empty()) {
    const auto found = findColumn(header, layout.columns, format.time_column);
    if (!found) return layout.problem("no time column '" + format.time_column + "'");
    time.column = *found;
  } else if (layout.has_header) {
    const auto it = std::find_if(header.names.begin(), header.names.end(), [](const std::string& n) {
      const std::string l = detail::lowercase(n);
      return l.starts_with("time") || l == "t" || l.starts_with("epoch");
    });
    if (it == header.names.end()) return layout.problem("no time column found: name it, e.g. --time-column 1");
    time.column = static_cast<std::size_t>(it - header.names.begin());
  }
  std::string unit = format.time_unit;
  if (unit.empty()) unit = layout.has_header && !header.units[time.column].empty() ? header.units[time.column] : "s";
  const auto conversion = unitConversion(unit);
  if (!conversion || conversion->quantity != Quantity::Time) {
    return Diagnostic{layout.path, layout.header_line, "unknown time unit '" + unit + "' (expected s, ms, us or ns)"};
  }
  time.conversion = *conversion;
  return time;
}

/// Sensor columns: as given, or found by their header names.
Expected<std::vector<MappedSensor>> mapSensors(const CsvLayout& layout, const GenericCsvFormat& format) {
  std::vector<MappedSensor> sensors;
  const Header& header = layout.header;
  const auto add = [&](SensorKind kind, std::array<std::size_t, 3> cols,
                       std::string unit) -> std::optional<Diagnostic> {
    if (unit.empty() && layout.has_header) unit = header.units[cols[0]];
    const auto conversion = unitConversion(unit);
    const std::string what = std::string(sensorKindName(kind));
    if (unit.empty()) return layout.problem("no unit for the " + what + " columns: give it, e.g. --accel-unit g");
    if (!conversion) return layout.problem("unknown unit '" + unit + "' for the " + what);
    if (conversion->quantity != sensorQuantity(kind)) {
      return layout.problem("unit '" + unit + "' measures " + std::string(quantityName(conversion->quantity)) +
                            ", not what the " + what + " measures");
    }
    sensors.push_back({kind, cols, *conversion, unit});
    return std::nullopt;
  };
  if (!format.sensors.empty()) {
    for (const auto& s : format.sensors) {
      const std::string what = std::string(sensorKindName(s.kind));
      if (s.columns.size() != 3) return layout.problem(what + ": expected three columns");
      std::array<std::size_t, 3> cols{};
      for (std::size_t a = 0; a < 3; ++a) {
        const auto found = findColumn(header, layout.columns, s.columns[a]);
        if (!found) return layout.problem("no column '" + s.columns[a] + "' for the " + what);
        cols[a] = *found;
      }
      if (auto error = add(s.kind, cols, s.unit)) return *error;
    }
  } else if (layout.has_header) {
    for (const SensorKind kind : {SensorKind::Accelerometer, SensorKind::Gyroscope, SensorKind::Magnetometer}) {
      std::array<std::optional<std::size_t>, 3> cols;
      for (std::size_t c = 0; c < layout.columns; ++c) {
        const std::string l = detail::lowercase(header.names[c]);
        const int axis = axisOfLabel(l);
        if (axis >= 0 && kindOfLabel(l) == kind && !cols[static_cast<std::size_t>(axis)]) {
          cols[static_cast<std::size_t>(axis)] = c;
        }
      }
      if (cols[0] && cols[1] && cols[2]) {
        if (auto error = add(kind, {*cols[0], *cols[1], *cols[2]}, "")) return *error;
      }
    }
  }
  if (sensors.empty() && format.sensors.empty() && layout.has_header) {
    // No sensor named: columns called just x, y, z (or "x-axis") tell their kind by their unit.
    std::array<std::optional<std::size_t>, 3> cols;
    for (std::size_t c = 0; c < layout.columns; ++c) {
      std::string l = detail::lowercase(header.names[c]);
      if (l.ends_with("-axis")) l.resize(l.size() - 5);
      if (l.size() == 1 && axisOfLabel(l) >= 0) cols[static_cast<std::size_t>(axisOfLabel(l))] = c;
    }
    const auto conversion = cols[0] ? unitConversion(header.units[*cols[0]]) : std::nullopt;
    for (const SensorKind kind : {SensorKind::Accelerometer, SensorKind::Gyroscope, SensorKind::Magnetometer}) {
      if (cols[0] && cols[1] && cols[2] && conversion && conversion->quantity == sensorQuantity(kind)) {
        if (auto error = add(kind, {*cols[0], *cols[1], *cols[2]}, "")) return *error;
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

}  // namespace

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

  const CsvLayout layout = detectLayout(path, sniff, sniff_numbers, format);
  const auto time = mapTime(layout, format);
  if (!time) return time.error();
  const auto mapped = mapSensors(layout, format);
  if (!mapped) return mapped.error();
  const std::vector<MappedSensor>& sensors = *mapped;
  const std::size_t time_column = time->column;
  const double time_scale = time->conversion.scale;

  std::vector<SensorStream> streams(sensors.size());
  for (std::size_t s = 0; s < sensors.size(); ++s) {
    SensorStream& stream = streams[s];
    stream.kind = sensors[s].kind;
    stream.name = std::string(sensorKindName(stream.kind));
    stream.channel_names = {"x", "y", "z"};
    stream.unit = sensors[s].conversion.si_unit;
    stream.provenance.file = path;
    stream.provenance.format = "csv";
    stream.provenance.raw_unit = sensors[s].raw_unit;
  }
  std::size_t skipped = 0;
  std::vector<Diagnostic> examples;
  const auto skip = [&](std::size_t number, std::string message) {
    if (skipped++ < options.reported_rows) examples.push_back({path, number, std::move(message)});
  };
  const auto parse = [&](std::string_view f, double& v) {
    return layout.decimal_comma ? detail::parseNumberDecimalComma(f, v) : detail::parseNumber(f, v);
  };
  std::vector<std::string_view> fields;
  std::vector<double> row(3 * sensors.size());
  const auto processRow = [&](std::string_view text, std::size_t number) {
    detail::splitFields(text, layout.delimiter, fields);
    if (fields.size() != layout.columns) {
      skip(number, "expected " + std::to_string(layout.columns) + " fields, found " + std::to_string(fields.size()));
      return;
    }
    double t = 0;
    if (!parse(fields[time_column], t)) {
      skip(number, "time is not a number: '" + detail::excerpt(fields[time_column]) + "'");
      return;
    }
    for (std::size_t s = 0; s < sensors.size(); ++s) {
      for (std::size_t a = 0; a < 3; ++a) {
        const std::size_t c = sensors[s].columns[a];
        if (!parse(fields[c], row[3 * s + a])) {
          skip(number,
               "column " + std::to_string(c + 1) + " is not a finite number: '" + detail::excerpt(fields[c]) + "'");
          return;
        }
      }
    }
    for (std::size_t s = 0; s < sensors.size(); ++s) {
      SensorStream& stream = streams[s];
      stream.provenance.lines.append(stream.raw_epoch_s.size(), static_cast<std::uint32_t>(number));
      stream.raw_epoch_s.push_back(t * time_scale);
      for (std::size_t a = 0; a < 3; ++a) {
        stream.values.push_back(sensors[s].conversion.scale * row[3 * s + a] + sensors[s].conversion.offset);
      }
    }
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
  if (streams.front().raw_epoch_s.empty()) {
    std::string message = "no usable rows";
    if (!examples.empty())
      message +=
          " (first problem: line " + std::to_string(examples.front().line) + ": " + examples.front().message + ")";
    return Diagnostic{path, 0, message};
  }
  for (auto& stream : streams) {
    stream.provenance.skipped_rows = skipped;
    stream.provenance.skipped_examples = examples;
  }
  return streams;
}

}  // namespace imutrace
