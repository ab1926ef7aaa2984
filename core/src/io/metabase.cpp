#include "imutrace/io/metabase.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "line_reader.hpp"
#include "text_fields.hpp"

namespace imutrace {
namespace {

bool isDigits(std::string_view s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string_view::npos;
}

/// "2019-09-14T13.41.43.335": MetaBase's start time in file names.
bool isStartTime(std::string_view s) {
  return s.size() == 23 && s[4] == '-' && s[7] == '-' && s[10] == 'T' && s[13] == '.' && s[16] == '.' && s[19] == '.' &&
         isDigits(s.substr(0, 4)) && isDigits(s.substr(20, 3));
}

bool isMacAddress(std::string_view s) {
  return s.size() == 12 && s.find_first_not_of("0123456789ABCDEFabcdef") == std::string_view::npos;
}

std::string kebabCase(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == ' ' || c == '_' || c == '-') {
      if (!out.empty() && out.back() != '-') out += '-';
    } else if (c >= 'A' && c <= 'Z') {
      if (i > 0 && !out.empty() && out.back() != '-' && !(s[i - 1] >= 'A' && s[i - 1] <= 'Z')) out += '-';
      out += static_cast<char>(c - 'A' + 'a');
    } else {
      out += c;
    }
  }
  return out;
}

constexpr std::size_t kMaxValueColumns = 8;

}  // namespace

SensorKind MetaBaseFileName::kind() const {
  return sensorKindOfLabel(sensor).value_or(SensorKind::Other);
}

std::string MetaBaseFileName::streamName() const {
  const SensorKind k = kind();
  return k == SensorKind::Other ? kebabCase(sensor) : std::string(sensorKindName(k));
}

namespace {

bool isFirmware(std::string_view s) {
  return !s.empty() && s.find_first_not_of("0123456789.") == std::string_view::npos && isDigits(s.substr(0, 1));
}

/// Board names MetaBase writes before the start time when several boards record together.
bool looksLikeBoard(std::string_view s) {
  const std::string l = detail::lowercase(s);
  for (const char* prefix : {"metawear", "metamotion", "metatracker", "metaenvironment", "mms", "mmr", "mmc"})
    if (l.starts_with(prefix)) return true;
  return false;
}

}  // namespace

std::optional<MetaBaseFileName> parseMetaBaseFileName(std::string_view name) {
  if (name.size() < 4 || detail::lowercase(name.substr(name.size() - 4)) != ".csv") return std::nullopt;
  name.remove_suffix(4);
  std::vector<std::string_view> tokens;
  for (std::size_t at = 0;;) {
    const std::size_t next = name.find('_', at);
    tokens.push_back(name.substr(at, next == std::string_view::npos ? std::string_view::npos : next - at));
    if (next == std::string_view::npos) break;
    at = next + 1;
  }
  // START_MAC, the last such pair: before it LABEL[_DEVICE], after it SENSOR[_RATEHz][_FIRMWARE].
  std::size_t start = tokens.size();
  for (std::size_t i = tokens.size(); i-- > 0;) {
    if (i + 2 < tokens.size() && isStartTime(tokens[i]) && isMacAddress(tokens[i + 1])) {
      start = i;
      break;
    }
  }
  if (start == tokens.size()) return std::nullopt;
  MetaBaseFileName out;
  std::size_t k = start + 2;
  out.sensor = std::string(detail::trim(tokens[k++]));
  if (out.sensor.empty()) return std::nullopt;
  if (k < tokens.size() && tokens[k].ends_with("Hz")) {
    const std::string_view rate = tokens[k].substr(0, tokens[k].size() - 2);
    if (!detail::parseNumber(rate, out.rate_hz) || out.rate_hz <= 0) return std::nullopt;
    ++k;
  }
  if (k < tokens.size() && isFirmware(tokens[k])) out.firmware = std::string(tokens[k++]);
  if (k != tokens.size()) return std::nullopt;
  // The classic scheme (with a rate) always names the device; the others only when several
  // boards record together.
  std::size_t label_end = start;
  if (start > 0 && (out.rate_hz > 0 || (start > 1 && looksLikeBoard(tokens[start - 1])))) {
    out.device_name = std::string(detail::trim(tokens[start - 1]));
    label_end = start - 1;
  }
  std::string label;
  for (std::size_t i = 0; i < label_end; ++i) label += (i > 0 ? "_" : "") + std::string(tokens[i]);
  out.label = std::string(detail::trim(label));
  out.start_local = std::string(tokens[start]);
  out.device_address = std::string(tokens[start + 1]);
  return out;
}

