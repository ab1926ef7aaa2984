#include "imutrace/nav/study.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "imutrace/atomic_file.hpp"

namespace imutrace::nav {
namespace {

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

/// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

void put(std::ostringstream& out, const std::optional<Eigen::Vector3d>& v) {
  for (int a = 0; a < 3; ++a) {
    out << ',';
    if (v && std::isfinite((*v)[a])) out << (*v)[a];
  }
}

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
      if (entry.is_regular_file() && entry.path().filename() == "trial.json") found.push_back(entry.path().string());
    }
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

StudyTrial processStudyTrial(const std::string& trial_file, const SettingOverrides& overrides,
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

std::string studyTrialsCsv(const std::vector<StudyTrial>& trials) {
  std::ostringstream out;
  out.precision(9);
  out << "trial_file,name,status,reference_x_m,reference_y_m,reference_z_m,baseline_final_x_m,baseline_final_y_m,"
         "baseline_final_z_m,final_x_m,final_y_m,final_z_m,sigma_final_x_m,sigma_final_y_m,sigma_final_z_m,"
         "baseline_error_x_m,baseline_error_y_m,baseline_error_z_m,error_x_m,error_y_m,error_z_m\n";
  for (const StudyTrial& t : trials) {
    out << field(t.trial_file) << ',' << field(t.name) << ',' << field(t.processed() ? "ok" : t.error);
    const std::optional<Eigen::Vector3d> none;
    const auto if_processed = [&](const Eigen::Vector3d& v) { return t.processed() ? std::optional(v) : none; };
    put(out, t.reference_m);
    put(out, if_processed(t.baseline_final_m));
    put(out, t.final_position_m ? std::optional(t.final_position_m->value) : none);
    put(out, t.final_position_m ? std::optional(t.final_position_m->sigma) : none);
    put(out,
        t.processed() && t.reference_m ? std::optional<Eigen::Vector3d>(t.baseline_final_m - *t.reference_m) : none);
    put(out, t.final_position_m && t.reference_m
                 ? std::optional<Eigen::Vector3d>(t.final_position_m->value - *t.reference_m)
                 : none);
    out << '\n';
  }
  return out.str();
}

std::string studyTableCsv(const StudySummary& summary) {
  std::ostringstream out;
  out.precision(6);
  out << "solution,trials,mean_x_m,mean_y_m,mean_z_m,sd_x_m,sd_y_m,sd_z_m\n";
  for (const auto& [name, stats] :
       {std::pair{"base algorithm", &summary.baseline_error_m}, std::pair{"filter", &summary.estimate_error_m}}) {
    out << name << ',' << stats->count;
    put(out, stats->count > 0 ? std::optional(stats->mean) : std::nullopt);
    put(out, stats->count > 0 ? std::optional(stats->sd) : std::nullopt);
    out << '\n';
  }
  return out.str();
}

std::optional<Diagnostic> writeStudyOutputs(const std::vector<StudyTrial>& trials, const StudySummary& summary,
                                            const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return Diagnostic{folder, 0, "cannot create the folder: " + ec.message()};
  if (auto error = writeFileAtomically(folder + "/trials.csv", studyTrialsCsv(trials))) return error;
  return writeFileAtomically(folder + "/table.csv", studyTableCsv(summary));
}

}  // namespace imutrace::nav
