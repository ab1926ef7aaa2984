// libFuzzer target: a generic CSV with everything detected (delimiter, decimal comma, header,
// time unit, column mapping, long format), then assembled into a trial.
#include "fuzz_input_file.hpp"
#include "imutrace/io/generic_csv.hpp"
#include "imutrace/trial.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imutrace;
  auto streams = readGenericCsv(fuzz::inputFile("input.csv", data, size));
  if (!streams) return 0;
  (void)assembleTrial("fuzz", std::move(*streams));
  return 0;
}
