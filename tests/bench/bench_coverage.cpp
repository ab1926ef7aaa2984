// Whether the estimate's σ is a promise: families of simulated trials per rig, each with a
// calibrated device and with an uncalibrated one (the state a user is in before calibrating),
// processed as a user would (MetaBase export, trial file, `process`). Per family and axis: the
// end point's error (mean, sd) against its σ, the RMS error over the motion, the share of motion
// samples whose error lies within 1σ, 2σ and 3σ (a Gaussian gives 68.3, 95.4 and 99.7 %), the
// attitude's (tilts about the global x and y, heading about z) within 3σ, and the
// end point's NEES against its 95 % bounds; runs that failed (a detected divergence is a failure)
// and NaN are counted, never skipped silently; magnet passes found, false and wrongly fixed.
// A harness printing figures, not a timing benchmark.
//
//   bench_coverage [SEEDS] [FAMILY-SUBSTRING] [calibrated|uncalibrated|gyro-bias-only] [verbose]
//   [sim:PARAMETER=VALUE...] [SETTING=VALUE...]
// (simulator parameters for every family, filter settings over the trial's)
#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "imutrace/nav/process.hpp"
#include "rig_families.hpp"
#include "simulated_trial.hpp"
#include "simulation_figures.hpp"

using namespace imutrace;

