#pragma once
// The CLI's subcommands: each registers its options on the app and runs when chosen.

#include <CLI/CLI.hpp>
#include <functional>

namespace imutrace::cli {

/// Exit codes: 0 done, 2 bad input (with FILE:LINE: message on stderr).
inline constexpr int kExitOk = 0;
inline constexpr int kExitBadInput = 2;

/// Registers `info`; the returned function runs it and gives the exit code.
std::function<int()> addInfoCommand(CLI::App& app);
/// Registers `simulate`.
std::function<int()> addSimulateCommand(CLI::App& app);
/// Registers `allan`.
std::function<int()> addAllanCommand(CLI::App& app);
/// Registers `calibrate`.
std::function<int()> addCalibrateCommand(CLI::App& app);
/// Registers `process`.
std::function<int()> addProcessCommand(CLI::App& app);
/// Registers `study`.
std::function<int()> addStudyCommand(CLI::App& app);

}  // namespace imutrace::cli
