#include "imutrace/io/atomic_file.hpp"

#include <filesystem>
#include <fstream>
#include <random>

namespace fs = std::filesystem;

namespace imutrace {

std::optional<Diagnostic> writeFileAtomically(const std::string& path, std::string_view content) {
  const fs::path target(path);
  std::random_device entropy;
  const fs::path temporary =
      target.parent_path() / ("." + target.filename().string() + ".tmp" + std::to_string(entropy()));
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
    fs::copy_file(path, path + "~", fs::copy_options::overwrite_existing, ec);
    if (ec) return Diagnostic{path, 0, "cannot keep the previous version as " + path + "~: " + ec.message()};
  }
  return writeFileAtomically(path, content);
}

}  // namespace imutrace
