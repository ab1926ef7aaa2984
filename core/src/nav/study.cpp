#include "imutrace/nav/study.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

namespace imutrace::nav {
namespace {

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

}  // namespace

std::vector<std::string> studyTrialFiles(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& input : inputs) {
    std::error_code ec;
    if (!std::filesystem::is_directory(input, ec)) {
      files.push_back(input);
      continue;
    }
    std::vector<std::string> found;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(input, ec)) {
      // A folder's trial.json, and the NAME.trial.json of each recording of a folder of several.
      const std::string name = entry.path().filename().string();
      if (entry.is_regular_file() && (name == "trial.json" || name.ends_with(".trial.json")))
        found.push_back(entry.path().string());
    }
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

namespace {

StudyTrial processStudyTrialOf(const std::string& trial_file, const SettingOverrides& overrides,
                               const ProcessOptions& options) {
  StudyTrial row;
  row.trial_file = trial_file;
  const auto failed = [&row](std::string why) {
    row.error = std::move(why);
    return row;
  };
  const auto file = loadTrialFile(trial_file);
  if (!file) return failed(file.error().str());
  row.reference_m = file->reference_final_position_m;
  auto settings = settingsForTrial(*file);
  if (!settings) return failed(settings.error().str());
  for (const auto& [name, value] : overrides) {
    if (auto error = setSetting(*settings, name, value)) return failed(error->message);
  }
  const auto trial = importTrial(*file);
  if (!trial) return failed(trial.error().str());
  row.name = trial->name;
  const auto result = processTrial(*trial, *file, *settings, options);
  if (!result) return failed(result.error().message);
  row.baseline_final_m = result->baseline.states[result->final_sample].p_global_m;
  row.final_position_m = result->final_position_m;
  return row;
}

}  // namespace

StudyTrial processStudyTrial(const std::string& trial_file, const SettingOverrides& overrides,
                             const ProcessOptions& options) {
  StudyTrial row;
  if (auto thrown = failureThrownBy([&] { row = processStudyTrialOf(trial_file, overrides, options); })) {
    row = StudyTrial{};
    row.trial_file = trial_file;
    row.error = *thrown;  // one trial's fault, and the study carries on
  }
  return row;
}

AxisStatistics axisStatistics(const std::vector<Eigen::Vector3d>& values) {
  AxisStatistics s;
  s.count = values.size();
  if (values.empty()) return s;
  for (const Eigen::Vector3d& v : values) s.mean += v;
  s.mean /= static_cast<double>(values.size());
  if (values.size() < 2) {
    s.sd.setConstant(kUnknown);
    return s;
  }
  for (const Eigen::Vector3d& v : values) s.sd += (v - s.mean).cwiseAbs2();
  s.sd = (s.sd / static_cast<double>(values.size() - 1)).cwiseSqrt();
  return s;
}

StudySummary summarizeStudy(const std::vector<StudyTrial>& trials) {
  StudySummary s;
  s.trials = trials.size();
  std::vector<Eigen::Vector3d> baseline, estimate;
  for (const StudyTrial& t : trials) {
    if (!t.processed()) continue;
    ++s.processed;
    if (!t.reference_m) continue;
    ++s.with_reference;
    baseline.push_back(t.baseline_final_m - *t.reference_m);
    if (t.final_position_m) estimate.push_back(t.final_position_m->value - *t.reference_m);
  }
  s.baseline_error_m = axisStatistics(baseline);
  s.estimate_error_m = axisStatistics(estimate);
  return s;
}

}  // namespace imutrace::nav
