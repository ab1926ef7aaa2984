// libFuzzer target: a trial file's text, read and turned into the filter settings it states.
#include <cstdint>
#include <string>

#include "imutrace/io/trial_file.hpp"
#include "imutrace/nav/process.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imutrace;
  auto trial = parseTrialFile(std::string(reinterpret_cast<const char*>(data), size), "/nonexistent/trial.json");
  if (trial) (void)nav::settingsForTrial(*trial);
  return 0;
}
