// `imutrace-cli calibrate`: sensor calibration from a calibration recording.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "imutrace/calib/calibration.hpp"
#include "imutrace/io/calibration_file.hpp"
#include "imutrace/io/recordings.hpp"
#include "input_options.hpp"

namespace imutrace::cli {
namespace {

struct CalibrateOptions {
  InputOptions input;
  std::string out;
  double gravity_mps2 = 9.80665;
  double field_uT = 50;
};

void printSensor(const char* name, const SensorCalibration& c, const char* unit) {
  std::printf("%s: %s\n", name, c.verdict.c_str());
  if (!c.fitted) return;
  std::printf("  bias   [% .6g % .6g % .6g] %s\n", c.bias.x(), c.bias.y(), c.bias.z(), unit);
  if (!c.matrix_fitted) {
    std::printf("  matrix not measured (scale and misalignment keep the device's sigma)\n");
  } else {
    for (int r = 0; r < 3; ++r) {
      std::printf("  %s [% .6f % .6f % .6f]\n", r == 0 ? "matrix" : "      ", c.matrix(r, 0), c.matrix(r, 1),
                  c.matrix(r, 2));
    }
  }
  for (const char* key : {"rms_residual", "rms_residual_percent", "coverage", "condition"}) {
    if (c.quality.contains(key)) std::printf("  %-22s %.4g\n", key, c.quality[key].get<double>());
  }
}

int runCalibrate(const CalibrateOptions& o) {
  const auto trials = o.input.importAll();
  if (!trials) {
    std::cerr << trials.error().str() << "\n";
    return kExitBadInput;
  }
  CalibrationOptions options;
  options.gravity_mps2 = o.gravity_mps2;
  options.field_T = o.field_uT * 1e-6;
  const auto c = calibrate(trials->front(), options);
  if (!c) {
    std::cerr << c.error().str() << "\n";
    return kExitBadInput;
  }
  std::printf("%zu static poses in %s (gravity %.5f m/s^2, field %.2f uT)\n", c->poses.size(), c->source.c_str(),
              options.gravity_mps2, o.field_uT);
  const auto& residuals = c->accelerometer.quality.value("pose_residuals_mps2", std::vector<double>{});
  for (std::size_t i = 0; i < c->poses.size(); ++i) {
    std::printf("  pose %2zu  %8.2f-%8.2f s  %6zu samples", i + 1, c->poses[i].start_s, c->poses[i].end_s,
                c->poses[i].samples);
    if (i < residuals.size()) std::printf("  residual % .5f m/s^2", residuals[i]);
    std::printf("\n");
  }
  printSensor("accelerometer", c->accelerometer, "m/s^2");
  printSensor("gyroscope", c->gyroscope, "rad/s");
  printSensor("magnetometer", c->magnetometer, "T");
  if (!o.out.empty()) {
    if (const auto error = saveCalibration(*c, o.out)) {
      std::cerr << error->str() << "\n";
      return kExitBadInput;
    }
    std::printf("wrote %s\n", o.out.c_str());
  }
  return kExitOk;
}

}  // namespace

std::function<int()> addCalibrateCommand(CLI::App& app) {
  auto options = std::make_shared<CalibrateOptions>();
  CLI::App* cmd =
      app.add_subcommand("calibrate", "Calibrate accelerometer, gyroscope and magnetometer from a recording");
  addInputOptions(*cmd, options->input, "A calibration recording: trial file, MetaBase files or folder");
  cmd->add_option("--out", options->out, "The calibration file to write (imutrace-calibration JSON)");
  cmd->add_option("--gravity", options->gravity_mps2, "Local gravity, m/s^2")->capture_default_str();
  cmd->add_option("--field-uT", options->field_uT, "Local magnetic field magnitude, uT")->capture_default_str();
  return [options] { return runCalibrate(*options); };
}

}  // namespace imutrace::cli
