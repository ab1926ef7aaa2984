#pragma once
// `--set NAME=NUMBER`, as simulate and process take it.

#include <cstdlib>
#include <optional>
#include <string>
#include <utility>

namespace imutrace::cli {

/// NAME and NUMBER of "NAME=NUMBER"; nothing when the text is not that.
inline std::optional<std::pair<std::string, double>> parseAssignment(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos) return std::nullopt;
  const char* number = text.c_str() + eq + 1;
  char* end = nullptr;
  const double value = std::strtod(number, &end);
  if (end == number || *end != '\0') return std::nullopt;
  return std::pair{text.substr(0, eq), value};
}

}  // namespace imutrace::cli
