// A study's wall time with one job and with two (Google Benchmark): three groups of ten simulated
// trials (the straight and rolling rails' round trips and the pipe with its magnets), one device
// calibrated from its own recording, read from a study file and processed with their outputs
// written, as `imutrace-cli study --out` does. Target (issue 12): two jobs take at most 0.6 of
// one job's time on this 2-core machine; `wall_ratio` is the second run's time over the first's.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "imutrace/io/calibration_file.hpp"
#include "imutrace/io/simulation_files.hpp"
#include "imutrace/io/study_outputs.hpp"
#include "imutrace/nav/study.hpp"
#include "imutrace/sim/simulator.hpp"
#include "simulated_trial.hpp"

namespace fs = std::filesystem;
using namespace imutrace;

namespace {

/// The study's file, its trials written beside it once.
fs::path writtenStudy() {
  const fs::path dir = fs::temp_directory_path() / "imutrace-bench-study";
  if (fs::exists(dir / "study.json")) return dir / "study.json";
  constexpr unsigned kDevice = 3;
  fs::create_directories(dir);
  const auto calibration = test::deviceCalibration(kDevice, "imutrace-bench-study-device");
  if (!calibration || saveCalibration(*calibration, (dir / "calibration.json").string())) std::abort();
  const std::pair<const char*, sim::Parameters> groups[] = {
      {"rail-straight", {}}, {"rail-roll", {}}, {"pipe", {{"magnet_count", 19}}}};
  for (const auto& [scenario, parameters] : groups) {
    for (unsigned seed = 1; seed <= 10; ++seed) {
      sim::Parameters p = parameters;
      p["sensor_seed"] = kDevice;
      const auto s = sim::simulate(scenario, seed, p);
      if (!s || sim::writeSimulation(*s, (dir / scenario / ("seed-" + std::to_string(seed))).string())) std::abort();
    }
  }
  std::ofstream(dir / "study.json") << R"({"format": "imutrace-study", "version": 1, "name": "three rigs",
    "shared": {"calibration": "calibration.json"},
    "groups": [{"name": "straight rail", "trials": ["rail-straight"]},
               {"name": "rolling rail", "trials": ["rail-roll"]},
               {"name": "pipe", "trials": ["pipe"]}]})";
  return dir / "study.json";
}

double one_job_s = 0;

void BM_Study(benchmark::State& state) {
  const auto study = loadStudyFile(writtenStudy().string());
  if (!study) {
    state.SkipWithError(study.error().str().c_str());
    return;
  }
  const auto jobs = static_cast<unsigned>(state.range(0));
  const std::string out = (fs::temp_directory_path() / ("imutrace-bench-study-out-" + std::to_string(jobs))).string();
  double seconds = 0;
  std::size_t failed = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const auto rows = nav::processStudy(*study, {}, jobs, out);
    if (nav::writeStudyOutputs(rows, {.name = study->name, .study_file = study->location.string()}, out)) std::abort();
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    failed =
        static_cast<std::size_t>(std::count_if(rows.begin(), rows.end(), [](const auto& r) { return !r.processed(); }));
  }
  if (failed > 0) state.SkipWithError("trials of the study failed");
  seconds /= static_cast<double>(state.iterations());
  if (jobs == 1) one_job_s = seconds;
  state.counters["trials"] = 30;
  state.counters["failed"] = static_cast<double>(failed);
  if (jobs > 1 && one_job_s > 0) state.counters["wall_ratio"] = seconds / one_job_s;
}
BENCHMARK(BM_Study)->Arg(1)->Arg(2)->ArgName("jobs")->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
