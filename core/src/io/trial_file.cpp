#include "imutrace/io/trial_file.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "imutrace/calib/calibration.hpp"
#include "imutrace/io/atomic_file.hpp"
#include "imutrace/io/calibration_file.hpp"
#include "imutrace/io/json_access.hpp"
#include "imutrace/io/metabase.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace imutrace {
namespace {

struct Reader {
  const std::string& text;
  std::string file;

  Diagnostic error(const std::string& key_path, const std::string& expected) const {
    const std::string last = key_path.substr(key_path.find_last_of('.') + 1);
    return {file, lineOfKey(text, last), key_path + ": expected " + expected};
  }
};

std::optional<Eigen::Vector3d> vector3(const json& j) {
  if (!j.is_array() || j.size() != 3) return std::nullopt;
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!j[static_cast<std::size_t>(i)].is_number()) return std::nullopt;
    v[i] = j[static_cast<std::size_t>(i)].get<double>();
  }
  return v;
}

std::optional<Diagnostic> readSensor(const Reader& r, const std::string& name, const json& j, const fs::path& folder,
                                     SensorSource& out) {
  const std::string key = "sensors." + name;
  out.name = name;
  if (j.is_string()) {
    out.file = folder / j.get<std::string>();
    return std::nullopt;
  }
  if (!j.is_object() || !j.contains("file") || !j["file"].is_string()) {
    return r.error(key, "a file name, or an object with \"file\" and the CSV's columns");
  }
  out.file = folder / j["file"].get<std::string>();
  if (memberOr<std::string>(j, "format", "csv") != "csv") return r.error(key + ".format", "\"csv\"");
  const auto kind = sensorKindFromName(name);
  if (!kind || sensorQuantity(*kind) == Quantity::Pressure || sensorQuantity(*kind) == Quantity::Temperature) {
    return r.error(key,
                   "a MetaBase file name: generic CSV columns are read for three-axis sensors (accelerometer, "
                   "gyroscope, magnetometer, the fusion's) and orientations (quaternion, euler-angles)");
  }
  const std::size_t column_count = csvColumnsOf(*kind);
  GenericCsvFormat format;
  if (j.contains("delimiter")) {
    const auto d = j["delimiter"];
    if (!d.is_string() || d.get<std::string>().size() != 1) return r.error(key + ".delimiter", "one character");
    format.delimiter = d.get<std::string>()[0];
  }
  if (j.contains("decimal_comma")) {
    if (!j["decimal_comma"].is_boolean()) return r.error(key + ".decimal_comma", "true or false");
    format.decimal_comma = j["decimal_comma"].get<bool>();
  }
  if (j.contains("header")) {
    if (!j["header"].is_boolean()) return r.error(key + ".header", "true or false");
    format.header = j["header"].get<bool>();
  }
  const auto text = [&](const char* field, std::string& target) -> std::optional<Diagnostic> {
    if (!j.contains(field)) return std::nullopt;
    if (j[field].is_number_integer()) {
      target = std::to_string(j[field].get<long long>());
    } else if (j[field].is_string()) {
      target = j[field].get<std::string>();
    } else {
      return r.error(key + "." + field, "a string");
    }
    return std::nullopt;
  };
  CsvSensorColumns columns;
  columns.kind = *kind;
  for (const auto& [field, target] :
       {std::pair{"time_column", &format.time_column}, std::pair{"time_unit", &format.time_unit},
        std::pair{"unit", &columns.unit}, std::pair{"sensor_column", &format.sensor_column}}) {
    if (auto e = text(field, *target)) return e;
  }
  if (j.contains("columns")) {
    const auto& c = j["columns"];
    const std::string expected = std::to_string(column_count) + " column names or numbers (" +
                                 (column_count == 4 ? "w, x, y, z" : "x, y, z") + ")";
    if (!c.is_array() || c.size() != column_count) return r.error(key + ".columns", expected);
    for (const auto& col : c) {
      if (col.is_number_integer()) {
        columns.columns.push_back(std::to_string(col.get<long long>()));
      } else if (col.is_string()) {
        columns.columns.push_back(col.get<std::string>());
      } else {
        return r.error(key + ".columns", expected);
      }
    }
    format.sensors.push_back(columns);
  } else if (!format.sensor_column.empty()) {
    format.sensors.push_back(columns);  // a long format: the unit of this sensor's rows
  }
  out.csv = format;
  return std::nullopt;
}

