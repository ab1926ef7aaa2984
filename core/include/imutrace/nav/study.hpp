#pragma once
/// \file study.hpp
/// A study: many trials processed alike, and the thesis's table of them (Table 7.2): per axis the
/// mean and standard deviation of the final-position error against each trial's reference
/// (TrialFile::reference_final_position_m), for the base algorithm and for the filter.
/// `imutrace-cli study` and the workbench's study panel both use it.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/nav/process.hpp"

namespace imutrace::nav {

struct StudyTrial {
  std::string trial_file;
  std::string name;
  std::string error;  ///< why it could not be processed; "" when it was
  std::optional<Eigen::Vector3d> reference_m;
  Eigen::Vector3d baseline_final_m = Eigen::Vector3d::Zero();
  std::optional<Estimate3> final_position_m;  ///< the filter's, with σ

  [[nodiscard]] bool processed() const { return error.empty(); }
};

/// Mean and sample standard deviation (n − 1) per axis; the deviation is NaN below two values.
struct AxisStatistics {
  std::size_t count = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d sd = Eigen::Vector3d::Zero();
};

struct StudySummary {
  std::size_t trials = 0, processed = 0, with_reference = 0;
  AxisStatistics baseline_error_m, estimate_error_m;  ///< final position − reference
};

/// Settings every trial's own are overridden with (NAME, VALUE as for --set).
using SettingOverrides = std::vector<std::pair<std::string, double>>;

/// The trial files `inputs` name: files as given, and every trial.json under a folder (in name
/// order).
[[nodiscard]] std::vector<std::string> studyTrialFiles(const std::vector<std::string>& inputs);

/// Loads, imports and processes one trial; failures are recorded in the row, not returned.
[[nodiscard]] StudyTrial processStudyTrial(const std::string& trial_file, const SettingOverrides& overrides,
                                           const ProcessOptions& options = {});

[[nodiscard]] AxisStatistics axisStatistics(const std::vector<Eigen::Vector3d>& values);
[[nodiscard]] StudySummary summarizeStudy(const std::vector<StudyTrial>& trials);

}  // namespace imutrace::nav
