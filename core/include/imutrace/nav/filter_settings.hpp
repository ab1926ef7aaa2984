#pragma once
/// \file filter_settings.hpp
/// The settings of trajectory processing, each with a name, a unit and a documented default:
/// `imutrace-cli process --set NAME=VALUE`, the trial file's "filter" object and the workbench's
/// sliders all go through the table below. Process noise defaults are the BMI160's datasheet
/// values (noise densities) and the bias walks of its class; an `imutrace-noise` file from
/// `imutrace-cli allan` replaces them with measured ones.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "imutrace/diagnostic.hpp"

namespace imutrace::nav {

/// Gravity on the Earth's surface: 9.780 m/s² at the equator to 9.832 m/s² at the poles, less
/// 3 mm/s² per kilometre of height; a lab that gives no local gravity is somewhere in there.
inline constexpr double kEarthGravity_mps2 = 9.806;
inline constexpr double kEarthGravitySigma_mps2 = 0.02;

struct FilterSettings {
  // Process noise.
  double accel_noise_density_mps2_per_rthz = 180e-6 * 9.80665;  ///< BMI160: 180 µg/√Hz
  double accel_bias_walk_mps2_per_s_rthz = 3e-4;
  double gyro_noise_density_radps_per_rthz = 0.008 * 0.0174533;  ///< BMI160: 0.008 °/s/√Hz
  double gyro_bias_walk_radps_per_s_rthz = 3.5e-5;
  /// Across clipped accelerometer samples (a hard landing): the reading says little.
  double clipped_accel_noise_density_mps2_per_rthz = 10;
  // Initial uncertainty: what a calibration leaves.
  double initial_accel_bias_sigma_mps2 = 0.02;
  double initial_gyro_bias_sigma_radps = 0.002;
  /// σ of each element of the sensors' matrix errors (scale and misalignment) after a calibration.
  double initial_accel_matrix_sigma = 0.001;
  double initial_gyro_matrix_sigma = 0.001;
  // Initial uncertainty of a device without calibration (a BMI160 as it comes: zero-g offset
  // ±40 mg, sensitivity within ±1 %, axes within a few mrad); its gyroscope's bias is still
  // the rate at rest.
  double uncalibrated_accel_bias_sigma_mps2 = 0.35;
  double uncalibrated_accel_matrix_sigma = 0.006;
  double uncalibrated_gyro_matrix_sigma = 0.005;
  double initial_yaw_sigma_rad = 0.05;
  double initial_position_sigma_m = 0.001;
  // Measurements.
  bool use_zero_velocity = true;  ///< v = 0 and rate = bias in the static phases
  double zero_velocity_sigma_mps = 0.002;
  double zero_velocity_interval_s = 0.1;  ///< one update per interval (the rate over it averaged)
  bool use_magnets = true;
  double magnet_sigma_m = 0.002;
  /// How far the magnets are from the path's axis, in a direction not known: an IMU that moves
  /// across the path as it passes one meets its field's peak off abreast (measurements.hpp).
  double magnet_offset_m = 0.03;
  /// How far the magnets' moments may lean from pointing at the path, any way: a leaning
  /// moment's pass peaks off abreast of it (magnetPeakShift_m), which widens every fix.
  double magnet_tilt_max_deg = 0;
  double magnet_gate_sigmas = 4;  ///< a peak farther than this from its predicted landmark is rejected
  /// How well the magnetometer's clock is aligned with the accelerometer's (each stream's time
  /// comes from its own clock model, and Bluetooth delays them differently): at 3 m/s, 4 ms is
  /// 12 mm along the path.
  double magnet_timing_sigma_s = 0.004;
  bool use_pipe = true;  ///< distance from the axis within the inner radius (or a rail's tolerance)
  bool use_exit = true;  ///< the free fall starts at the path's end (with exit_at_end)
  double exit_sigma_m = 0.005;
  // Alignment and output.
  /// The local gravity, from a gravity map (0: unknown, the Earth's range kEarthGravity_mps2 ±
  /// kEarthGravitySigma_mps2); the filter estimates it from the motion as well.
  double gravity_mps2 = 0;
  double gravity_sigma_mps2 = 0.001;  ///< of a given gravity_mps2
  double yaw_alignment_s = 1.0;       ///< motion that sets the heading along the path (thesis ch. 5)
  /// On a path without an exit (a rail) the IMU comes to rest on its axis: a measurement of the
  /// two components across the path, which gives the heading over the whole motion.
  bool use_rest_on_axis = true;
  double rest_on_axis_sigma_m = 0.005;
  bool smoother = true;  ///< false: the forward filter alone
  /// Refuse a trial whose gyroscope's axes are not the accelerometer's (axis_agreement.hpp): its
  /// attitude, trajectory and σ would all be wrong. false: process it as read, with a note.
  bool check_axes = true;
  /// Kinetics: a peak of the contact acceleration |a − g| above this many g is a collision.
  double collision_threshold_g = 2;
};

/// One numeric setting for tools (CLI, sliders).
struct SettingInfo {
  std::string_view name, unit, description;
  double minimum, maximum;
  bool logarithmic;  ///< the useful range spans decades

  /// An on/off setting, stored as 0 or 1 (no unit: a distance of 0 to 1 m is not a switch).
  [[nodiscard]] bool isSwitch() const { return minimum == 0 && maximum == 1 && !logarithmic && unit.empty(); }
};

/// Every setting, switches (0/1) included, in display order.
[[nodiscard]] const std::vector<SettingInfo>& filterSettingInfos();
[[nodiscard]] std::optional<double> settingValue(const FilterSettings& settings, std::string_view name);
/// Sets `name`; fails for an unknown name or a value outside the setting's range.
[[nodiscard]] std::optional<Diagnostic> setSetting(FilterSettings& settings, std::string_view name, double value);

[[nodiscard]] nlohmann::json toJson(const FilterSettings& settings);
/// Applies the keys of a JSON object ({"name": value}); `where` names it in messages.
[[nodiscard]] std::optional<Diagnostic> applyJson(FilterSettings& settings, const nlohmann::json& object,
                                                  const std::string& where);
}  // namespace imutrace::nav
