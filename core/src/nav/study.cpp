#include "imutrace/nav/study.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>
#include <thread>

#include "imutrace/io/file_hash.hpp"
#include "imutrace/io/mat_file.hpp"
#include "imutrace/io/process_outputs.hpp"

namespace imutrace::nav {
namespace {

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

/// The files a trial is made of, each once, in the order named: its trial file, its recordings,
/// the calibration applied, its noise file, its reference run's trial file.
std::vector<std::string> inputFiles(const TrialFile& file, const std::string& calibration_applied) {
  std::vector<std::string> files{file.location.string()};
  for (const SensorSource& s : file.sensors) files.push_back(s.file.string());
  if (!calibration_applied.empty()) files.push_back(calibration_applied);
  if (file.noise) files.push_back(file.noise->string());
  if (file.reference_run) files.push_back(file.reference_run->trial.string());
  std::vector<std::string> once;
  for (std::string& f : files) {
    if (std::find(once.begin(), once.end(), f) == once.end()) once.push_back(std::move(f));
  }
  return once;
}

TrialMotion motionOf(const Trajectory& t, const Phase& dynamic, double gravity_mps2,
                     const std::optional<double>& imu_mass_kg) {
  TrialMotion m;
  const Eigen::Vector3d g = gravity_global_mps2(gravity_mps2);
  double peak_contact = 0;
  const NavState* last = nullptr;  // the previous sample within the phase
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t.time_s[k] < dynamic.start_s || t.time_s[k] > dynamic.end_s) continue;
    if (last != nullptr) m.distance_m += (t.states[k].p_global_m - last->p_global_m).norm();
    last = &t.states[k];
    m.peak_speed_mps = std::max(m.peak_speed_mps, t.states[k].v_global_mps.norm());
    m.peak_accel_mps2 = std::max(m.peak_accel_mps2, t.accel_global_mps2[k].norm());
    peak_contact = std::max(peak_contact, (t.accel_global_mps2[k] - g).norm());
  }
  m.mean_speed_mps = m.distance_m / (dynamic.end_s - dynamic.start_s);
  if (imu_mass_kg) m.peak_contact_force_N = *imu_mass_kg * peak_contact;
  return m;
}

StudyTrial processStudyTrialOf(const std::string& trial_file, const SettingOverrides& overrides,
                               const ProcessOptions& options, const nlohmann::json& shared,
                               const std::string& outputs_folder) {
  StudyTrial row;
  row.trial_file = trial_file;
  const auto failed = [&row](std::string why) {
    row.error = std::move(why);
    return row;
  };
  const auto file = loadTrialFile(trial_file, shared);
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
  // The calibration applied: the one named, or the one its calibrations folder gave the board.
  for (const std::string& input : inputFiles(*file, trial->calibration)) {
    auto digest = sha256OfFile(input);
    if (!digest) return failed(digest.error().str());
    row.input_sha256.emplace_back(input, std::move(*digest));
  }
  const auto result = processTrial(*trial, *file, *settings, options);
  if (!result) return failed(result.error().message);
  if (!outputs_folder.empty()) {
    if (auto error = writeProcessOutputs(*result, *file, outputs_folder)) return failed(error->str());
    if (auto error = writeTrialMat(*result, *trial, *file, outputs_folder + "/trial.mat")) return failed(error->str());
  }
  row.baseline_final_m = result->baseline.states[result->final_sample].p_global_m;
  row.final_position_m = result->final_position_m;
  row.exit_position_m = result->exit_position_m;
  row.phases = result->phases;
  row.collisions = result->collisions;
  // processTrial answers only a trial with a dynamic phase.
  const Phase& dynamic = *std::find_if(result->phases.begin(), result->phases.end(),
                                       [](const Phase& p) { return p.kind == PhaseKind::Dynamic; });
  const Trajectory& best = result->estimate ? *result->estimate : result->baseline;
  row.motion = motionOf(best, dynamic, result->gravity_mps2, file->imu_mass_kg);
  if (file->path) row.speed_profile_mps = forwardSpeedProfile(best, *file->path, dynamic.start_s, dynamic.end_s);
  return row;
}