std::string relativeTo(const fs::path& file, const fs::path& folder) {
  const fs::path relative = file.lexically_relative(folder);
  return (relative.empty() ? file : relative).generic_string();
}

}  // namespace

Expected<TrialFile> parseTrialFile(const std::string& text, const fs::path& location) {
  const std::string file = location.string();
  TrialFile trial;
  trial.location = fs::absolute(location).lexically_normal();
  const fs::path folder = trial.location.parent_path();
  auto parsed = parseJson(text, file);
  if (!parsed) return parsed.error();
  trial.document = std::move(*parsed);
  const Reader r{text, file};
  const json& doc = trial.document;
  if (!doc.is_object()) return Diagnostic{file, 1, "expected a JSON object with \"format\": \"imutrace-trial\""};
  if (memberOr<std::string>(doc, "format", "") != "imutrace-trial") return r.error("format", "\"imutrace-trial\"");
  if (!doc.contains("version") || !doc["version"].is_number_integer() || doc["version"].get<int>() < 1) {
    return r.error("version", "a version number (1)");
  }
  if (const int version = doc["version"].get<int>(); version > kTrialFileVersion) {
    return Diagnostic{file, lineOfKey(text, "version"),
                      "version " + std::to_string(version) + " is newer than this imutrace reads (" +
                          std::to_string(kTrialFileVersion) + "); update imutrace to open it"};
  }
  if (!doc.contains("sensors") || !doc["sensors"].is_object() || doc["sensors"].empty()) {
    return r.error("sensors", "an object naming at least the accelerometer's file");
  }
  if (!doc["sensors"].contains("accelerometer") && !doc["sensors"].contains("corrected-acceleration")) {
    // Its first row is time 0 of the trial (conventions.hpp).
    return Diagnostic{file, lineOfKey(text, "sensors"),
                      "sensors: no accelerometer (required; a fusion recording's corrected-acceleration does too)"};
  }
  for (const auto& [name, value] : doc["sensors"].items()) {
    SensorSource source;
    if (auto e = readSensor(r, name, value, folder, source)) return *e;
    trial.sensors.push_back(std::move(source));
  }
  if (doc.contains("calibration")) {
    if (!doc["calibration"].is_string()) return r.error("calibration", "the calibration file's name");
    trial.calibration = folder / doc["calibration"].get<std::string>();
  }
  if (doc.contains("calibrations")) {
    if (!doc["calibrations"].is_string())
      return r.error("calibrations", "a folder of calibration files, searched for the recording's board");
    trial.calibrations_folder = (folder / doc["calibrations"].get<std::string>()).lexically_normal();
  }
  if (doc.contains("noise")) {
    if (!doc["noise"].is_string()) return r.error("noise", "the noise file's name (from imutrace-cli allan)");
    trial.noise = folder / doc["noise"].get<std::string>();
  }
  if (doc.contains("imu_mass_kg")) {
    if (!doc["imu_mass_kg"].is_number() || doc["imu_mass_kg"].get<double>() <= 0)
      return r.error("imu_mass_kg", "the IMU's mass in kilograms, > 0");
    trial.imu_mass_kg = doc["imu_mass_kg"].get<double>();
  }
  if (doc.contains("path")) {
    const json& p = doc["path"];
    if (!p.is_object()) return r.error("path", "an object with direction, length_m, inner_diameter_m, exit_at_end");
    PathSpec path;
    if (p.contains("direction")) {
      const auto d = vector3(p["direction"]);
      if (!d || d->norm() < 1e-9) return r.error("path.direction", "three numbers, not all zero (global frame, Z up)");
      path.direction_global = d->normalized();
    }
    for (const auto& [key, target] :
         {std::pair{"length_m", &path.length_m}, std::pair{"inner_diameter_m", &path.inner_diameter_m},
          std::pair{"axis_tolerance_m", &path.axis_tolerance_m}}) {
      if (!p.contains(key)) continue;
      if (!p[key].is_number() || p[key].get<double>() < 0)
        return r.error(std::string("path.") + key, "a length in metres, >= 0");
      *target = p[key].get<double>();
    }
    if (p.contains("exit_at_end")) {
      if (!p["exit_at_end"].is_boolean()) return r.error("path.exit_at_end", "true or false");
      path.exit_at_end = p["exit_at_end"].get<bool>();
    }
    trial.path = path;
  }
  if (doc.contains("landmarks")) {
    const json& l = doc["landmarks"];
    constexpr const char* kExpected =
        "an object with \"distances_m\": [numbers], or \"reference_run\": {\"trial\", \"speed_mps\", \"start_m\"}";
    if (!l.is_object() || (!l.contains("distances_m") && !l.contains("reference_run")))
      return r.error("landmarks", kExpected);
    if (l.contains("distances_m")) {
      if (!l["distances_m"].is_array()) return r.error("landmarks", kExpected);
      for (const auto& d : l["distances_m"]) {
        if (!d.is_number()) return r.error("distances_m", "numbers (metres along the path)");
        trial.landmark_distances_m.push_back(d.get<double>());
      }
    }
    if (l.contains("reference_run")) {
      const json& run = l["reference_run"];
      if (!run.is_object() || !run.contains("trial") || !run["trial"].is_string() || !run.contains("speed_mps") ||
          !run["speed_mps"].is_number() || run["speed_mps"].get<double>() <= 0 ||
          (run.contains("start_m") && !run["start_m"].is_number())) {
        return r.error("reference_run", "{\"trial\": its trial file, \"speed_mps\": > 0, \"start_m\": metres}");
      }
      trial.reference_run = ReferenceRun{folder / run["trial"].get<std::string>(), run["speed_mps"].get<double>(),
                                         run.value("start_m", 0.0)};
    }
  }
  if (doc.contains("reference")) {
    const json& ref = doc["reference"];
    if (!ref.is_object()) return r.error("reference", "an object with \"final_position_m\"");
    if (ref.contains("final_position_m")) {
      const auto v = vector3(ref["final_position_m"]);
      if (!v) return r.error("final_position_m", "three numbers (metres, global frame)");
      trial.reference_final_position_m = *v;
    }
  }
  if (doc.contains("phases")) {
    const json& phases = doc["phases"];
    constexpr const char* kExpected =
        "[{\"kind\": \"prior_static\" | \"dynamic\" | \"free_fall\" | \"impact\" | \"posterior_static\" | "
        "\"handling\", \"start_s\", \"end_s\"}, ...] in time order";
    if (!phases.is_array()) return r.error("phases", kExpected);
    for (const auto& entry : phases) {
      if (!entry.is_object() || !entry.contains("kind") || !entry["kind"].is_string() || !entry.contains("start_s") ||
          !entry["start_s"].is_number() || !entry.contains("end_s") || !entry["end_s"].is_number()) {
        return r.error("phases", kExpected);
      }
      const auto kind = phaseKindFromName(entry["kind"].get<std::string>());
      Phase p;
      p.start_s = entry["start_s"].get<double>();
      p.end_s = entry["end_s"].get<double>();
      if (!kind || p.end_s <= p.start_s || (!trial.phases.empty() && p.start_s < trial.phases.back().end_s)) {
        return r.error("phases", kExpected);
      }
      p.kind = *kind;
      p.manual = true;
      trial.phases.push_back(p);
    }
  }
  return trial;
}

