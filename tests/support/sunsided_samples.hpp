#pragma once
// The inertial samples of one of sunsided's recordings (../shared/data/
// mpu6050-hmc5883l-rotations-sunsided: an MPU6050, accelerometer in g, gyroscope in °/s), read
// through a trial file without a calibration, as a user would first read them.

#include <QTemporaryDir>
#include <QTest>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "imutrace/io/trial_file.hpp"
#include "imutrace/nav/strapdown.hpp"

namespace imutrace::test {

inline std::vector<nav::InertialSample> sunsidedSamples(const std::filesystem::path& folder) {
  const QTemporaryDir dir;  // each test's own: suites run in parallel
  const std::filesystem::path trial_path = std::filesystem::path(dir.path().toStdString()) / "trial.json";
  std::ofstream(trial_path) << R"({"format": "imutrace-trial", "version": 1, "sensors": {"accelerometer": ")"
                            << (folder / "mpu6050_accelerometer.csv").string() << R"(", "gyroscope": ")"
                            << (folder / "mpu6050_gyroscope.csv").string() << R"("}})";
  auto file = loadTrialFile(trial_path.string());
  if (!file) qFatal("%s", file.error().str().c_str());
  auto trial = importTrial(*file);
  if (!trial) qFatal("%s", trial.error().str().c_str());
  auto samples = nav::inertialSamples(*trial);
  if (!samples) qFatal("%s", samples.error().str().c_str());
  return *samples;
}

}  // namespace imutrace::test
