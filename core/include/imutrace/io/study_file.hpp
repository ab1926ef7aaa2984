#pragma once
/// \file study_file.hpp
/// The study file (format "imutrace-study", version 1, JSON; documented in the README): the
/// trials of a study in groups ("Exp. 1", "pipe 3 bar"), and what they share — a calibration, the
/// path, the landmarks, the device, filter settings. A trial's own file wins over its group's
/// shared keys, and those over the study's (loadTrialFile with `shared`); `--set` over all.
/// Paths in it are relative to the file.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "imutrace/diagnostic.hpp"

namespace imutrace {

inline constexpr int kStudyFileVersion = 1;

struct StudyGroup {
  std::string name;
  std::vector<std::string> inputs;                   ///< its trial files and folders as named, absolute
  std::vector<std::string> trial_files;              ///< as studyTrialFiles finds them in `inputs` (findStudyTrials)
  nlohmann::json shared = nlohmann::json::object();  ///< the study's shared keys with the group's over them
  std::size_t line = 0;                              ///< of its name in the study file, for messages
};

struct StudyFile {
  std::filesystem::path location;  ///< absolute; empty for a study of inputs
  std::string name;
  std::vector<StudyGroup> groups;
};

/// The trial files `inputs` name: files as given, and every trial.json (a folder's trial) and
/// NAME.trial.json (one recording of a folder of several) under a folder, in name order.
[[nodiscard]] std::vector<std::string> studyTrialFiles(const std::vector<std::string>& inputs);

/// Checks the document, without looking for its trials: "groups" [{"name", "trials": [files or
/// folders], "shared"}] (names of their own: not empty, not "all", each once) or "trials" alone
/// (one group), "shared" keys among calibration, calibrations, noise, device, filter, path,
/// landmarks and imu_mass_kg, paths made absolute.
[[nodiscard]] Expected<StudyFile> parseStudyFile(const std::string& json_text, const std::filesystem::path& location);
/// Each group's trial files; refuses an input that is neither a file nor a folder, and a group
/// that finds none.
[[nodiscard]] std::optional<Diagnostic> findStudyTrials(StudyFile& study);
/// Reads, parses and finds the trials.
[[nodiscard]] Expected<StudyFile> loadStudyFile(const std::string& path);
/// Whether `path` is a JSON file of format "imutrace-study" (not a trial file or a folder).
[[nodiscard]] bool isStudyFile(const std::string& path);

/// A study of the trial files and folders named on a command line: one group, "", nothing shared.
[[nodiscard]] StudyFile studyOfInputs(const std::vector<std::string>& inputs);

}  // namespace imutrace
