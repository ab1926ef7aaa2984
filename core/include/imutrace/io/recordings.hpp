#pragma once
/// \file session.hpp
/// Finding the MetaBase recordings among files and folders, and importing one as a trial.

#include <optional>
#include <string>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/io/generic_csv.hpp"
#include "imutrace/io/import_options.hpp"
#include "imutrace/trial.hpp"

namespace imutrace {

/// The files of one MetaBase recording: same device and start time in their names.
struct MetaBaseSession {
  std::string key;  ///< "START_MAC"
  std::string label;
  std::string device_address;
  std::string start_local;
  std::vector<std::string> files;  ///< sorted
};

struct InputScan {
  std::vector<MetaBaseSession> sessions;  ///< in order of start time
  std::vector<std::string> other_files;   ///< given by name, or in a folder with a MetaBase header, not MetaBase-named
  std::vector<std::string> ignored;       ///< files in folders that are not MetaBase exports
};

/// Sorts files and folders (not recursive) into MetaBase sessions and other files.
[[nodiscard]] Expected<InputScan> scanInputs(const std::vector<std::string>& paths);

/// Reads every file of a session and assembles them into a trial named after the session.
[[nodiscard]] Expected<Trial> importMetaBaseSession(const MetaBaseSession& session, const ImportOptions& options = {});

/// Reads one CSV of either kind: MetaBase if its header says so, generic if not (with `csv`'s
/// format, or a detected one).
[[nodiscard]] Expected<Trial> importSingleCsv(const std::string& path, const std::optional<GenericCsvFormat>& csv = {},
                                              const ImportOptions& options = {});

/// What a user can name on a command line or drop on a window: one trial file (.json), or
/// MetaBase files and folders (one trial per session) and other CSV files (one trial each).
[[nodiscard]] Expected<std::vector<Trial>> importInputs(const std::vector<std::string>& paths,
                                                        const std::optional<GenericCsvFormat>& csv = {},
                                                        const ImportOptions& options = {});

}  // namespace imutrace
