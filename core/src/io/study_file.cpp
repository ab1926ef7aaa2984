#include "imutrace/io/study_file.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <optional>
#include <sstream>

#include "imutrace/io/json_access.hpp"
#include "imutrace/io/trial_file.hpp"
#include "imutrace/nav/device_models.hpp"
#include "imutrace/nav/filter_settings.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace imutrace {
namespace {

constexpr std::array<const char*, 8> kSharedKeys = {"calibration", "calibrations", "noise",     "device",
                                                    "filter",      "path",         "landmarks", "imu_mass_kg"};

/// A "shared" object checked, its file names made absolute against the study's folder.
Expected<json> sharedOf(const json& object, const std::string& where, const std::string& text, const fs::path& folder) {
  if (!object.is_object())
    return Diagnostic{where, lineOfKey(text, "shared"), "shared: expected an object of trial-file keys"};
  json out = object;
  for (const auto& [key, value] : object.items()) {
    if (std::find(kSharedKeys.begin(), kSharedKeys.end(), key) == kSharedKeys.end()) {
      return Diagnostic{where, lineOfKey(text, key),
                        "shared: \"" + key +
                            "\" is not shared by a study's trials (calibration, calibrations, noise, device, filter, "
                            "path, landmarks, imu_mass_kg; sensors, phases and reference are each trial's own)"};
    }
  }
  // The settings are checked here, where the study file can be named, not at every trial.
  nav::FilterSettings probe;
  if (out.contains("device")) {
    if (!out["device"].is_string())
      return Diagnostic{where, lineOfKey(text, "device"), "device: expected the device's name, e.g. \"mpu6050\""};
    if (auto error = nav::applyDevice(probe, out["device"].get<std::string>(), where))
      return Diagnostic{where, lineOfKey(text, "device"), error->message};
  }
  if (out.contains("filter")) {
    if (auto error = nav::applyJson(probe, out["filter"], where + ": shared.filter"))
      return Diagnostic{where, lineOfKey(text, "filter"), error->message};
  }
  for (const char* key : {"calibration", "calibrations", "noise"}) {
    if (!out.contains(key)) continue;
    if (!out[key].is_string())
      return Diagnostic{where, lineOfKey(text, key), std::string(key) + ": expected a file name"};
    out[key] = (folder / out[key].get<std::string>()).lexically_normal().string();
  }
  if (out.contains("landmarks") && out["landmarks"].is_object() && out["landmarks"].contains("reference_run")) {
    json& run = out["landmarks"]["reference_run"];
    if (!run.is_object() || !run.contains("trial") || !run["trial"].is_string())
      return Diagnostic{where, lineOfKey(text, "reference_run"),
                        "landmarks.reference_run.trial: expected a trial file"};
    run["trial"] = (folder / run["trial"].get<std::string>()).lexically_normal().string();
  }
  return out;
}

}  // namespace

