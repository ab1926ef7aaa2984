// libFuzzer target: a calibration file.
#include "fuzz_input_file.hpp"
#include "imutrace/io/calibration_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)imutrace::loadCalibration(imutrace::fuzz::inputFile("calibration.json", data, size));
  return 0;
}
