#pragma once
/// \file calibration_file.hpp
/// The calibration file, `imutrace-calibration` version 1 (documented in the README).

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "imutrace/calib/calibration.hpp"
#include "imutrace/diagnostic.hpp"

namespace imutrace {

inline constexpr int kCalibrationFileVersion = 1;

/// `imutrace-calibration` version 1 (documented in the README).
[[nodiscard]] nlohmann::json toJson(const Calibration& calibration);
[[nodiscard]] Expected<Calibration> loadCalibration(const std::string& path);
[[nodiscard]] std::optional<Diagnostic> saveCalibration(const Calibration& calibration, const std::string& path);

}  // namespace imutrace
