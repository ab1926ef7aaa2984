#pragma once
/// \file file_hash.hpp
/// SHA-256 digests (Nettle's), in lower-case hex, to name the inputs an output was made from.

#include <string>

#include "imutrace/diagnostic.hpp"

namespace imutrace {

[[nodiscard]] std::string sha256OfText(const std::string& text);
/// Fails when the file cannot be read.
[[nodiscard]] Expected<std::string> sha256OfFile(const std::string& path);

}  // namespace imutrace
