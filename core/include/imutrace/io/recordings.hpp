#pragma once
/// \file recordings.hpp
/// Finding the recordings among files and folders (every command and the workbench go through
/// here), and importing them as trials.
///
/// A MetaBase recording is the set of exports with one device address and start time in their
/// names (whatever the app's naming scheme, see metabase.hpp); several boards recorded together
/// share the label and start time and are one recording each. In a folder, CSV files without a
/// MetaBase name count when their header is MetaBase's (renamed exports); other CSV files there
/// are ignored, and files named directly are read as generic CSV. Subfolders are searched only
/// when asked (`recursive`).

#include <optional>
#include <string>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/io/generic_csv.hpp"
#include "imutrace/io/import_options.hpp"
#include "imutrace/trial.hpp"

namespace imutrace {

/// The files of one MetaBase recording.
struct MetaBaseSession {
  std::string key;  ///< "START_MAC"
  std::string label;
  std::string device_name;  ///< the board's name in the file names, e.g. "MetaWear61"; may be empty
  std::string device_address;
  std::string start_local;
  std::string name;  ///< the trial's name: label and start, or label, board and MAC when boards share them
  std::vector<std::string> files;  ///< sorted
};

struct InputScan {
  std::vector<MetaBaseSession> sessions;  ///< in order of start time
  std::vector<std::string> other_files;   ///< given by name, or in a folder with a MetaBase header, not MetaBase-named
  std::vector<std::string> ignored;       ///< files in folders that are not MetaBase exports
  std::vector<Diagnostic> skipped;        ///< empty or unreadable files, left out
  /// Subfolders of the named folders that hold exports, when not searched (not recursive).
  std::vector<std::string> subfolders_with_exports;
};

struct ScanOptions {
  bool recursive = false;  ///< search subfolders too
};

/// Sorts files and folders into MetaBase sessions and other files.
[[nodiscard]] Expected<InputScan> scanInputs(const std::vector<std::string>& paths, const ScanOptions& options = {});

/// Reads every file of a session and assembles them into a trial named after the session.
[[nodiscard]] Expected<Trial> importMetaBaseSession(const MetaBaseSession& session, const ImportOptions& options = {});

/// Reads one CSV of either kind: MetaBase if its header says so, generic if not (with `csv`'s
/// format, or a detected one).
[[nodiscard]] Expected<Trial> importSingleCsv(const std::string& path, const std::optional<GenericCsvFormat>& csv = {},
                                              const ImportOptions& options = {});

/// What a user can name on a command line or drop on a window: one trial file (.json), a folder
/// holding a trial.json (that trial), or MetaBase files and folders (one trial per recording)
/// and other CSV files (one trial each). Files left out (empty, unreadable) are named in every
/// trial's warnings.
[[nodiscard]] Expected<std::vector<Trial>> importInputs(const std::vector<std::string>& paths,
                                                        const std::optional<GenericCsvFormat>& csv = {},
                                                        const ImportOptions& options = {},
                                                        const ScanOptions& scan_options = {});

}  // namespace imutrace
