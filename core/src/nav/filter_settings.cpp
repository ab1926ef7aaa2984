#include "imutrace/nav/filter_settings.hpp"

#include <cmath>
#include <sstream>
#include <variant>

namespace imutrace::nav {
namespace {

using Member = std::variant<double FilterSettings::*, bool FilterSettings::*>;

struct Entry {
  SettingInfo info;
  Member member;
};

const std::vector<Entry>& entries() {
  using S = FilterSettings;
  static const std::vector<Entry> table{
      {{"accel_noise_density_mps2_per_rthz", "m/s²/√Hz", "accelerometer white noise", 1e-5, 1e-1, true},
       &S::accel_noise_density_mps2_per_rthz},
      {{"accel_bias_walk_mps2_per_s_rthz", "m/s²/√s", "accelerometer bias random walk", 1e-7, 1e-1, true},
       &S::accel_bias_walk_mps2_per_s_rthz},
      {{"gyro_noise_density_radps_per_rthz", "rad/s/√Hz", "gyroscope white noise", 1e-6, 1e-1, true},
       &S::gyro_noise_density_radps_per_rthz},
      {{"gyro_bias_walk_radps_per_s_rthz", "rad/s/√s", "gyroscope bias random walk", 1e-8, 1e-1, true},
       &S::gyro_bias_walk_radps_per_s_rthz},
      {{"clipped_accel_noise_density_mps2_per_rthz", "m/s²/√Hz", "accelerometer noise across clipped samples", 1e-3,
        1e3, true},
       &S::clipped_accel_noise_density_mps2_per_rthz},
      {{"initial_accel_bias_sigma_mps2", "m/s²", "initial accelerometer bias σ", 1e-5, 1, true},
       &S::initial_accel_bias_sigma_mps2},
      {{"initial_gyro_bias_sigma_radps", "rad/s", "initial gyroscope bias σ", 1e-6, 1, true},
       &S::initial_gyro_bias_sigma_radps},
      {{"initial_accel_matrix_sigma", "", "initial accelerometer scale and misalignment σ", 1e-6, 0.1, true},
       &S::initial_accel_matrix_sigma},
      {{"initial_gyro_matrix_sigma", "", "initial gyroscope scale and misalignment σ", 1e-6, 0.1, true},
       &S::initial_gyro_matrix_sigma},
      {{"uncalibrated_accel_bias_sigma_mps2", "m/s²", "initial accelerometer bias σ without calibration", 1e-4, 3,
        true},
       &S::uncalibrated_accel_bias_sigma_mps2},
      {{"uncalibrated_accel_matrix_sigma", "", "accelerometer scale and misalignment σ without calibration", 1e-5, 0.2,
        true},
       &S::uncalibrated_accel_matrix_sigma},
      {{"uncalibrated_gyro_matrix_sigma", "", "gyroscope scale and misalignment σ without calibration", 1e-5, 0.2,
        true},
       &S::uncalibrated_gyro_matrix_sigma},
      {{"initial_yaw_sigma_rad", "rad", "initial heading σ", 1e-4, 3.2, true}, &S::initial_yaw_sigma_rad},
      {{"initial_position_sigma_m", "m", "initial position σ", 1e-5, 1, true}, &S::initial_position_sigma_m},
      {{"use_zero_velocity", "", "zero velocity and rate in static phases", 0, 1, false}, &S::use_zero_velocity},
      {{"zero_velocity_sigma_mps", "m/s", "zero-velocity σ", 1e-5, 1, true}, &S::zero_velocity_sigma_mps},
      {{"zero_velocity_interval_s", "s", "time between zero-velocity updates", 0.005, 10, true},
       &S::zero_velocity_interval_s},
      {{"use_magnets", "", "magnet fixes", 0, 1, false}, &S::use_magnets},
      {{"magnet_sigma_m", "m", "magnet fix σ along the path", 1e-5, 1, true}, &S::magnet_sigma_m},
      {{"magnet_offset_m", "m", "magnets' distance from the path's axis", 0, 1, false}, &S::magnet_offset_m},
      {{"magnet_tilt_max_deg", "°", "how far the magnets' moments may lean", 0, 180, false}, &S::magnet_tilt_max_deg},
      {{"magnet_gate_sigmas", "σ", "gate of a magnet fix", 1, 100, true}, &S::magnet_gate_sigmas},
      {{"magnet_timing_sigma_s", "s", "magnetometer-to-accelerometer clock alignment σ", 1e-5, 0.1, true},
       &S::magnet_timing_sigma_s},
      {{"use_pipe", "", "pipe wall constraint", 0, 1, false}, &S::use_pipe},
      {{"use_exit", "", "free fall starts at the path's end", 0, 1, false}, &S::use_exit},
      {{"exit_sigma_m", "m", "exit fix σ along the path", 1e-5, 1, true}, &S::exit_sigma_m},
      {{"gravity_mps2", "m/s²", "local gravity (0: unknown, the Earth's range)", 0, 10.5, false}, &S::gravity_mps2},
      {{"gravity_sigma_mps2", "m/s²", "σ of the local gravity given", 1e-6, 0.5, true}, &S::gravity_sigma_mps2},
      {{"yaw_alignment_s", "s", "motion that sets the heading", 0.05, 10, false}, &S::yaw_alignment_s},
      {{"use_rest_on_axis", "", "rests on the axis of a path without exit", 0, 1, false}, &S::use_rest_on_axis},
      {{"rest_on_axis_sigma_m", "m", "distance from the axis at rest, σ", 1e-5, 1, true}, &S::rest_on_axis_sigma_m},
      {{"smoother", "", "forward-backward smoother (0: filter only)", 0, 1, false}, &S::smoother},
      {{"check_axes", "", "refuse gyroscope axes that are not the accelerometer's (0: a note)", 0, 1, false},
       &S::check_axes},
      {{"collision_threshold_g", "g", "contact acceleration |a − g| above which a peak is a collision", 1.1, 100,
        false},
       &S::collision_threshold_g},
  };
  return table;
}

const Entry* find(std::string_view name) {
  for (const Entry& e : entries()) {
    if (e.info.name == name) return &e;
  }
  return nullptr;
}

}  // namespace

const std::vector<SettingInfo>& filterSettingInfos() {
  static const std::vector<SettingInfo> infos = [] {
    std::vector<SettingInfo> out;
    for (const Entry& e : entries()) out.push_back(e.info);
    return out;
  }();
  return infos;
}

std::optional<double> settingValue(const FilterSettings& s, std::string_view name) {
  const Entry* e = find(name);
  if (e == nullptr) return std::nullopt;
  if (const auto* d = std::get_if<double FilterSettings::*>(&e->member)) return s.**d;
  return s.*std::get<bool FilterSettings::*>(e->member) ? 1.0 : 0.0;
}

std::optional<Diagnostic> setSetting(FilterSettings& s, std::string_view name, double value) {
  const Entry* e = find(name);
  if (e == nullptr) {
    std::string known;
    for (const Entry& k : entries()) known += (known.empty() ? "" : ", ") + std::string(k.info.name);
    return Diagnostic{"", 0, "unknown filter setting '" + std::string(name) + "' (known: " + known + ")"};
  }
  const bool is_switch = std::holds_alternative<bool FilterSettings::*>(e->member);
  if (!std::isfinite(value) || value < e->info.minimum || value > e->info.maximum ||
      (is_switch && value != 0 && value != 1)) {
    std::ostringstream message;
    message << "filter setting '" << name << "': expected ";
    if (is_switch) {
      message << "0 or 1";
    } else {
      message << "a value in [" << e->info.minimum << ", " << e->info.maximum << "] " << e->info.unit;
    }
    message << ", got " << value;
    return Diagnostic{"", 0, message.str()};
  }
  if (is_switch) {
    s.*std::get<bool FilterSettings::*>(e->member) = value != 0;
  } else {
    s.*std::get<double FilterSettings::*>(e->member) = value;
  }
  return std::nullopt;
}

nlohmann::json toJson(const FilterSettings& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const Entry& e : entries()) {
    if (const auto* d = std::get_if<double FilterSettings::*>(&e.member)) {
      j[std::string(e.info.name)] = s.**d;
    } else {
      j[std::string(e.info.name)] = s.*std::get<bool FilterSettings::*>(e.member);
    }
  }
  return j;
}

std::optional<Diagnostic> applyJson(FilterSettings& s, const nlohmann::json& object, const std::string& where) {
  if (!object.is_object()) return Diagnostic{where, 0, "expected an object of filter settings"};
  for (const auto& [name, value] : object.items()) {
    if (!value.is_number() && !value.is_boolean()) {
      return Diagnostic{where, 0, "filter setting '" + name + "': expected a number"};
    }
    const double v = value.is_boolean() ? (value.get<bool>() ? 1.0 : 0.0) : value.get<double>();
    if (auto error = setSetting(s, name, v)) return Diagnostic{where, 0, error->message};
  }
  return std::nullopt;
}

}  // namespace imutrace::nav
