// Speed and memory of the trajectory engine (Google Benchmark):
//  - processTrial (phases, base algorithm, magnet passes, filter and smoother) over a one-hour
//    pipe trial already imported, repeated: samples per second, with and without the smoother.
//    Freed memory is kept in the process (mallopt), so the figure is the computation's: this
//    machine's first touch of fresh memory (~2.8 ms/MB) is in the CLI's figure below;
//  - `imutrace-cli process` of a one-hour 100 Hz trial (the pipe trial with an hour of rest
//    before it), run as the user runs it: wall time and the child's peak resident memory.
// Targets (issue 4): ≥ 1 million samples/s for filter plus smoother on one core; the one-hour
// trial in under 3 s and under 500 MB.
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>

#include "imutrace/io/calibration_file.hpp"
#include "imutrace/io/simulation_files.hpp"
#include "imutrace/nav/process.hpp"
#include "imutrace/sim/simulator.hpp"
#include "simulated_trial.hpp"

namespace fs = std::filesystem;
using namespace imutrace;

namespace {

/// A simulated pipe trial written as a MetaBase export with its device's calibration file, as a
/// lab would have it; its trial file's path.
fs::path writtenTrial(const std::string& name, double prior_static_s) {
  const fs::path dir = fs::temp_directory_path() / name;
  if (fs::exists(dir / "trial.json")) return dir / "trial.json";
  constexpr unsigned kDevice = 1;
  const auto calibration = test::deviceCalibration(kDevice, name);
  const auto s =
      sim::simulate("pipe", 1, {{"prior_static_s", prior_static_s}, {"magnet_count", 19}, {"sensor_seed", kDevice}});
  if (!calibration || !s || sim::writeSimulation(*s, dir.string()) ||
      saveCalibration(*calibration, (dir / "calibration.json").string())) {
    std::abort();
  }
  auto file = loadTrialFile((dir / "trial.json").string());
  file->calibration = dir / "calibration.json";
  if (saveTrialFile(*file, file->location)) std::abort();
  return dir / "trial.json";
}

void BM_ProcessTrial(benchmark::State& state) {
  const auto file = loadTrialFile(writtenTrial("imutrace-bench-pipe-1h", 3600 - 22).string());
  const auto trial = importTrial(*file);
  nav::FilterSettings settings;
  settings.smoother = state.range(0) != 0;
  std::size_t samples = 0;
  for (auto _ : state) {
    const auto result = nav::processTrial(*trial, *file, settings);
    if (!result) {
      state.SkipWithError(result.error().str().c_str());
      return;
    }
    samples += result->estimate->size();
    benchmark::DoNotOptimize(result->final_position_m);
  }
  state.counters["samples_per_s"] = benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ProcessTrial)->Arg(1)->Arg(0)->ArgName("smoother")->Unit(benchmark::kMillisecond)->Iterations(4);

void BM_ProcessOneHourTrialWithTheCli(benchmark::State& state) {
  const fs::path trial = writtenTrial("imutrace-bench-pipe-1h", 3600 - 22);
  const fs::path out = fs::temp_directory_path() / "imutrace-bench-pipe-1h-out";
  const std::string command =
      std::string(IMUTRACE_CLI) + " process " + trial.string() + " --out " + out.string() + " > /dev/null";
  for (auto _ : state) {
    if (std::system(command.c_str()) != 0) {
      state.SkipWithError("imutrace-cli process failed");
      return;
    }
  }
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  state.counters["peak_rss_MB"] = static_cast<double>(usage.ru_maxrss) / 1024.0;
}
BENCHMARK(BM_ProcessOneHourTrialWithTheCli)->Unit(benchmark::kSecond)->Iterations(2);

}  // namespace

int main(int argc, char** argv) {
  mallopt(M_MMAP_THRESHOLD, 1 << 30);  // large blocks from the heap, not fresh mappings
  mallopt(M_TRIM_THRESHOLD, -1);       // and the heap never given back
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
