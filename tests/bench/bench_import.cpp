// Import throughput: a generated MetaBase-style accelerometer file of about 300 MB (100 Hz,
// millisecond epochs, values with three decimals), read and clock-fitted as `info` does.
// Prints MB/s (bytes of file per second) and the peak resident memory of the process.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "imutrace/io/metabase.hpp"
#include "imutrace/sim/epoch_stamping.hpp"
#include "imutrace/trial.hpp"

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kRows = 5'000'000;  // about 14 hours at 100 Hz, 300 MB

const fs::path& generatedFile() {
  static const fs::path file = [] {
    const fs::path path =
        fs::temp_directory_path() /
        "imutrace-bench_MetaWear_2019-09-14T13.41.43.335_F1E55E2FE95F_Accelerometer_100.000Hz_1.4.5.csv";
    std::FILE* out = std::fopen(path.c_str(), "wb");
    std::fputs("epoch (ms),time (-05:00),elapsed (s),x-axis (g),y-axis (g),z-axis (g)\n", out);
    imutrace::sim::StampingSpec spec;
    spec.samples = kRows;
    spec.drift_ppm = 120;
    spec.drop_runs = {{1'000'000, 5}, {3'000'000, 40}};
    const auto epochs = imutrace::sim::stampEpochs(spec);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.02);
    for (std::size_t i = 0; i < epochs.epochs_s.size(); ++i) {
      const double elapsed = epochs.epochs_s[i] - epochs.epochs_s[0];
      std::fprintf(out, "%lld,2019-09-14T13:41:43.468,%.3f,%.3f,%.3f,%.3f\n", std::llround(epochs.epochs_s[i] * 1e3),
                   elapsed, 0.02 + noise(rng), -0.01 + noise(rng), 1.0 + noise(rng));
    }
    std::fclose(out);
    return path;
  }();
  return file;
}

double peakResidentMegabytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // kilobytes on Linux
}

void BM_ImportMetaBaseWithClockModel(benchmark::State& state) {
  const fs::path& file = generatedFile();
  const auto bytes = static_cast<std::int64_t>(fs::file_size(file));
  std::size_t samples = 0, dropped = 0;
  for (auto _ : state) {
    auto stream = imutrace::readMetaBaseCsv(file.string());
    if (!stream) {
      state.SkipWithError(stream.error().str().c_str());
      return;
    }
    std::vector<imutrace::SensorStream> streams;
    streams.push_back(std::move(*stream));
    auto trial = imutrace::assembleTrial("bench", std::move(streams));
    samples = trial->streams.front().size();
    dropped = trial->streams.front().clock.dropped;
    benchmark::DoNotOptimize(trial);
  }
  state.SetBytesProcessed(bytes * state.iterations());
  state.counters["file_MB"] = static_cast<double>(bytes) / 1e6;
  state.counters["samples"] = static_cast<double>(samples);
  state.counters["dropped_found"] = static_cast<double>(dropped);
  state.counters["peak_RSS_MB"] = peakResidentMegabytes();
}
BENCHMARK(BM_ImportMetaBaseWithClockModel)->Unit(benchmark::kMillisecond)->Iterations(3);

// The floor this machine sets: allocating and writing, once, the memory an imported stream
// keeps (raw epoch, three values and corrected time: 40 bytes a sample). On the VMs here first
// touches of fresh pages are slow, so this is a large share of the import's time.
void BM_FirstTouchOfTheImportedData(benchmark::State& state) {
  const std::size_t doubles_per_sample = 5;
  for (auto _ : state) {
    std::vector<double> kept(kRows * doubles_per_sample);
    for (std::size_t i = 0; i < kept.size(); i += 512) kept[i] = 1.0;
    benchmark::DoNotOptimize(kept.data());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(fs::file_size(generatedFile())) * state.iterations());
}
BENCHMARK(BM_FirstTouchOfTheImportedData)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ClockModelOnly(benchmark::State& state) {
  imutrace::sim::StampingSpec spec;
  spec.samples = static_cast<std::size_t>(state.range(0));
  spec.burst = 4;
  spec.latency_min_s = 0.004;
  spec.latency_max_s = 0.025;
  const auto epochs = imutrace::sim::stampEpochs(spec);
  imutrace::ClockOptions options;
  options.nominal_rate_hz = 100;
  for (auto _ : state) benchmark::DoNotOptimize(imutrace::fitClock(epochs.epochs_s, options));
  state.SetItemsProcessed(static_cast<std::int64_t>(spec.samples) * state.iterations());
}
BENCHMARK(BM_ClockModelOnly)->Arg(360'000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
