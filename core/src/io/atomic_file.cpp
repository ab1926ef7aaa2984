#include "imutrace/io/atomic_file.hpp"

#include <filesystem>
#include <fstream>
#include <random>

namespace fs = std::filesystem;

namespace imutrace {
namespace {

/// A fresh name beside `target` (the same file system, so that a rename replaces it in one step).
fs::path temporaryBeside(const fs::path& target) {
  std::random_device entropy;
  return target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(entropy()));
}

}  // namespace

std::optional<Diagnostic> writeFileAtomically(const std::string& path, std::string_view content) {
  const fs::path target(path);
  const fs::path temporary = temporaryBeside(target);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) return Diagnostic{path, 0, "cannot write beside it (" + temporary.string() + ")"};
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      std::error_code ignored;
      fs::remove(temporary, ignored);
      return Diagnostic{path, 0, "write failed (disk full?); the file was left as it was"};
    }
  }
  std::error_code ec;
  fs::rename(temporary, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    return Diagnostic{path, 0, "cannot replace: " + ec.message()};
  }
  return std::nullopt;
}

std::optional<Diagnostic> writeFileKeepingBackup(const std::string& path, std::string_view content) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) {
    // Copied beside, then renamed: a crash mid-copy leaves the backup before it whole too.
    const std::string backup = path + "~";
    const fs::path temporary = temporaryBeside(backup);
    fs::copy_file(path, temporary, ec);
    if (!ec) fs::rename(temporary, backup, ec);
    if (ec) {
      std::error_code ignored;
      fs::remove(temporary, ignored);
      return Diagnostic{path, 0, "cannot keep the previous version as " + backup + ": " + ec.message()};
    }
  }
  return writeFileAtomically(path, content);
}

}  // namespace imutrace