bool isMetaBaseHeader(std::string_view first_line) {
  if (first_line.substr(0, 3) == "\xEF\xBB\xBF") first_line.remove_prefix(3);
  return first_line.starts_with("epoch (ms),") || first_line.starts_with("epoc (ms),");
}

namespace {

/// A stream described by a MetaBase header and file name, before its rows are read.
struct HeaderLayout {
  SensorStream stream;  ///< kind, name, channels, unit and provenance filled; no samples
  std::vector<std::string> column_labels;
  double scale = 1.0, offset = 0.0;  ///< file unit to SI
};

/// The kind of a renamed export, from its columns: a quaternion's w x y z numbers, Euler angles'
/// pitch, or the raw sensor its unit measures (an acceleration is taken for the accelerometer:
/// a renamed linear acceleration or gravity cannot be told from it by the header).
SensorKind renamedKind(const std::optional<UnitConversion>& unit, const std::vector<std::string>& channels) {
  if (!unit) return SensorKind::Other;
  if (unit->quantity == Quantity::Dimensionless && channels.size() == 4 && channels[0] == "w")
    return SensorKind::OrientationQuaternion;
  if (unit->quantity == Quantity::Angle && !channels.empty() && channels[0] == "pitch") return SensorKind::EulerAngles;
  for (const SensorKind k : {SensorKind::Accelerometer, SensorKind::Gyroscope, SensorKind::Magnetometer,
                             SensorKind::Pressure, SensorKind::Temperature}) {
    if (sensorQuantity(k) == unit->quantity) return k;
  }
  return SensorKind::Other;
}

Expected<HeaderLayout> readHeader(const std::string& path, std::string_view header_line) {
  constexpr const char* kExpected =
      "expected a MetaBase header 'epoch (ms),time (...),elapsed (s),<columns with units>'";
  if (!isMetaBaseHeader(header_line)) {
    return Diagnostic{path, 1, std::string(kExpected) + ", found '" + detail::excerpt(header_line) + "'"};
  }
  std::vector<std::string_view> header;
  detail::splitFields(header_line, ',', header);
  if (header.size() < 4 || header.size() > 3 + kMaxValueColumns) {
    return Diagnostic{path, 1, std::string(kExpected) + ", found " + std::to_string(header.size()) + " columns"};
  }
  HeaderLayout layout;
  SensorStream& stream = layout.stream;
  for (const auto label : header) layout.column_labels.emplace_back(label);
  std::string raw_unit;
  for (std::size_t c = 3; c < header.size(); ++c) {
    std::string_view channel, unit;
    detail::splitLabelUnit(header[c], channel, unit);
    if (c == 3) raw_unit = std::string(unit);
    if (unit != raw_unit) {
      return Diagnostic{path, 1, "columns in different units ('" + raw_unit + "' and '" + std::string(unit) + "')"};
    }
    if (channel.ends_with("-axis")) channel.remove_suffix(5);
    stream.channel_names.emplace_back(channel);
  }

  const auto name = parseMetaBaseFileName(std::filesystem::path(path).filename().string());
  const auto conversion = unitConversion(raw_unit);
  stream.kind = name ? name->kind() : renamedKind(conversion, stream.channel_names);
  stream.name = name ? name->streamName() : std::string(sensorKindName(stream.kind));
  stream.unit = raw_unit;  // kept as written for other kinds of stream
  if (stream.kind != SensorKind::Other) {
    if (!conversion) {
      return Diagnostic{path, 1,
                        "unknown unit '" + raw_unit + "' for the " + std::string(sensorKindName(stream.kind)) +
                            " (known: g, m/s^2, deg/s, rad/s, T, uT, Pa, hPa, C, K, deg, number and others)"};
    }
    if (conversion->quantity != sensorQuantity(stream.kind)) {
      return Diagnostic{path, 1,
                        "unit '" + raw_unit + "' measures " + std::string(quantityName(conversion->quantity)) +
                            ", not what the " + std::string(sensorKindName(stream.kind)) + " measures"};
    }
    layout.scale = conversion->scale;
    layout.offset = conversion->offset;
    stream.unit = conversion->si_unit;
  }

  StreamProvenance& prov = stream.provenance;
  prov.file = path;
  prov.format = "metabase";
  prov.raw_unit = raw_unit;
  if (name) {
    prov.device_address = name->device_address;
    prov.firmware = name->firmware;
    prov.session = name->label;
    prov.session_start = name->start_local;
    prov.nominal_rate_hz = name->rate_hz;
  }
  return layout;
}

}  // namespace

