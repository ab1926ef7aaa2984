#include "imutrace/nav/device_models.hpp"

#include <algorithm>

#include "imutrace/conventions.hpp"

namespace imutrace::nav {

const std::vector<DeviceModel>& deviceModels() {
  // σ of what a datasheet bounds: its tolerance (the largest of the axes'); the BMI160's defaults
  // stay somewhat under its own (36 mg for ±40 mg, 0.6 % for ±1 %).
  static const std::vector<DeviceModel> models{
      {"bmi160", "Bosch BMI160 (MetaWear boards)", "Bosch BMI160 (MetaWear boards): the settings' defaults", {}},
      {"mpu6050",
       "InvenSense MPU-6050",
       "InvenSense MPU-6050 (datasheet PS-MPU-6000A-00 rev. 3.4): accelerometer 400 µg/√Hz, zero-g ±80 mg, "
       "sensitivity ±3 %, cross-axis ±2 %; gyroscope 0.005 °/s/√Hz, sensitivity ±3 %, cross-axis ±2 %",
       {{"accel_noise_density_mps2_per_rthz", 400e-6 * kStandardGravity_mps2},
        {"gyro_noise_density_radps_per_rthz", 0.005 * kDegree_rad},
        {"uncalibrated_accel_bias_sigma_mps2", 0.080 * kStandardGravity_mps2},
        {"uncalibrated_accel_matrix_sigma", 0.03},
        {"uncalibrated_gyro_matrix_sigma", 0.03}}},
  };
  return models;
}

std::optional<Diagnostic> applyDevice(FilterSettings& settings, std::string_view name, const std::string& where) {
  const auto& models = deviceModels();
  const auto model = std::find_if(models.begin(), models.end(), [&](const DeviceModel& m) { return m.name == name; });
  if (model == models.end()) {
    std::string known;
    for (const DeviceModel& m : models) known += std::string(known.empty() ? "" : ", ") + std::string(m.name);
    return Diagnostic{where, 0, "unknown device '" + std::string(name) + "': expected one of " + known};
  }
  for (const auto& [setting, value] : model->settings) {
    if (auto error = setSetting(settings, setting, value)) return Diagnostic{where, 0, error->message};
  }
  return std::nullopt;
}

}  // namespace imutrace::nav
