// The accuracy of the trajectory engine over the simulator's scenarios, printed beside the
// thesis's Table 7.2 (a harness, not a timing benchmark). Each run is what a lab would do:
// calibrate the device from a calibration recording, record the trial, export it as MetaBase
// CSVs, read it back, process it. Per scenario and axis: mean and standard deviation of the
// final-position error over the seeds, with and without the filter; the filter's own σ; the
// exit error for the pipe; the along-path error where magnets are; and the normalised
// estimation error squared (NEES) of the final position against its 95 % bounds.
#include <Eigen/Cholesky>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "imutrace/nav/process.hpp"
#include "rig_families.hpp"
#include "simulated_trial.hpp"
#include "simulation_figures.hpp"

using namespace imutrace;

namespace {

struct Case {
  const char* label;
  const char* scenario;
  sim::Parameters overrides;
  const char* thesis;  ///< Table 7.2 row, m: w/ KF and w/o KF per axis, mean (sd)
};

struct Stats {
  std::vector<Eigen::Vector3d> values;
  [[nodiscard]] Eigen::Vector3d mean() const {
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (const auto& v : values) m += v;
    return values.empty() ? m : m / static_cast<double>(values.size());
  }
  [[nodiscard]] Eigen::Vector3d sd() const {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    const Eigen::Vector3d m = mean();
    for (const auto& v : values) s += (v - m).cwiseAbs2();
    return values.size() < 2 ? s : (s / static_cast<double>(values.size() - 1)).cwiseSqrt();
  }
};

/// The truth's position at trial time t (linear between its 100 Hz samples).
Eigen::Vector3d truthAt(const sim::Simulation& s, double t) {
  const auto& truth = s.truth;
  std::size_t i = 1;
  while (i + 1 < truth.size() && truth[i].time_s < t) ++i;
  const double u = std::clamp((t - truth[i - 1].time_s) / (truth[i].time_s - truth[i - 1].time_s), 0.0, 1.0);
  return (1 - u) * truth[i - 1].state.p_global_m + u * truth[i].state.p_global_m;
}

void printRow(const char* what, const Stats& s, const char* unit_note = "") {
  const Eigen::Vector3d m = s.mean(), d = s.sd();
  std::printf("    %-22s", what);
  for (int a = 0; a < 3; ++a) std::printf("  % .4f (%.4f)", m[a], d[a]);
  std::printf("%s\n", unit_note);
}

}  // namespace

