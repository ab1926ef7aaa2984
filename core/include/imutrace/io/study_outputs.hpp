#pragma once
/// \file study_outputs.hpp
/// The files of `imutrace-cli study` (columns documented in the README): trials.csv (one row a
/// trial), the thesis's Table 7.2 per group as table.csv, table.md and table.tex, and
/// summary.json (the imutrace version, the settings, every input file's SHA-256).

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/nav/study.hpp"

namespace imutrace::nav {

/// What a study was made of and how, for its outputs.
struct StudyProvenance {
  std::string name;
  std::string study_file;  ///< "" for a study of trials named on the command line
  SettingOverrides overrides;
};

/// group,trial_file,name,status,outputs, the seconds of each phase kind, reference, base algorithm
/// and filter final positions, σ, the exit with σ, the motion's figures, the errors against the
/// reference, inputs_sha256 (empty where unknown).
[[nodiscard]] std::string studyTrialsCsv(const std::vector<StudyTrial>& trials);
/// group,solution,trials,mean_{x,y,z}_m,sd_{x,y,z}_m: "base algorithm" and "filter" for each of
/// `summaries` (per group, then the whole study as "all").
[[nodiscard]] std::string studyTableCsv(const std::vector<StudySummary>& summaries);
/// Table 7.2's layout: a row per group, per axis "mean (sd)" with and without the filter.
[[nodiscard]] std::string studyTableMarkdown(const std::vector<StudySummary>& summaries);
/// The same as a LaTeX table for a standard article (no packages).
[[nodiscard]] std::string studyTableLatex(const std::vector<StudySummary>& summaries);
/// group,trial_file,name,time_s,duration_s,peak_g,clipped,along_path_m,phase: every trial's
/// collisions (kinetics.hpp), in the study's order.
[[nodiscard]] std::string studyCollisionsCsv(const std::vector<StudyTrial>& trials);
/// group,trial_file,along_path_m,speed_mps: each trial's forward speed along the path against the
/// distance along it (StudyTrial::speed_profile_mps, at its bins' centres).
[[nodiscard]] std::string studySpeedProfilesCsv(const std::vector<StudyTrial>& trials);
/// group,along_path_m,trials,mean_speed_mps,sd_speed_mps: per group and bin, over the trials that
/// passed it (the sd empty below two).
[[nodiscard]] std::string studyMeanSpeedProfileCsv(const std::vector<StudyTrial>& trials);
[[nodiscard]] nlohmann::json studySummaryJson(const std::vector<StudyTrial>& trials,
                                              const std::vector<StudySummary>& summaries,
                                              const StudyProvenance& provenance);
/// The groups' summaries, then the whole study's ("all").
[[nodiscard]] std::vector<StudySummary> studySummaries(const std::vector<StudyTrial>& trials);

/// Writes trials.csv, table.csv, table.md, table.tex, collisions.csv, speed_along_path.csv,
/// speed_along_path_mean.csv, summary.json and study.mat into `folder` (created), each atomically.
[[nodiscard]] std::optional<Diagnostic> writeStudyOutputs(const std::vector<StudyTrial>& trials,
                                                          const StudyProvenance& provenance, const std::string& folder);

}  // namespace imutrace::nav