Expected<TrialFile> loadTrialFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Diagnostic{path, 0, "cannot open"};
  std::ostringstream text;
  text << in.rdbuf();
  return parseTrialFile(text.str(), path);
}

json sharedUnder(json shared, const json& over) {
  if (!shared.is_object()) shared = json::object();
  for (const auto& [key, value] : over.items()) {
    if (key == "filter" && value.is_object() && shared.contains(key) && shared[key].is_object()) {
      for (const auto& [name, setting] : value.items()) shared[key][name] = setting;
    } else {
      shared[key] = value;
    }
  }
  return shared;
}

Expected<TrialFile> loadTrialFile(const std::string& path, const json& shared) {
  auto own = loadTrialFile(path);  // its own faults, at its own lines
  if (!own || shared.empty()) return own;
  auto merged = parseTrialFile(sharedUnder(shared, own->document).dump(2), path);
  if (!merged) return Diagnostic{path, 0, "with the study's shared keys: " + merged.error().message};
  return merged;
}

std::string serializeTrialFile(const TrialFile& trial, const fs::path& location) {
  const fs::path folder = fs::absolute(location).lexically_normal().parent_path();
  json doc = trial.document.is_object() ? trial.document : json::object();
  doc["format"] = "imutrace-trial";
  doc["version"] = kTrialFileVersion;
  json sensors = json::object();
  for (const auto& s : trial.sensors) {
    const std::string file = relativeTo(s.file, folder);
    if (!s.csv) {
      sensors[s.name] = file;
      continue;
    }
    json entry = doc.contains("sensors") && doc["sensors"].contains(s.name) && doc["sensors"][s.name].is_object()
                     ? doc["sensors"][s.name]
                     : json::object();
    entry["file"] = file;
    entry["format"] = "csv";
    if (s.csv->delimiter != 0) entry["delimiter"] = std::string(1, s.csv->delimiter);
    if (s.csv->decimal_comma) entry["decimal_comma"] = *s.csv->decimal_comma;
    if (s.csv->header) entry["header"] = *s.csv->header;
    if (!s.csv->time_column.empty()) entry["time_column"] = s.csv->time_column;
    if (!s.csv->time_unit.empty()) entry["time_unit"] = s.csv->time_unit;
    if (!s.csv->sensor_column.empty()) entry["sensor_column"] = s.csv->sensor_column;
    if (!s.csv->sensors.empty()) {
      if (!s.csv->sensors.front().columns.empty()) entry["columns"] = s.csv->sensors.front().columns;
      if (!s.csv->sensors.front().unit.empty()) entry["unit"] = s.csv->sensors.front().unit;
    }
    sensors[s.name] = entry;
  }
  doc["sensors"] = sensors;
  if (trial.calibration) doc["calibration"] = relativeTo(*trial.calibration, folder);
  if (trial.calibrations_folder) doc["calibrations"] = relativeTo(*trial.calibrations_folder, folder);
  if (trial.noise) doc["noise"] = relativeTo(*trial.noise, folder);
  if (trial.imu_mass_kg) doc["imu_mass_kg"] = *trial.imu_mass_kg;
  if (trial.path) {
    json& p = doc["path"];
    const Eigen::Vector3d& d = trial.path->direction_global;
    p["direction"] = {d.x(), d.y(), d.z()};
    p["length_m"] = trial.path->length_m;
    p["inner_diameter_m"] = trial.path->inner_diameter_m;
    if (trial.path->axis_tolerance_m > 0) p["axis_tolerance_m"] = trial.path->axis_tolerance_m;
    p["exit_at_end"] = trial.path->exit_at_end;
  }
  // The landmarks as they are now: a list or a reference run taken away leaves the file too
  // (other keys under "landmarks" are kept).
  if (doc.contains("landmarks") && doc["landmarks"].is_object()) {
    doc["landmarks"].erase("distances_m");
    doc["landmarks"].erase("reference_run");
  }
  if (!trial.landmark_distances_m.empty()) doc["landmarks"]["distances_m"] = trial.landmark_distances_m;
  if (trial.reference_run) {
    doc["landmarks"]["reference_run"] = {{"trial", relativeTo(trial.reference_run->trial, folder)},
                                         {"speed_mps", trial.reference_run->speed_mps},
                                         {"start_m", trial.reference_run->start_m}};
  }
  if (doc.contains("landmarks") && doc["landmarks"].is_object() && doc["landmarks"].empty()) doc.erase("landmarks");
  if (trial.reference_final_position_m) {
    const Eigen::Vector3d& v = *trial.reference_final_position_m;
    doc["reference"]["final_position_m"] = {v.x(), v.y(), v.z()};
  }
  if (!trial.phases.empty()) {
    json phases = json::array();
    for (const Phase& p : trial.phases) {
      phases.push_back({{"kind", std::string(phaseKindName(p.kind))}, {"start_s", p.start_s}, {"end_s", p.end_s}});
    }
    doc["phases"] = phases;
  } else {
    doc.erase("phases");  // back to detection
  }
  return doc.dump(2) + "\n";
}

