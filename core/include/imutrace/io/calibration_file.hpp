#pragma once
/// \file calibration_file.hpp
/// The calibration file, `imutrace-calibration` version 1 (documented in the README).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "imutrace/calib/calibration.hpp"
#include "imutrace/diagnostic.hpp"
#include "imutrace/trial.hpp"

namespace imutrace {

inline constexpr int kCalibrationFileVersion = 1;

/// `imutrace-calibration` version 1 (documented in the README).
[[nodiscard]] nlohmann::json toJson(const Calibration& calibration);
[[nodiscard]] Expected<Calibration> loadCalibration(const std::string& path);
[[nodiscard]] std::optional<Diagnostic> saveCalibration(const Calibration& calibration, const std::string& path);

/// A calibration found for a board.
struct FoundCalibration {
  std::filesystem::path file;
  Calibration calibration;
};

/// The calibration of board `device_address` among the calibration files of `folder` (not its
/// subfolders): the latest recorded before `epoch_s` (the trial's start), or failing that the
/// earliest after it; an error when the folder has none of that board.
[[nodiscard]] Expected<FoundCalibration> findCalibration(const std::filesystem::path& folder,
                                                         const std::string& device_address, double epoch_s);

/// Applies to `trial` the calibration `findCalibration` finds in `folder` for the board of its
/// specific-force stream, and says so in its warnings (a board without one there is said too).
void applyBoardCalibration(Trial& trial, const std::filesystem::path& folder);

}  // namespace imutrace
