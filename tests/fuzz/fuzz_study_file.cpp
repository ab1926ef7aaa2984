// libFuzzer target: a study file's text, read with its groups and their shared keys.
#include <cstdint>
#include <string>

#include "imutrace/io/study_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)imutrace::parseStudyFile(std::string(reinterpret_cast<const char*>(data), size), "/nonexistent/study.json");
  return 0;
}
