#pragma once
/// \file atomic_file.hpp
/// Saving without losing: the new content goes to a temporary file beside the target, which
/// then replaces the target in one rename. A crash leaves the old file or the new one, never half.

#include <optional>
#include <string>
#include <string_view>

#include "imutrace/diagnostic.hpp"

namespace imutrace {

[[nodiscard]] std::optional<Diagnostic> writeFileAtomically(const std::string& path, std::string_view content);

/// The same for a file the user edits (trial, calibration): the version it replaces is kept as
/// `PATH~`, as editors do; nothing is written when that copy cannot be made.
[[nodiscard]] std::optional<Diagnostic> writeFileKeepingBackup(const std::string& path, std::string_view content);

}  // namespace imutrace