std::vector<std::string> studyTrialFiles(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (!fs::is_directory(input, ec)) {
      files.push_back(input);
      continue;
    }
    // Folders it may not read are passed over (increment with an error code never throws).
    std::vector<std::string> found;
    for (fs::recursive_directory_iterator it(input, fs::directory_options::skip_permission_denied, ec), end;
         !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (it->is_regular_file(ec) && (name == "trial.json" || name.ends_with(".trial.json")))
        found.push_back(it->path().string());
    }
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

Expected<StudyFile> parseStudyFile(const std::string& text, const fs::path& location) {
  const std::string where = location.string();
  auto parsed = parseJson(text, where);
  if (!parsed) return parsed.error();
  const json& doc = *parsed;
  if (!doc.is_object() || memberOr<std::string>(doc, "format", "") != "imutrace-study")
    return Diagnostic{where, lineOfKey(text, "format"), "format: expected \"imutrace-study\""};
  if (!doc.contains("version") || !doc["version"].is_number_integer() || doc["version"].get<int>() < 1)
    return Diagnostic{where, lineOfKey(text, "version"), "version: expected a version number (1)"};
  if (const int version = doc["version"].get<int>(); version > kStudyFileVersion) {
    return Diagnostic{where, lineOfKey(text, "version"),
                      "version " + std::to_string(version) + " is newer than this imutrace reads (" +
                          std::to_string(kStudyFileVersion) + "); update imutrace to open it"};
  }
  StudyFile study;
  study.location = fs::absolute(location).lexically_normal();
  const fs::path folder = study.location.parent_path();
  const auto name = memberOr<std::string>(doc, "name", study.location.stem().string());
  if (!name) return Diagnostic{where, lineOfKey(text, "name"), "name: expected a string"};
  study.name = *name;
  json shared = json::object();
  if (doc.contains("shared")) {
    auto s = sharedOf(doc["shared"], where, text, folder);
    if (!s) return s.error();
    shared = std::move(*s);
  }
  constexpr const char* kGroups =
      "\"groups\": [{\"name\", \"trials\": [trial files or folders], \"shared\": {...}}, ...], or \"trials\" alone";
  json groups;
  if (doc.contains("groups") == doc.contains("trials"))
    return Diagnostic{where, lineOfKey(text, doc.contains("groups") ? "groups" : "format"),
                      "expected " + std::string(kGroups)};
  if (doc.contains("groups")) {
    groups = doc["groups"];
  } else {
    groups = json::array({{{"name", ""}, {"trials", doc["trials"]}}});
  }
  if (!groups.is_array() || groups.empty())
    return Diagnostic{where, lineOfKey(text, "groups"), "expected " + std::string(kGroups)};
  for (const json& g : groups) {
    if (!g.is_object() || !g.contains("trials") || !g["trials"].is_array() || !g.contains("name") ||
        !g["name"].is_string()) {
      return Diagnostic{where, lineOfKey(text, "groups"), "expected " + std::string(kGroups)};
    }
    StudyGroup group;
    group.name = g["name"].get<std::string>();
    group.line = lineOfKey(text, group.name.empty() ? "trials" : group.name);
    // The tables name each group and the whole study "all".
    const bool named = doc.contains("trials") || !group.name.empty();
    if (!named || group.name == "all" ||
        std::any_of(study.groups.begin(), study.groups.end(),
                    [&](const StudyGroup& o) { return o.name == group.name; }))
      return Diagnostic{where, group.line,
                        "group \"" + group.name + "\": expected a name of its own (not empty, not \"all\", used once)"};
    for (const json& t : g["trials"]) {
      if (!t.is_string()) return Diagnostic{where, lineOfKey(text, "trials"), "trials: expected file or folder names"};
      group.inputs.push_back((folder / t.get<std::string>()).lexically_normal().string());
    }
    group.shared = shared;
    if (g.contains("shared")) {
      auto own = sharedOf(g["shared"], where, text, folder);
      if (!own) return own.error();
      group.shared = sharedUnder(shared, *own);
    }
    study.groups.push_back(std::move(group));
  }
  return study;
}

std::optional<Diagnostic> findStudyTrials(StudyFile& study) {
  const std::string where = study.location.string();
  for (StudyGroup& group : study.groups) {
    for (const std::string& input : group.inputs) {
      if (std::error_code ec; !fs::exists(input, ec)) {
        return Diagnostic{where, group.line,
                          "group \"" + group.name + "\": " + input + " is neither a trial file nor a folder"};
      }
    }
    group.trial_files = studyTrialFiles(group.inputs);
    if (group.trial_files.empty()) {
      return Diagnostic{where, group.line,
                        "group \"" + group.name + "\": no trial files (a folder is searched for trial.json files)"};
    }
  }
  return std::nullopt;
}

namespace {

std::optional<std::string> textOf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

Expected<StudyFile> loadStudyFile(const std::string& path) {
  const auto text = textOf(path);
  if (!text) return Diagnostic{path, 0, "cannot open"};
  auto study = parseStudyFile(*text, path);
  if (!study) return study;
  if (auto error = findStudyTrials(*study)) return *error;
  return study;
}

bool isStudyFile(const std::string& path) {
  std::error_code ec;
  if (!path.ends_with(".json") || !fs::is_regular_file(path, ec)) return false;
  const auto text = textOf(path);
  const auto doc = text ? parseJson(*text, path) : Expected<json>(Diagnostic{});
  return doc && memberOr<std::string>(*doc, "format", "") == std::optional<std::string>("imutrace-study");
}

StudyFile studyOfInputs(const std::vector<std::string>& inputs) {
  StudyFile study;
  study.groups.push_back({.name = "", .inputs = inputs, .trial_files = studyTrialFiles(inputs)});
  return study;
}

}  // namespace imutrace