int main(int argc, char** argv) {
  // bench_accuracy [SEEDS] [NAME=VALUE...]: the filter settings given override the trial's;
  // options of Google Benchmark's (dev.sh passes them to every bench) are ignored.
  unsigned seeds = 10;
  std::vector<std::pair<std::string, double>> overrides;
  for (int i = 1; i < argc; ++i) {
    const std::string set = argv[i];
    if (set.starts_with("-")) continue;
    if (set.find('=') == std::string::npos) {
      seeds = static_cast<unsigned>(std::max(1, std::atoi(set.c_str())));
      continue;
    }
    const auto eq = set.find('=');
    if (eq == std::string::npos) return 2;
    overrides.emplace_back(set.substr(0, eq), std::atof(set.c_str() + eq + 1));
  }
  std::vector<Case> cases{
      {"Exp 1, rail straight A to B",
       "rail-straight",
       {{"round_trip", 0}},
       "0.002 (0.004) 0.188 (0.015) | 0.010 (0.016) 0.044 (0.063) | 0.086 (0.096) 0.502 (0.781)"},
      {"Exp 2, rail roll A to B",
       "rail-roll",
       {{"round_trip", 0}},
       "0.177 (0.087) 1.225 (0.197) | 0.007 (0.003) 0.279 (0.099) | 0.012 (0.540) 0.050 (0.021)"},
      {"Exp 3, rail spin A to B",
       "rail-spin",
       {{"round_trip", 0}},
       "0.102 (0.1435) 11.201 (3.183) | 0.018 (0.001) 10.895 (2.311) | 0.041 (0.011) 2.645 (0.182)"},
  };
  for (const test::RigFamily& f : test::rigFamilies()) cases.push_back({f.label, f.scenario, f.overrides, nullptr});

  std::printf("Final-position error, m, per axis X Y Z: mean (standard deviation) over %u seeds.\n", seeds);
  std::printf("Thesis Table 7.2 (10 runs; its w/ KF columns repeat Table 6.2, treat as indicative) beside it.\n\n");
  const auto start = std::chrono::steady_clock::now();
  for (const Case& c : cases) {
    Stats filtered, baseline, sigma, exit_error, exit_sigma;
    double nees_sum = 0, exit_nees_sum = 0, exit_time_sum = 0, exit_time_sq = 0, along_worst = 0, along_sq = 0;
    std::size_t along_n = 0, used = 0, found = 0;
    for (unsigned seed = 1; seed <= seeds; ++seed) {
      auto run = test::calibratedRun(c.scenario, seed, c.overrides, "imutrace-bench-accuracy");
      if (!run) {
        std::fprintf(stderr, "%s\n", run.error().str().c_str());
        return 1;
      }
      auto settings = nav::settingsForTrial(run->file);
      for (const auto& [name, value] : overrides) {
        if (auto error = nav::setSetting(*settings, name, value)) {
          std::fprintf(stderr, "%s\n", error->message.c_str());
          return 1;
        }
      }
      const auto r = nav::processTrial(run->trial, run->file, *settings);
      if (!r) {
        std::fprintf(stderr, "%s seed %u: %s\n", c.label, seed, r.error().str().c_str());
        return 1;
      }
      const Eigen::Vector3d truth_final = *run->file.reference_final_position_m;
      const Eigen::Vector3d e = r->final_position_m->value - truth_final;
      filtered.values.push_back(e);
      sigma.values.push_back(r->final_position_m->sigma);
      baseline.values.push_back(r->baseline.states[r->final_sample].p_global_m - truth_final);
      nees_sum += e.dot(r->final_position_m->covariance.ldlt().solve(e));
      if (r->exit_position_m) {
        const Eigen::Vector3d truth_exit = truthAt(run->truth, test::eventTime(run->truth, "pipe_exit"));
        const Eigen::Vector3d e_exit = r->exit_position_m->value - truth_exit;
        exit_error.values.push_back(e_exit);
        exit_sigma.values.push_back(r->exit_position_m->sigma);
        exit_nees_sum += e_exit.dot(r->exit_position_m->covariance.ldlt().solve(e_exit));
        const double dt = *r->exit_time_s - test::eventTime(run->truth, "pipe_exit");
        exit_time_sum += dt, exit_time_sq += dt * dt;
      }
      // Along the path, over the stretch the used magnets span.
      double first = INFINITY, last = -INFINITY;
      for (const auto& f : r->landmarks) {
        found += 1;
        if (!f.used) continue;
        used += 1;
        first = std::min(first, f.peak.time_s), last = std::max(last, f.peak.time_s);
      }
      const Eigen::Vector3d& d = run->file.path->direction_global;
      for (std::size_t k = 0; k < r->estimate->size(); ++k) {
        const double t = r->estimate->time_s[k];
        if (t < first || t > last) continue;
        const double error = d.dot(r->estimate->states[k].p_global_m - run->truth.truth[k].state.p_global_m);
        along_worst = std::max(along_worst, std::abs(error));
        along_sq += error * error;
        ++along_n;
      }
    }
    std::printf("%s\n", c.label);
    std::printf("    %-22s  %-16s  %-16s  %-16s\n", "", "X", "Y", "Z");
    printRow("filter + smoother", filtered);
    printRow("  its own sigma", sigma);
    printRow("base algorithm", baseline);
    if (!exit_error.values.empty()) {
      printRow("exit, filter", exit_error);
      printRow("  its own sigma", exit_sigma);
      const double n = static_cast<double>(exit_error.values.size());
      std::printf("    exit timed %.1f ms (RMS %.1f ms) from the truth; exit NEES: mean %.2f\n",
                  1e3 * exit_time_sum / n, 1e3 * std::sqrt(exit_time_sq / n), exit_nees_sum / n);
    }
    if (c.thesis != nullptr) std::printf("    thesis (w/ KF w/o KF per axis): %s\n", c.thesis);
    if (along_n > 0) {
      std::printf("    along the path between magnets: RMS %.4f m, worst %.4f m (%zu of %zu passes used)\n",
                  std::sqrt(along_sq / static_cast<double>(along_n)), along_worst, used, found);
    }
    const auto [low, high] = test::neesMeanBounds(3, seeds);
    std::printf("    final-position NEES: mean %.2f, 95 %% bounds for the mean of %u [%.2f, %.2f]\n\n",
                nees_sum / seeds, seeds, low, high);
  }
  std::printf("%.1f s in all\n", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}
