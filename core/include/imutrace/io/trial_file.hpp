#pragma once
/// \file trial_file.hpp
/// The trial file (format "imutrace-trial", version 1, JSON; documented in the README). Paths in
/// it are relative to the file. Keys this version does not know are kept and written back, so
/// files from newer tools and other programs survive a round trip; a newer version is refused.

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/io/generic_csv.hpp"
#include "imutrace/io/import_options.hpp"
#include "imutrace/phases/phases.hpp"
#include "imutrace/trial.hpp"

namespace imutrace {

inline constexpr int kTrialFileVersion = 1;

/// A straight pipe or rail from the IMU's rest position (the origin) along `direction_global`.
struct PathSpec {
  Eigen::Vector3d direction_global = Eigen::Vector3d::UnitX();  ///< unit vector, global frame
  double length_m = 0;
  double inner_diameter_m = 0;  ///< 0 for a rail
  /// How far from the axis a rail's IMU may be (its carriage, an arm it rides on); 0: unknown.
  /// A pipe's limit is its inner radius.
  double axis_tolerance_m = 0;
  bool exit_at_end = false;  ///< the IMU leaves the path at its far end and falls; else it rests on the path
};

/// The thesis's way to the magnets' positions (ch. 7): a run over the same path at a known
/// constant speed, whose magnet passes then lie at start + speed · (t − t₀).
struct ReferenceRun {
  std::filesystem::path trial;  ///< its trial file, absolute
  double speed_mps = 0;
  double start_m = 0;  ///< distance along the path where its motion starts
};

/// One sensor's file: MetaBase (detected from its header) or generic CSV with a format.
struct SensorSource {
  std::string name;                     ///< "accelerometer", "gyroscope", "magnetometer", or another stream's name
  std::filesystem::path file;           ///< absolute, resolved against the trial file
  std::optional<GenericCsvFormat> csv;  ///< set for generic CSV
};

struct TrialFile {
  std::filesystem::path location;  ///< the trial file itself (absolute)
  nlohmann::json document;         ///< everything read, including keys imutrace does not know
  std::vector<SensorSource> sensors;
  std::optional<std::filesystem::path> calibration;  ///< absolute
  /// A folder of calibration files searched for the recording's board when `calibration` is not
  /// given (absolute).
  std::optional<std::filesystem::path> calibrations_folder;
  std::optional<std::filesystem::path> noise;  ///< imutrace-noise file for the filter, absolute
  std::optional<double> imu_mass_kg;           ///< for the forces in kinetics.csv
  std::optional<PathSpec> path;
  std::vector<double> landmark_distances_m;   ///< magnets, distances along the path
  std::optional<ReferenceRun> reference_run;  ///< or the run that gives them
  std::optional<Eigen::Vector3d> reference_final_position_m;
  std::vector<Phase> phases;  ///< set by hand (statistics not stored); they win over detection
};

/// Checks the document; `sensors` must name the accelerometer, whose first row is time 0.
[[nodiscard]] Expected<TrialFile> parseTrialFile(const std::string& json_text, const std::filesystem::path& location);
[[nodiscard]] Expected<TrialFile> loadTrialFile(const std::string& path);
/// The trial file at `path` read over `shared` (a study's keys for its trials, paths absolute):
/// each key the file has wins, but "filter", whose settings the file's win one by one.
[[nodiscard]] Expected<TrialFile> loadTrialFile(const std::string& path, const nlohmann::json& shared);
/// `shared` with `over`'s keys over it, as loadTrialFile reads them.
[[nodiscard]] nlohmann::json sharedUnder(nlohmann::json shared, const nlohmann::json& over);

/// The JSON text of a trial file to be stored at `location`: the document with the known keys
/// brought up to date, paths made relative to `location`'s folder.
[[nodiscard]] std::string serializeTrialFile(const TrialFile& trial, const std::filesystem::path& location);
/// Writes atomically (see atomic_file.hpp).
[[nodiscard]] std::optional<Diagnostic> saveTrialFile(const TrialFile& trial, const std::filesystem::path& location);

/// A trial file (without location) naming the MetaBase files `trial` was imported from, so an
/// imported session can be saved as a trial; streams from generic CSV files are left out (their
/// format is the user's to state).
[[nodiscard]] TrialFile trialFileOf(const Trial& trial);

/// Reads the sensor files a trial file names and applies the calibration it names.
[[nodiscard]] Expected<Trial> importTrial(const TrialFile& trial, const ImportOptions& options = {});

}  // namespace imutrace