namespace {

/// The common row, read without splitting it: a plain-decimal epoch, two fields skipped (local
/// time, elapsed), then `channels` plain decimals and nothing more. False for anything else,
/// which the general path then reads or reports.
bool parseRowFast(std::string_view text, std::size_t channels, double& epoch_ms, double* values) {
  const char* p = text.data();
  const char* const end = p + text.size();
  const auto fieldEnd = [&]() {
    const auto* comma = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
    return comma != nullptr ? comma : end;
  };
  const auto number = [&](double& out) {
    const char* stop = fieldEnd();
    if (!detail::parsePlainDecimal(std::string_view(p, static_cast<std::size_t>(stop - p)), out)) return false;
    p = stop == end ? end : stop + 1;
    return stop != end;  // more fields follow
  };
  if (!number(epoch_ms)) return false;
  for (int skipped = 0; skipped < 2; ++skipped) {
    const char* stop = fieldEnd();
    if (stop == end) return false;
    p = stop + 1;
  }
  for (std::size_t c = 0; c + 1 < channels; ++c)
    if (!number(values[c])) return false;
  const char* stop = fieldEnd();
  return stop == end &&
         detail::parsePlainDecimal(std::string_view(p, static_cast<std::size_t>(end - p)), values[channels - 1]);
}

}  // namespace

bool fileHasMetaBaseHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string start(64, '\0');
  in.read(start.data(), static_cast<std::streamsize>(start.size()));
  start.resize(static_cast<std::size_t>(in.gcount()));
  return isMetaBaseHeader(start);
}

Expected<SensorStream> readMetaBaseCsv(const std::string& path, const ImportOptions& options) {
  auto opened = detail::LineReader::open(path);
  if (!opened) return opened.error();
  detail::LineReader& reader = *opened;
  detail::LineReader::Line line;
  if (!reader.next(line)) return Diagnostic{path, 0, "empty file: expected a MetaBase CSV header"};
  auto layout = readHeader(path, line.too_long ? std::string_view("(a line over 1 MiB)") : line.text);
  if (!layout) return layout.error();
  SensorStream stream = std::move(layout->stream);
  StreamProvenance& prov = stream.provenance;
  const double scale = layout->scale, offset = layout->offset;

  const std::size_t columns = layout->column_labels.size();
  const std::size_t channels = columns - 3;
  // Reserve for the shortest plausible rows: untouched reserved pages cost no memory, while
  // growing by copies would touch every page several times.
  std::error_code size_error;
  const auto file_bytes = std::filesystem::file_size(path, size_error);
  const std::size_t max_rows = size_error ? 0 : static_cast<std::size_t>(file_bytes / (4 * columns + 8));
  stream.raw_epoch_s.reserve(max_rows);
  stream.values.reserve(max_rows * channels);
  std::array<std::string_view, 3 + kMaxValueColumns + 1> fields;
  double epoch_ms = 0;
  double row[kMaxValueColumns];  // the values of the row being read, in file units
  const auto skip = [&](std::size_t line_number, std::string message) {
    if (prov.skipped_rows++ < options.reported_rows)
      prov.skipped_examples.push_back({path, line_number, std::move(message)});
  };
  const auto keep = [&](std::size_t line_number) {
    prov.lines.append(stream.raw_epoch_s.size(), static_cast<std::uint32_t>(line_number));
    stream.raw_epoch_s.push_back(epoch_ms * 1e-3);
    for (std::size_t c = 0; c < channels; ++c) stream.values.push_back(scale * row[c] + offset);
  };
  while (reader.next(line)) {
    if (line.too_long) {
      skip(line.number, "line longer than " + std::to_string(detail::LineReader::kMaxLineBytes) + " bytes");
      continue;
    }
    const std::string_view text = line.text;
    if (detail::trim(text).empty()) continue;  // blank lines, e.g. at the end
    if (parseRowFast(text, channels, epoch_ms, row)) {
      keep(line.number);
      continue;
    }
    // Anything else: split the row and say what is wrong with it.
    std::size_t found = 0, field_start = 0;
    for (std::size_t i = 0; i <= text.size(); ++i) {
      if (i < text.size() && text[i] != ',') continue;
      if (found < fields.size()) fields[found] = text.substr(field_start, i - field_start);
      ++found;
      field_start = i + 1;
    }
    if (found != columns) {
      skip(line.number, "expected " + std::to_string(columns) + " fields, found " + std::to_string(found));
      continue;
    }
    if (!detail::parseNumber(fields[0], epoch_ms)) {
      skip(line.number, "epoch (ms) is not a number: '" + detail::excerpt(fields[0]) + "'");
      continue;
    }
    bool good = true;
    for (std::size_t c = 0; c < channels && good; ++c) {
      good = detail::parseNumber(fields[3 + c], row[c]);
      if (!good) {
        skip(line.number, "column '" + layout->column_labels[3 + c] + "' is not a finite number: '" +
                              detail::excerpt(fields[3 + c]) + "'");
      }
    }
    if (good) keep(line.number);
  }
  if (reader.readError()) return Diagnostic{path, 0, "read error"};
  if (stream.raw_epoch_s.empty()) {
    std::string message = "no usable rows";
    if (!prov.skipped_examples.empty()) {
      message += " (" + std::to_string(prov.skipped_rows) + " skipped; first: line " +
                 std::to_string(prov.skipped_examples.front().line) + ": " + prov.skipped_examples.front().message +
                 ")";
    }
    return Diagnostic{path, 0, message};
  }
  return stream;
}