std::optional<Diagnostic> saveTrialFile(const TrialFile& trial, const fs::path& location) {
  return writeFileKeepingBackup(location.string(), serializeTrialFile(trial, location));
}

TrialFile trialFileOf(const Trial& trial) {
  TrialFile file;
  file.document = {{"format", "imutrace-trial"}, {"version", kTrialFileVersion}};
  for (const SensorStream& s : trial.streams) {
    if (s.provenance.format != "metabase") continue;
    file.sensors.push_back({s.name, fs::absolute(s.provenance.file), std::nullopt});
  }
  if (!trial.calibration.empty()) file.calibration = fs::absolute(trial.calibration);
  return file;
}

Expected<Trial> importTrial(const TrialFile& trial, const ImportOptions& options) {
  const std::string file = trial.location.string();
  std::vector<SensorStream> streams;
  for (const auto& source : trial.sensors) {
    std::error_code ec;
    if (!fs::is_regular_file(source.file, ec)) {
      return Diagnostic{file, 0, "sensors." + source.name + ": no such file " + source.file.string()};
    }
    if (!source.csv && fileHasMetaBaseHeader(source.file.string())) {
      auto stream = readMetaBaseCsv(source.file.string(), options);
      if (!stream) return stream.error();
      if (stream->name != source.name) {
        return Diagnostic{
            file, 0, "sensors." + source.name + ": " + source.file.string() + " holds a " + stream->name + " stream"};
      }
      streams.push_back(std::move(*stream));
      continue;
    }
    auto read = readGenericCsv(source.file.string(), source.csv.value_or(GenericCsvFormat{}), options);
    if (!read) return read.error();
    const auto it = std::find_if(read->begin(), read->end(), [&](const auto& s) { return s.name == source.name; });
    if (it == read->end()) {
      return Diagnostic{file, 0,
                        "sensors." + source.name + ": no " + source.name + " columns found in " + source.file.string() +
                            "; map them with \"columns\" and \"unit\""};
    }
    streams.push_back(std::move(*it));
  }
  // "trial.json" says little: then the folder names the trial.
  // A folder's trial.json is named by its folder; a recording's of a folder of several,
  // NAME.trial.json (the workbench's proposal), by NAME.
  std::string stem = trial.location.stem().string();
  if (stem.ends_with(".trial")) stem.resize(stem.size() - 6);
  auto assembled = assembleTrial(stem == "trial" ? trial.location.parent_path().filename().string() : stem,
                                 std::move(streams), options);
  if (!assembled) return assembled;
  if (!trial.calibration) {
    // A folder of calibrations, searched for the board: the trial file's, else the importer's.
    const fs::path folder = trial.calibrations_folder ? *trial.calibrations_folder : options.calibrations_folder;
    if (!folder.empty()) applyBoardCalibration(*assembled, folder);
    return assembled;
  }
  const auto calibration = loadCalibration(trial.calibration->string());
  if (!calibration) return calibration.error();
  applyCalibration(*calibration, *assembled);
  assembled->calibration = trial.calibration->string();
  return assembled;
}

}  // namespace imutrace
