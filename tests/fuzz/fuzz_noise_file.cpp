// libFuzzer target: a noise file (from imutrace-cli allan) applied to the filter settings.
#include "fuzz_input_file.hpp"
#include "imutrace/io/noise_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  imutrace::nav::FilterSettings settings;
  (void)imutrace::nav::applyNoiseFile(settings, imutrace::fuzz::inputFile("noise.json", data, size));
  return 0;
}
