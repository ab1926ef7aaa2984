#pragma once
// A simulation as a user meets it: written as a MetaBase export, then imported from its trial
// file (so the rounding, the stamps and the clock model are all in the way).

#include <filesystem>
#include <optional>
#include <string>

#include "imutrace/calib/calibration.hpp"
#include "imutrace/io/simulation_files.hpp"
#include "imutrace/io/trial_file.hpp"
#include "imutrace/sim/simulator.hpp"

namespace imutrace::test {

/// Writes `simulation` into a fresh temporary folder named `name`, imports it, removes the folder.
inline Expected<Trial> throughExport(const sim::Simulation& simulation, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  if (auto error = sim::writeSimulation(simulation, dir.string())) return *error;
  auto file = loadTrialFile((dir / "trial.json").string());
  auto trial = file ? importTrial(*file) : Expected<Trial>(file.error());
  std::filesystem::remove_all(dir);
  return trial;
}

}  // namespace imutrace::test

namespace imutrace::test {

/// A simulated trial as a lab records it: the device (its fixed errors drawn from `seed`) is
/// first calibrated from a simulated calibration recording (unless Device::Uncalibrated: a user
/// who has not calibrated yet), then records the trial, which is exported, read back through its
/// trial file and calibrated.
struct SimulatedRun {
  sim::Simulation truth;
  TrialFile file;
  Trial trial;
  std::optional<Calibration> calibration;  ///< applied to `trial`; none for an uncalibrated device
};

/// GyroscopeBiasOnly: calibrated, but the gyroscope's matrix left as it came, as a calibration
/// whose poses' turns do not determine it gives (the gyroscope's bias alone measured).
enum class Device { Calibrated, Uncalibrated, GyroscopeBiasOnly };

inline const char* deviceName(Device device) {
  return device == Device::Calibrated     ? "calibrated"
         : device == Device::Uncalibrated ? "uncalibrated"
                                          : "gyro-bias-only";
}

/// `calibration` as if its turns had not determined the gyroscope's matrix: identity, and the
/// bias the poses' mean raw rate.
inline void keepGyroscopeBiasOnly(Calibration& calibration) {
  Eigen::Vector3d rate_sum = Eigen::Vector3d::Zero();
  double samples = 0;
  for (const StaticPose& p : calibration.poses) {
    rate_sum += p.gyro_mean * static_cast<double>(p.samples), samples += static_cast<double>(p.samples);
  }
  calibration.gyroscope.matrix.setIdentity();
  calibration.gyroscope.bias = rate_sum / samples;
  calibration.gyroscope.matrix_fitted = false;
}

/// The calibration of the simulated device `seed` from its own simulated calibration recording,
/// with the sensors' and the logger's parameters among a trial's `overrides` (the same device;
/// its link's losses and the trial's motion are the trial's own).
inline Expected<Calibration> deviceCalibration(unsigned seed, const std::string& name,
                                               const sim::Parameters& trial_overrides = {}) {
  sim::Parameters overrides{{"sensor_seed", seed}};
  for (const auto& [key, value] : trial_overrides) {
    for (const char* prefix : {"accel_", "gyro_", "mag_", "imu_", "host_read", "perfect"}) {
      if (key.starts_with(prefix)) overrides[key] = value;
    }
  }
  const auto recording = sim::simulate("calibration", seed + 1000, overrides);
  if (!recording) return recording.error();
  const auto calibration_trial = throughExport(*recording, name + "-calibration");
  if (!calibration_trial) return calibration_trial.error();
  const sim::Parameters& p = recording->parameters;
  CalibrationOptions options;
  options.gravity_mps2 = p.at("gravity_mps2");
  options.field_T = 1e-6 * Eigen::Vector3d(p.at("field_x_uT"), p.at("field_y_uT"), p.at("field_z_uT")).norm();
  return calibrate(*calibration_trial, options);
}

inline Expected<SimulatedRun> simulatedRun(const std::string& scenario, unsigned seed, sim::Parameters overrides,
                                           const std::string& name, Device device = Device::Calibrated) {
  overrides["sensor_seed"] = seed;
  std::optional<Calibration> calibration;
  if (device != Device::Uncalibrated) {
    auto fitted = deviceCalibration(seed, name, overrides);
    if (!fitted) return fitted.error();
    calibration = std::move(*fitted);
    if (device == Device::GyroscopeBiasOnly) keepGyroscopeBiasOnly(*calibration);
  }
  auto simulation = sim::simulate(scenario, seed, overrides);
  if (!simulation) return simulation.error();
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  if (auto error = sim::writeSimulation(*simulation, dir.string())) return *error;
  auto file = loadTrialFile((dir / "trial.json").string());
  if (!file) return file.error();
  auto trial = importTrial(*file);
  std::filesystem::remove_all(dir);
  if (!trial) return trial.error();
  if (calibration) applyCalibration(*calibration, *trial);
  return SimulatedRun{std::move(*simulation), std::move(*file), std::move(*trial), std::move(calibration)};
}

inline Expected<SimulatedRun> calibratedRun(const std::string& scenario, unsigned seed, sim::Parameters overrides,
                                            const std::string& name) {
  return simulatedRun(scenario, seed, std::move(overrides), name, Device::Calibrated);
}

}  // namespace imutrace::test