/// NNN-NAME: the trial's place in the study and its folder's name, kept to letters, digits, '.',
/// '-' and '_'.
std::string outputsName(std::size_t index, const std::string& trial_file) {
  const std::filesystem::path p(trial_file);
  std::string name = p.filename() == "trial.json" ? p.parent_path().filename().string() : p.stem().string();
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '_') c = '_';
  }
  return studyPlaceName(index) + "-" + name;
}

}  // namespace

std::string studyPlaceName(std::size_t index, const std::string& prefix) {
  const std::string place = std::to_string(index + 1);
  return prefix + std::string(place.size() < 3 ? 3 - place.size() : 0, '0') + place;
}

StudyTrial processStudyTrial(const std::string& trial_file, const SettingOverrides& overrides,
                             const ProcessOptions& options, const nlohmann::json& shared,
                             const std::string& outputs_folder) {
  StudyTrial row;
  if (auto thrown =
          failureThrownBy([&] { row = processStudyTrialOf(trial_file, overrides, options, shared, outputs_folder); })) {
    row = StudyTrial{};
    row.trial_file = trial_file;
    row.error = *thrown;  // one trial's fault, and the study carries on
  }
  return row;
}

std::vector<StudyTrial> processStudy(const StudyFile& study, const SettingOverrides& overrides, unsigned jobs,
                                     const std::string& out_folder, const StudyProgress& progress,
                                     const ProcessOptions& options) {
  struct Entry {
    const StudyGroup* group;
    std::string trial_file;
  };
  std::vector<Entry> entries;
  for (const StudyGroup& g : study.groups) {
    for (const std::string& f : g.trial_files) entries.push_back({&g, f});
  }
  std::vector<StudyTrial> rows(entries.size());
  for (std::size_t i = 0; i < entries.size(); ++i) {
    rows[i].group = entries[i].group->name;
    rows[i].trial_file = entries[i].trial_file;
    rows[i].error = std::string(kCancelled);
  }
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex told;
  const auto work = [&] {
    for (std::size_t i = next++; i < entries.size(); i = next++) {
      if (options.cancelled && options.cancelled()) return;
      const std::string outputs = out_folder.empty() ? "" : "trials/" + outputsName(i, entries[i].trial_file);
      StudyTrial row = processStudyTrial(entries[i].trial_file, overrides, options, entries[i].group->shared,
                                         outputs.empty() ? "" : out_folder + "/" + outputs);
      row.group = entries[i].group->name;
      if (row.processed()) row.outputs = outputs;
      rows[i] = std::move(row);
      const std::lock_guard lock(told);
      ++done;
      if (progress) progress(i, rows[i], done, entries.size());
    }
  };
  // The calling thread is one of the jobs.
  const std::size_t threads = std::clamp<std::size_t>(jobs, 1, std::max<std::size_t>(entries.size(), 1));
  std::vector<std::thread> workers;
  for (std::size_t w = 1; w < threads; ++w) workers.emplace_back(work);
  work();
  for (std::thread& w : workers) w.join();
  return rows;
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

StudySummary summarizeStudy(const std::vector<StudyTrial>& trials, const std::string& group) {
  StudySummary s;
  s.group = group;
  std::vector<Eigen::Vector3d> baseline, estimate;
  for (const StudyTrial& t : trials) {
    if (!group.empty() && t.group != group) continue;
    ++s.trials;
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

std::vector<std::string> studyGroups(const std::vector<StudyTrial>& trials) {
  std::vector<std::string> groups;
  for (const StudyTrial& t : trials) {
    if (std::find(groups.begin(), groups.end(), t.group) == groups.end()) groups.push_back(t.group);
  }
  return groups;
}

std::vector<StudySummary> summarizeGroups(const std::vector<StudyTrial>& trials) {
  std::vector<StudySummary> out;
  for (const std::string& g : studyGroups(trials)) {
    if (!g.empty()) out.push_back(summarizeStudy(trials, g));
  }
  return out;
}

}  // namespace imutrace::nav
