#pragma once
// The readers take paths (a MetaBase export's sensor is in its file name): each fuzz input is
// written to one file of the process's own temporary folder, under the name the reader expects.

#include <unistd.h>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace imutrace::fuzz {

/// The process's own folder, removed when the process ends.
struct InputFolder {
  std::filesystem::path path = std::filesystem::temp_directory_path() / ("imutrace-fuzz-" + std::to_string(::getpid()));
  InputFolder() { std::filesystem::create_directories(path); }
  ~InputFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

inline std::string inputFile(const std::string& name, const std::uint8_t* data, std::size_t size) {
  static const InputFolder folder;
  const std::filesystem::path file = folder.path / name;
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file.string();
}

}  // namespace imutrace::fuzz