namespace {

/// "2026-01-01T00:00:08.123" (Android) or "2026-01-01T00.00.08.123" (iOS) for an epoch in ms, in
/// UTC (MetaBase writes local time; the offset in its header is often wrong anyway).
std::string localTime(long long epoch_ms, MetaBaseHeaderStyle style) {
  using namespace std::chrono;
  const sys_time<milliseconds> t{milliseconds(epoch_ms)};
  const auto day = floor<days>(t);
  const year_month_day ymd{day};
  const hh_mm_ss hms{t - day};
  const char* pattern = style == MetaBaseHeaderStyle::Ios ? "%04d-%02u-%02uT%02lld.%02lld.%02lld.%03lld"
                                                          : "%04d-%02u-%02uT%02lld:%02lld:%02lld.%03lld";
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, pattern, static_cast<int>(ymd.year()), static_cast<unsigned>(ymd.month()),
                static_cast<unsigned>(ymd.day()), static_cast<long long>(hms.hours().count()),
                static_cast<long long>(hms.minutes().count()), static_cast<long long>(hms.seconds().count()),
                static_cast<long long>(hms.subseconds().count()));
  return buffer;
}

}  // namespace

std::string metabaseCsvText(std::span<const double> epochs_s, std::span<const double> values_si,
                            const std::vector<MetaBaseColumn>& columns, MetaBaseHeaderStyle style) {
  const bool ios = style == MetaBaseHeaderStyle::Ios;
  std::string out = ios ? "epoc (ms),timestamp (+0000),elapsed (s)" : "epoch (ms),time (+00:00),elapsed (s)";
  for (const MetaBaseColumn& c : columns) out += "," + c.label;
  out += "\n";
  if (epochs_s.empty()) return out;
  const std::size_t n = columns.size();
  char cell[96];
  const long long first = std::llround(epochs_s.front() * 1e3);
  for (std::size_t i = 0; i < epochs_s.size(); ++i) {
    const long long epoch = std::llround(epochs_s[i] * 1e3);
    int length = std::snprintf(cell, sizeof cell, "%lld,%s,%.3f", epoch, localTime(epoch, style).c_str(),
                               static_cast<double>(epoch - first) * 1e-3);
    out.append(cell, static_cast<std::size_t>(length));
    for (std::size_t c = 0; c < n; ++c) {
      length =
          std::snprintf(cell, sizeof cell, ",%.*f", columns[c].decimals, columns[c].from_si * values_si[i * n + c]);
      out.append(cell, static_cast<std::size_t>(length));
    }
    out += '\n';
  }
  return out;
}

std::string metabaseFileName(const MetaBaseFileName& name) {
  std::string out = name.label;
  if (!name.device_name.empty()) out += (out.empty() ? "" : "_") + name.device_name;
  out += "_" + name.start_local + "_" + name.device_address + "_" + name.sensor;
  if (name.rate_hz > 0) {
    char rate[32];
    std::snprintf(rate, sizeof rate, "_%.3fHz", name.rate_hz);
    out += rate;
  }
  if (!name.firmware.empty()) out += "_" + name.firmware;
  return out + ".csv";
}

}  // namespace imutrace
