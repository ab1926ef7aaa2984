#pragma once
/// \file study.hpp
/// A study: many trials in groups, processed alike and in parallel, and the thesis's table of them
/// (Table 7.2): per group and axis the mean and standard deviation of the final-position error
/// against each trial's reference (TrialFile::reference_final_position_m), for the base algorithm
/// and for the filter. `imutrace-cli study` and the workbench's study panel both use it.

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/io/study_file.hpp"
#include "imutrace/nav/process.hpp"

namespace imutrace::nav {

/// What a trial did over its dynamic phase, from the estimate (the base algorithm's without one).
struct TrialMotion {
  double distance_m = 0;  ///< along the trajectory
  double mean_speed_mps = 0, peak_speed_mps = 0;
  double peak_accel_mps2 = 0;  ///< |a|, the kinematic acceleration (gravity removed)
  /// m·|a − g|, what the pipe, the air and the particles exert; with the trial's imu_mass_kg.
  std::optional<double> peak_contact_force_N;
};

struct StudyTrial {
  std::string group;
  std::string trial_file;
  std::string name;
  std::string error;    ///< why it could not be processed; "" when it was
  std::string outputs;  ///< its process outputs' folder, relative to the study's; "" when none
  /// Its files (the trial file, its recordings, calibration, noise file) with their SHA-256, so a
  /// figure can be traced to what it was made from.
  std::vector<std::pair<std::string, std::string>> input_sha256;
  std::optional<Eigen::Vector3d> reference_m;
  Eigen::Vector3d baseline_final_m = Eigen::Vector3d::Zero();
  std::optional<Estimate3> final_position_m;  ///< the filter's, with σ
  std::optional<Estimate3> exit_position_m;
  std::vector<Phase> phases;
  TrialMotion motion;
  std::vector<Collision> collisions;
  /// Its forward speed along the path per kSpeedProfileBin_m over the dynamic phase
  /// (forwardSpeedProfile); empty without a path.
  std::vector<double> speed_profile_mps;

  [[nodiscard]] bool processed() const { return error.empty(); }
};

/// Mean and sample standard deviation (n − 1) per axis; the deviation is NaN below two values.
struct AxisStatistics {
  std::size_t count = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d sd = Eigen::Vector3d::Zero();
};

struct StudySummary {
  std::string group;  ///< "" for all the study's trials
  std::size_t trials = 0, processed = 0, with_reference = 0;
  AxisStatistics baseline_error_m, estimate_error_m;  ///< final position − reference
};

/// Settings every trial's own are overridden with (NAME, VALUE as for --set).
using SettingOverrides = std::vector<std::pair<std::string, double>>;

/// Loads, imports and processes one trial, over `shared` (its group's keys, StudyGroup::shared);
/// writes its process outputs into `outputs_folder` unless empty. Failures are recorded in the
/// row, not returned.
[[nodiscard]] StudyTrial processStudyTrial(const std::string& trial_file, const SettingOverrides& overrides,
                                           const ProcessOptions& options = {},
                                           const nlohmann::json& shared = nlohmann::json::object(),
                                           const std::string& outputs_folder = {});

/// `prefix` and a trial's place in the study, from 1, in three digits or more ("trial_007"): its
/// outputs folder's name begins with it, and its variable in study.mat is it.
[[nodiscard]] std::string studyPlaceName(std::size_t index, const std::string& prefix = "");

/// Told after each trial: its place in the study and its row, and how many are done of how many.
using StudyProgress =
    std::function<void(std::size_t index, const StudyTrial& trial, std::size_t done, std::size_t total)>;

/// Every trial of every group, in the study's order, processed `jobs` at a time; each trial's
/// process outputs into out_folder/trials/NNN-NAME (NNN its place in the study) unless out_folder
/// is empty. The rows are the same for any number of jobs; `progress` is told from the workers,
/// one call at a time. Trials not begun when options.cancelled says so are rows "cancelled".
[[nodiscard]] std::vector<StudyTrial> processStudy(const StudyFile& study, const SettingOverrides& overrides,
                                                   unsigned jobs, const std::string& out_folder = {},
                                                   const StudyProgress& progress = {},
                                                   const ProcessOptions& options = {});

[[nodiscard]] AxisStatistics axisStatistics(const std::vector<Eigen::Vector3d>& values);
/// The trials of `group` ("" for all of them).
[[nodiscard]] StudySummary summarizeStudy(const std::vector<StudyTrial>& trials, const std::string& group = "");
/// The groups the trials belong to, in the order they first appear ("" among them for trials of
/// no group).
[[nodiscard]] std::vector<std::string> studyGroups(const std::vector<StudyTrial>& trials);
/// One summary for each group, in the order they first appear; none for a study of one unnamed group.
[[nodiscard]] std::vector<StudySummary> summarizeGroups(const std::vector<StudyTrial>& trials);

}  // namespace imutrace::nav
