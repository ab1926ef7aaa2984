#pragma once
/// \file mat_file.hpp
/// MAT files (MATLAB 5, zlib-compressed, written by matio) of what imutrace made, so a lab's
/// Matlab scripts read it with `load` (layout documented in the README):
/// - trial.mat: the struct `trial` — its name, file, signals (every stream as processed: time_s,
///   values, unit), phases, the estimate's and the base algorithm's trajectories, the final and
///   exit positions with σ, the collisions;
/// - study.mat: the struct `study` (name, imutrace version, the table per group) and the struct
///   array `trials` (a row of trials.csv each), then each trial's `trial` struct as `trial_NNN`,
///   copied from its trial.mat one at a time.
/// The header names imutrace and no time, so the same inputs give the same bytes.

#include <optional>
#include <string>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/io/study_outputs.hpp"
#include "imutrace/nav/process.hpp"
#include "imutrace/trial.hpp"

namespace imutrace::nav {

/// Writes `path` (atomically).
[[nodiscard]] std::optional<Diagnostic> writeTrialMat(const ProcessResult& result, const Trial& trial,
                                                      const TrialFile& file, const std::string& path);

/// Writes `folder`/study.mat (atomically); each processed trial's trial.mat is read from its
/// outputs folder under `folder`.
[[nodiscard]] std::optional<Diagnostic> writeStudyMat(const std::vector<StudyTrial>& trials,
                                                      const std::vector<StudySummary>& summaries,
                                                      const StudyProvenance& provenance, const std::string& folder);

}  // namespace imutrace::nav