namespace {

/// What one run gives.
/// Passes not used for one reason: all of them, and those the truth says were no pass.
struct NotUsed {
  int all = 0, no_pass = 0;
};

struct RunFigures {
  bool ok = false, nan = false;
  std::string failure;
  Eigen::Vector3d end_error = Eigen::Vector3d::Zero(), end_sigma = Eigen::Vector3d::Zero();
  double end_nees = 0;
  Eigen::Vector3d squared_error_sum = Eigen::Vector3d::Zero();
  Eigen::Array3i within[3] = {Eigen::Array3i::Zero(), Eigen::Array3i::Zero(), Eigen::Array3i::Zero()};
  Eigen::Array3i attitude_within_3 = Eigen::Array3i::Zero();  ///< tilts and heading within 3σ
  int motion_samples = 0;
  int passes_true = 0, passes_found = 0, passes_false = 0, fixes_used = 0, fixes_wrong = 0;
  double worst_sigmas = 0;  ///< the largest |error|/σ over the motion, any axis
  double worst_at_s = 0;
  std::string trace;                        ///< error and σ through the motion, every 50 ms (with `trace`)
  std::map<std::string, NotUsed> rejected;  ///< passes not used, by the reason's first words
};

/// Along-path distance of the truth at trial time t (linear between its samples).
double truthAlong(const sim::Simulation& s, const Eigen::Vector3d& d, double t) {
  const auto& truth = s.truth;
  const auto it =
      std::lower_bound(truth.begin(), truth.end(), t, [](const sim::TruthSample& a, double v) { return a.time_s < v; });
  const std::size_t i = std::clamp<std::size_t>(static_cast<std::size_t>(it - truth.begin()), 1, truth.size() - 1);
  const double u = std::clamp((t - truth[i - 1].time_s) / (truth[i].time_s - truth[i - 1].time_s), 0.0, 1.0);
  return d.dot((1 - u) * truth[i - 1].state.p_global_m + u * truth[i].state.p_global_m);
}

/// The magnets' passes by the truth: each time the along-path distance crosses a magnet.
int truePasses(const sim::Simulation& s, const Eigen::Vector3d& d) {
  int passes = 0;
  for (const double m : s.magnet_distances_m) {
    for (std::size_t k = 1; k < s.truth.size(); ++k) {
      const double a = d.dot(s.truth[k - 1].state.p_global_m) - m, b = d.dot(s.truth[k].state.p_global_m) - m;
      if ((a < 0) != (b < 0)) ++passes;
    }
  }
  return passes;
}

/// The frame whose attitude the estimate is, as a turn of the simulator's IMU frame. A calibrated
/// reading is M̂⁻¹·M times the true one; the calibration's convention (M̂⁻¹ upper triangular)
/// leaves the rotation part of that product, a few mrad of misalignment, in the calibrated frame
/// (the accelerometer's: the gyroscope's calibration carries gravity's directions between the
/// accelerometer's poses, so it is aligned to it). Without a calibration the filter's matrix
/// errors are states whose prior, zero with σ 0.6 %, includes the misalignment's rotation: its
/// attitude is of the simulator's frame, and its σ carries that prior.
Eigen::Quaterniond estimatedImuFrame(const test::SimulatedRun& run) {
  if (!run.calibration) return Eigen::Quaterniond::Identity();
  const Eigen::Matrix3d calibrated_from_true =
      run.calibration->accelerometer.matrix.inverse() * run.truth.stream(SensorKind::Accelerometer).errors.matrix;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(calibrated_from_true, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return Eigen::Quaterniond(svd.matrixU() * svd.matrixV().transpose());  // the polar decomposition's rotation
}

/// What the command line changes: simulator parameters and filter settings.
struct Overrides {
  sim::Parameters simulation;
  std::vector<std::pair<std::string, double>> settings;
};

RunFigures runOnce(const test::RigFamily& f, unsigned seed, test::Device device, const Overrides& overrides) {
  RunFigures out;
  const std::string name = std::string("imutrace-bench-coverage-") + f.scenario + "-" + std::to_string(seed) + "-" +
                           test::deviceName(device);
  sim::Parameters parameters = f.overrides;
  for (const auto& [key, value] : overrides.simulation) parameters[key] = value;
  auto run = test::simulatedRun(f.scenario, seed, parameters, name, device);
  if (!run) {
    out.failure = "simulation: " + run.error().str();
    return out;
  }
  if (*f.device != '\0') run->file.document["device"] = f.device;
  auto settings = nav::settingsForTrial(run->file);
  if (!settings) {
    out.failure = settings.error().message;
    return out;
  }
  for (const auto& [key, value] : overrides.settings) {
    if (auto error = nav::setSetting(*settings, key, value)) {
      out.failure = error->message;
      return out;
    }
  }
  const auto r = nav::processTrial(run->trial, run->file, *settings);
  if (!r) {
    out.failure = r.error().message;
    return out;
  }
  out.ok = true;
  const Eigen::Vector3d truth_final = *run->file.reference_final_position_m;
  out.end_error = r->final_position_m->value - truth_final;
  out.end_sigma = r->final_position_m->sigma;
  out.end_nees = out.end_error.dot(r->final_position_m->covariance.ldlt().solve(out.end_error));
  const sim::Simulation& s = run->truth;
  {
    // The device's errors as drawn, before any calibration (raw = M (true + bias)).
    const sim::DrawnErrors& a = s.stream(SensorKind::Accelerometer).errors;
    const sim::DrawnErrors& g = s.stream(SensorKind::Gyroscope).errors;
    const Eigen::Matrix3d m = a.matrix - Eigen::Matrix3d::Identity();
    char line[300];
    std::snprintf(line, sizeof line,
                  "    drawn: accelerometer bias [% .3f % .3f % .3f] m/s², M − I diagonal [% .4f % .4f % .4f], "
                  "gyroscope bias [% .4f % .4f % .4f] rad/s\n",
                  a.initial_bias.x(), a.initial_bias.y(), a.initial_bias.z(), m(0, 0), m(1, 1), m(2, 2),
                  g.initial_bias.x(), g.initial_bias.y(), g.initial_bias.z());
    out.trace += line;
  }
  const double from = test::eventTime(s, "motion_start");
  double to = test::eventTime(s, "motion_end");
  if (std::isnan(to)) to = test::eventTime(s, "rest");
  const nav::Trajectory& e = *r->estimate;
  const Eigen::Quaterniond imu_to_estimated = estimatedImuFrame(*run);
  const std::size_t n = std::min(e.size(), s.truth.size());
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d error = e.states[k].p_global_m - s.truth[k].state.p_global_m;
    const Eigen::Vector3d sigma = e.sigma_position_m[k];
    if (!error.allFinite() || !sigma.allFinite()) out.nan = true;
    if (s.truth[k].time_s < from || s.truth[k].time_s > to) continue;
    ++out.motion_samples;
    out.squared_error_sum += error.cwiseAbs2();
    for (int m = 0; m < 3; ++m) {
      out.within[m] += (error.array().abs() <= (m + 1) * sigma.array()).cast<int>();
    }
    // The attitude's error as a small rotation in the global frame (x, y tilt; z heading).
    const Eigen::AngleAxisd turn(e.states[k].q_global_imu *
                                 (s.truth[k].state.q_global_imu * imu_to_estimated.conjugate()).conjugate());
    const Eigen::Vector3d attitude_rad = turn.angle() * turn.axis();
    out.attitude_within_3 += (attitude_rad.array().abs() <= 3 * e.sigma_attitude_rad[k].array()).cast<int>();
    if (k % 5 == 0) {
      const Eigen::Vector3d attitude_mrad = 1e3 * attitude_rad;
      char line[260];
      std::snprintf(
          line, sizeof line,
          "    %7.2f s  error [% .4f % .4f % .4f]  σ [%.4f %.4f %.4f] m  attitude [% .1f % .1f % .1f] σ [%.1f "
          "%.1f %.1f] mrad\n",
          s.truth[k].time_s, error.x(), error.y(), error.z(), sigma.x(), sigma.y(), sigma.z(), attitude_mrad.x(),
          attitude_mrad.y(), attitude_mrad.z(), 1e3 * e.sigma_attitude_rad[k].x(), 1e3 * e.sigma_attitude_rad[k].y(),
          1e3 * e.sigma_attitude_rad[k].z());
      out.trace += line;
    }
    const double worst = (error.array().abs() / sigma.array().max(1e-12)).maxCoeff();
    if (worst > out.worst_sigmas) out.worst_sigmas = worst, out.worst_at_s = s.truth[k].time_s;
  }
  if (!out.end_error.allFinite() || !out.end_sigma.allFinite()) out.nan = true;
  if (run->file.path && !s.magnet_distances_m.empty()) {
    const Eigen::Vector3d& d = run->file.path->direction_global;
    out.passes_true = truePasses(s, d);
    const double spacing = s.parameters.at("magnet_spacing_m");
    for (const nav::LandmarkFix& fix : r->landmarks) {
      ++out.passes_found;
      const double along = truthAlong(s, d, fix.peak.time_s);
      const auto nearest =
          std::min_element(s.magnet_distances_m.begin(), s.magnet_distances_m.end(),
                           [&](double a, double b) { return std::abs(a - along) < std::abs(b - along); });
      // False: the truth was nowhere near a magnet then. A quarter of the spacing, as for a wrong
      // fix: at 3 m/s a true pass's peak lies 2–3 cm (7–9 ms) from its magnet.
      const bool is_false = std::abs(*nearest - along) > 0.25 * spacing;
      if (is_false) ++out.passes_false;
      char line[300];
      std::snprintf(line, sizeof line,
                    "    pass at %7.2f s: %5.1f µT over %zu samples, the truth at %.3f m (magnet %.2f m), %s %s\n",
                    fix.peak.time_s, 1e6 * fix.peak.excess_T, fix.peak.samples, along, *nearest,
                    fix.used ? "fixed at" : "not used:",
                    fix.used ? std::to_string(*fix.distance_m).c_str() : fix.reason.substr(0, 60).c_str());
      out.trace += line;
      if (!fix.used) {
        NotUsed& why = out.rejected[fix.reason.substr(0, fix.reason.find_first_of(":(0123456789"))];
        ++why.all;
        if (is_false) ++why.no_pass;
        continue;
      }
      ++out.fixes_used;
      if (std::abs(*fix.distance_m - *nearest) > 0.25 * spacing) ++out.fixes_wrong;
    }
  }
  return out;
}

void report(const test::RigFamily& f, test::Device device, const std::vector<RunFigures>& runs) {
  std::vector<const RunFigures*> ok;
  std::map<std::string, int> failures;
  int nan = 0;
  for (const RunFigures& r : runs) {
    if (r.nan) ++nan;
    if (r.ok)
      ok.push_back(&r);
    else
      ++failures[r.failure.substr(0, 90)];
  }
  std::printf("%s, %s device: %zu runs, %zu processed, %d with NaN\n", f.label, test::deviceName(device), runs.size(),
              ok.size(), nan);
  for (const auto& [why, count] : failures) std::printf("    failed %d×: %s\n", count, why.c_str());
  if (ok.empty()) return;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), sd = Eigen::Vector3d::Zero(), sigma = Eigen::Vector3d::Zero(),
                  squared = Eigen::Vector3d::Zero();
  Eigen::Array3d within[3] = {Eigen::Array3d::Zero(), Eigen::Array3d::Zero(), Eigen::Array3d::Zero()};
  Eigen::Array3d attitude_within = Eigen::Array3d::Zero();
  double nees = 0, samples = 0, worst = 0, worst_at = 0;
  unsigned worst_seed = 0;
  int passes_true = 0, found = 0, false_found = 0, used = 0, wrong = 0;
  std::map<std::string, NotUsed> rejected;
  for (const RunFigures* r : ok) {
    mean += r->end_error, sigma += r->end_sigma, nees += r->end_nees;
    squared += r->squared_error_sum, samples += r->motion_samples;
    for (int m = 0; m < 3; ++m) within[m] += r->within[m].cast<double>();
    attitude_within += r->attitude_within_3.cast<double>();
    if (r->worst_sigmas > worst) {
      worst = r->worst_sigmas, worst_at = r->worst_at_s;
      worst_seed = static_cast<unsigned>(r - runs.data()) + 1;
    }
    passes_true += r->passes_true, found += r->passes_found, false_found += r->passes_false;
    used += r->fixes_used, wrong += r->fixes_wrong;
    for (const auto& [why, count] : r->rejected) rejected[why].all += count.all, rejected[why].no_pass += count.no_pass;
  }
  const double n = static_cast<double>(ok.size());
  mean /= n, sigma /= n;
  for (const RunFigures* r : ok) sd += (r->end_error - mean).cwiseAbs2();
  if (ok.size() > 1) sd = (sd / (n - 1)).cwiseSqrt();
  const auto row = [](const char* what, const Eigen::Vector3d& a, const Eigen::Vector3d* b = nullptr) {
    std::printf("    %-26s", what);
    for (int i = 0; i < 3; ++i) {
      if (b)
        std::printf("  % .4f (%.4f)", a[i], (*b)[i]);
      else
        std::printf("  % .4f         ", a[i]);
    }
    std::printf("\n");
  };
  std::printf("    %-26s  %-16s  %-16s  %-16s\n", "", "X", "Y", "Z");
  row("end error, m: mean (sd)", mean, &sd);
  row("  its σ, m (mean)", sigma);
  const Eigen::Vector3d rms = (squared / std::max(samples, 1.0)).cwiseSqrt();
  row("RMS over the motion, m", rms);
  const char* labels[3] = {"within 1σ, % (68.3)", "within 2σ, % (95.4)", "within 3σ, % (99.7)"};
  for (int m = 0; m < 3; ++m) row(labels[m], (100.0 * within[m] / std::max(samples, 1.0)).matrix());
  row("attitude within 3σ, %", (100.0 * attitude_within / std::max(samples, 1.0)).matrix());
  const auto [low, high] = test::neesMeanBounds(3, ok.size());
  std::printf("    end NEES: mean %.2f, 95 %% bounds for the mean of %zu [%.2f, %.2f]\n", nees / n, ok.size(), low,
              high);
  std::printf("    worst over the motion: %.1f σ (seed %u at %.2f s)\n", worst, worst_seed, worst_at);
  if (passes_true > 0) {
    std::printf("    magnet passes: %d by the truth, %d found, %d false, %d fixes used, %d wrong\n", passes_true, found,
                false_found, used, wrong);
    for (const auto& [why, count] : rejected)
      std::printf("      not used %d× (%d false): %s\n", count.all, count.no_pass, why.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  unsigned seeds = 30;
  std::string only;
  Overrides overrides;
  bool verbose = false, trace = false;
  std::vector<test::Device> devices{test::Device::Calibrated, test::Device::Uncalibrated};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.starts_with("-")) continue;  // Google Benchmark's options (dev.sh passes them to every bench)
    const auto eq = arg.find('=');
    if (eq != std::string::npos) {
      const double value = std::atof(arg.c_str() + eq + 1);
      if (arg.starts_with("sim:"))
        overrides.simulation[arg.substr(4, eq - 4)] = value;
      else
        overrides.settings.emplace_back(arg.substr(0, eq), value);
    } else if (arg == "verbose" || arg == "trace") {
      verbose = true;
      trace = arg == "trace";
    } else if (arg == "calibrated" || arg == "uncalibrated" || arg == "gyro-bias-only") {
      devices = {arg == "calibrated"     ? test::Device::Calibrated
                 : arg == "uncalibrated" ? test::Device::Uncalibrated
                                         : test::Device::GyroscopeBiasOnly};
    } else if (!arg.empty() && std::all_of(arg.begin(), arg.end(), ::isdigit)) {
      seeds = static_cast<unsigned>(std::max(1, std::atoi(arg.c_str())));
    } else {
      only = arg;
    }
  }
  const std::vector<test::RigFamily> families = test::coverageFamilies();
  const auto start = std::chrono::steady_clock::now();
  std::printf("σ coverage over %u seeds per family and device (seed k: sensor_seed k).\n\n", seeds);
  for (const test::RigFamily& f : families) {
    if (!only.empty() && std::string(f.label).find(only) == std::string::npos) continue;
    for (const test::Device device : devices) {
      std::vector<RunFigures> runs(seeds);
      std::atomic<unsigned> next{0};
      const auto work = [&] {
        for (unsigned i; (i = next++) < seeds;) runs[i] = runOnce(f, i + 1, device, overrides);
      };
      std::thread helper(work);
      work();
      helper.join();
      if (verbose) {
        for (unsigned i = 0; i < seeds; ++i) {
          const RunFigures& r = runs[i];
          std::printf(
              "  seed %2u: %s end error [% .4f % .4f % .4f] σ [%.4f %.4f %.4f], worst %.1f σ at %.2f s, %d/%d "
              "fixes wrong %s\n",
              i + 1, r.ok ? "ok" : "FAILED", r.end_error.x(), r.end_error.y(), r.end_error.z(), r.end_sigma.x(),
              r.end_sigma.y(), r.end_sigma.z(), r.worst_sigmas, r.worst_at_s, r.fixes_wrong, r.fixes_used,
              r.failure.c_str());
          if (trace) std::printf("%s", r.trace.c_str());
        }
      }
      report(f, device, runs);
      std::fflush(stdout);
    }
    std::printf("\n");
  }
  std::printf("%.1f s in all\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}
