// Figures of the calibration and noise identification against the simulator's truth, printed
// as a table (a harness, not a timing benchmark): 10 simulated calibration recordings and one
// 20-minute static recording, each through its MetaBase export, as a user would run them.
#include <Eigen/Geometry>
#include <chrono>
#include <cstdio>

#include "imutrace/calib/allan.hpp"
#include "imutrace/calib/calibration.hpp"
#include "imutrace/conventions.hpp"
#include "imutrace/sim/simulator.hpp"
#include "simulated_trial.hpp"

using namespace imutrace;

namespace {

Trial exported(const sim::Simulation& s, const std::string& name) {
  auto trial = imutrace::test::throughExport(s, name);
  if (!trial) {
    std::fprintf(stderr, "%s\n", trial.error().str().c_str());
    std::exit(1);
  }
  return std::move(*trial);
}

struct Figure {
  const char* name;
  double target;
  double worst = 0, sum = 0;
  void add(double v) { worst = std::max(worst, v), sum += v; }
};

}  // namespace

int main() {
  Figure figures[] = {{"accelerometer bias error, m/s^2", 0.005}, {"accelerometer M·Mt error (max element)", 2e-3},
                      {"gyroscope bias error, deg/s", 0.03},      {"gyroscope M error (max element)", 2e-3},
                      {"magnetometer hard iron error, uT", 0.5},  {"magnetometer M·Mt error (max element)", 1e-2}};
  double seconds = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const auto s = *sim::simulate("calibration", seed);
    const Trial trial = exported(s, "imutrace-bench-calibration");
    const auto& p = s.parameters;
    const CalibrationOptions options{
        .gravity_mps2 = p.at("gravity_mps2"),
        .field_T = 1e-6 * Eigen::Vector3d(p.at("field_x_uT"), p.at("field_y_uT"), p.at("field_z_uT")).norm()};
    const auto start = std::chrono::steady_clock::now();
    const auto c = *calibrate(trial, options);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto& acc = s.stream(SensorKind::Accelerometer).errors;
    const Eigen::Matrix3d rotation = c.accelerometer.matrix.inverse() * acc.matrix;  // fitted frame vs true frame
    figures[0].add((c.accelerometer.bias - rotation * 0.5 * (acc.initial_bias + acc.final_bias)).norm());
    figures[1].add((c.accelerometer.matrix * c.accelerometer.matrix.transpose() - acc.matrix * acc.matrix.transpose())
                       .cwiseAbs()
                       .maxCoeff());
    const auto& gyro = s.stream(SensorKind::Gyroscope).errors;
    figures[2].add((c.gyroscope.bias - rotation * 0.5 * (gyro.initial_bias + gyro.final_bias)).cwiseAbs().maxCoeff() *
                   180 / kPi);
    figures[3].add((c.gyroscope.matrix - gyro.matrix * rotation.transpose()).cwiseAbs().maxCoeff());
    const auto& mag = s.stream(SensorKind::Magnetometer).errors;
    figures[4].add((c.magnetometer.matrix * c.magnetometer.bias - mag.matrix * mag.initial_bias).cwiseAbs().maxCoeff() *
                   1e6);
    figures[5].add((c.magnetometer.matrix * c.magnetometer.matrix.transpose() - mag.matrix * mag.matrix.transpose())
                       .cwiseAbs()
                       .maxCoeff());
  }
  std::printf("Calibration, 10 simulated recordings (14 poses, 84 s each), through the MetaBase export\n");
  std::printf("%-42s %12s %12s %12s\n", "figure", "mean", "worst", "target");
  for (const auto& f : figures) std::printf("%-42s %12.5f %12.5f %12.5f\n", f.name, f.sum / 10, f.worst, f.target);
  std::printf("calibrate() time per recording: %.1f ms\n\n", 1e3 * seconds / 10);

  const auto s = *sim::simulate("static", 11, {{"duration_s", 1200}});
  const Trial trial = exported(s, "imutrace-bench-allan");
  const auto start = std::chrono::steady_clock::now();
  const auto report = *identifyNoise(trial);
  const double allan_ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto& p = s.parameters;
  std::printf("Allan deviation, simulated 20-minute static recording (%.0f ms for 6 axes)\n", allan_ms);
  std::printf("%-14s %4s %14s %14s %8s %14s %14s %8s\n", "sensor", "axis", "N found", "N true", "error", "K found",
              "K true", "error");
  for (const auto& sensor : report.sensors) {
    const bool accel = sensor.name == "accelerometer";
    const double n = accel ? p.at("accel_noise_ug_per_rthz") * 1e-6 * kStandardGravity_mps2
                           : p.at("gyro_noise_dps_per_rthz") * kPi / 180;
    const double k = accel ? p.at("accel_bias_walk_ug_per_rts") * 1e-6 * kStandardGravity_mps2
                           : p.at("gyro_bias_walk_dps_per_rts") * kPi / 180;
    for (int a = 0; a < 3; ++a) {
      const AllanTerms& t = sensor.terms[a];
      std::printf("%-14s %4c %14.4g %14.4g %7.1f%% %14.4g %14.4g %7.1f%%\n", sensor.name.c_str(), "xyz"[a],
                  t.white_noise_density, n, 100 * (t.white_noise_density / n - 1), t.rate_random_walk, k,
                  100 * (t.rate_random_walk / k - 1));
    }
  }
  return 0;
}
