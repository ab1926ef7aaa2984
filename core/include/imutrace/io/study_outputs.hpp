#pragma once
/// \file study_outputs.hpp
/// The files of `imutrace-cli study`: trials.csv (one row a trial) and table.csv (the thesis's
/// Table 7.2), columns documented in the README.

#include <optional>
#include <string>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/nav/study.hpp"

namespace imutrace::nav {

/// trial_file,name,status,reference_{x,y,z}_m,baseline_final_{x,y,z}_m,final_{x,y,z}_m,
/// sigma_final_{x,y,z}_m,baseline_error_{x,y,z}_m,error_{x,y,z}_m (empty where unknown).
[[nodiscard]] std::string studyTrialsCsv(const std::vector<StudyTrial>& trials);
/// The table: solution,trials,mean_{x,y,z}_m,sd_{x,y,z}_m for "base algorithm" and "filter".
[[nodiscard]] std::string studyTableCsv(const StudySummary& summary);

/// Writes trials.csv and table.csv into `folder` (created), each atomically.
[[nodiscard]] std::optional<Diagnostic> writeStudyOutputs(const std::vector<StudyTrial>& trials,
                                                          const StudySummary& summary, const std::string& folder);

}  // namespace imutrace::nav
