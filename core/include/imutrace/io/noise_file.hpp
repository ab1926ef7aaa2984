#pragma once
/// \file noise_file.hpp
/// The noise file, `imutrace-noise` version 1 (documented in the README), and the Allan curves'
/// CSV: written by `imutrace-cli allan`, read as the filter's process noise.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "imutrace/calib/allan.hpp"
#include "imutrace/diagnostic.hpp"
#include "imutrace/nav/filter_settings.hpp"

namespace imutrace {

/// `imutrace-noise` version 1: per axis terms and the filter's noise settings (the RMS over
/// the axes): accel_noise_density_mps2_per_rthz, accel_bias_walk_mps2_per_s_rthz,
/// gyro_noise_density_radps_per_rthz, gyro_bias_walk_radps_per_s_rthz.
[[nodiscard]] nlohmann::json toJson(const NoiseReport& report);
/// tau_s and one column per sensor axis, e.g. accelerometer_x_mps2; empty where a curve ends.
[[nodiscard]] std::string curvesCsv(const NoiseReport& report);

}  // namespace imutrace

namespace imutrace::nav {

/// Takes the process noise from an `imutrace-noise` document's "filter_settings".
[[nodiscard]] std::optional<Diagnostic> applyNoiseFile(FilterSettings& settings, const std::string& path);

}  // namespace imutrace::nav
