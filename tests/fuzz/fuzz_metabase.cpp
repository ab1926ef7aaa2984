// libFuzzer target: one MetaBase accelerometer export, read and then assembled into a trial
// (the clock model is fitted to whatever epochs survive).
#include "fuzz_input_file.hpp"
#include "imutrace/io/metabase.hpp"
#include "imutrace/trial.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imutrace;
  const std::string path =
      fuzz::inputFile("f_MetaWear_2019-09-14T13.41.43.335_F1E55E2FE95F_Accelerometer_100.000Hz_1.4.5.csv", data, size);
  auto stream = readMetaBaseCsv(path);
  if (!stream) return 0;
  std::vector<SensorStream> streams;
  streams.push_back(std::move(*stream));
  (void)assembleTrial("fuzz", std::move(streams));
  return 0;
}
