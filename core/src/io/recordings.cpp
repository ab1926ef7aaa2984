#include "imutrace/io/recordings.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "imutrace/io/calibration_file.hpp"
#include "imutrace/io/generic_csv.hpp"
#include "imutrace/io/metabase.hpp"
#include "imutrace/io/trial_file.hpp"

namespace fs = std::filesystem;

namespace imutrace {
namespace {

bool isCsv(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".csv";
}

/// Whether a folder holds a MetaBase export (by name or header), not looking further down.
bool holdsExports(const fs::path& folder) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file() || !isCsv(entry.path())) continue;
    if (parseMetaBaseFileName(entry.path().filename().string()) || fileHasMetaBaseHeader(entry.path().string()))
      return true;
  }
  return false;
}

/// Names trials: "LABEL START" (or "START_MAC" without a label); boards recorded together (the
/// same label and start) are "LABEL BOARD MAC" each.
void nameSessions(std::vector<MetaBaseSession>& sessions) {
  std::map<std::pair<std::string, std::string>, int> sharing;
  for (const auto& s : sessions) ++sharing[{s.label, s.start_local}];
  for (auto& s : sessions) {
    if (sharing[{s.label, s.start_local}] > 1) {
      s.name = (s.label.empty() ? s.start_local : s.label) + (s.device_name.empty() ? "" : " " + s.device_name) + " " +
               s.device_address;
    } else {
      s.name = s.label.empty() ? s.key : s.label + " " + s.start_local;
    }
  }
}

}  // namespace

Expected<InputScan> scanInputs(const std::vector<std::string>& paths, const ScanOptions& options) {
  InputScan scan;
  std::map<std::string, MetaBaseSession> sessions;
  const auto addFile = [&](const fs::path& file, bool named_by_user) {
    std::error_code ec;
    const auto size = fs::file_size(file, ec);
    if (ec) {
      scan.skipped.push_back({file.string(), 0, "cannot be read: " + ec.message() + "; left out"});
      return;
    }
    if (size == 0 && !named_by_user) {  // one named directly says itself why it cannot be read
      scan.skipped.push_back({file.string(), 0, "empty file (0 bytes); left out"});
      return;
    }
    const auto name = parseMetaBaseFileName(file.filename().string());
    if (!name) {
      // In a folder, renamed MetaBase exports count too (their header says what they are).
      const bool take = named_by_user || fileHasMetaBaseHeader(file.string());
      (take ? scan.other_files : scan.ignored).push_back(file.string());
      return;
    }
    MetaBaseSession& s = sessions[name->sessionKey()];
    if (s.files.empty()) {
      s.key = name->sessionKey();
      s.label = name->label;
      s.device_name = name->device_name;
      s.device_address = name->device_address;
      s.start_local = name->start_local;
    }
    s.files.push_back(file.string());
  };
  for (const auto& p : paths) {
    std::error_code ec;
    const fs::file_status status = fs::status(p, ec);
    if (ec || !fs::exists(status)) return Diagnostic{p, 0, "no such file or folder"};
    if (!fs::is_directory(status)) {
      addFile(p, true);
      continue;
    }
    std::vector<fs::path> files;
    std::set<fs::path> subfolders;
    const auto visit = [&](const fs::directory_entry& entry) {
      if (entry.is_regular_file() && isCsv(entry.path())) files.push_back(entry.path());
      if (entry.is_directory()) subfolders.insert(entry.path());
    };
    if (options.recursive) {
      for (const auto& entry : fs::recursive_directory_iterator(p, fs::directory_options::skip_permission_denied, ec))
        visit(entry);
    } else {
      for (const auto& entry : fs::directory_iterator(p, ec)) visit(entry);
      for (const auto& folder : subfolders)
        if (holdsExports(folder)) scan.subfolders_with_exports.push_back(folder.string());
    }
    if (ec) return Diagnostic{p, 0, "cannot list folder: " + ec.message()};
    std::sort(files.begin(), files.end());
    for (const auto& f : files) addFile(f, false);
  }
  for (auto& [key, s] : sessions) {
    std::sort(s.files.begin(), s.files.end());
    scan.sessions.push_back(std::move(s));
  }
  // Keys start with the start time, so the map order is the time order.
  nameSessions(scan.sessions);
  return scan;
}

Expected<Trial> importMetaBaseSession(const MetaBaseSession& session, const ImportOptions& options) {
  std::vector<SensorStream> streams;
  for (const auto& file : session.files) {
    auto stream = readMetaBaseCsv(file, options);
    if (!stream) return stream.error();
    streams.push_back(std::move(*stream));
  }
  auto trial = assembleTrial(session.name.empty() ? session.key : session.name, std::move(streams), options);
  if (trial && !options.calibrations_folder.empty()) applyBoardCalibration(*trial, options.calibrations_folder);
  return trial;
}

Expected<Trial> importSingleCsv(const std::string& path, const std::optional<GenericCsvFormat>& csv,
                                const ImportOptions& options) {
  const std::string stem = fs::path(path).stem().string();
  if (!csv && fileHasMetaBaseHeader(path)) {
    auto stream = readMetaBaseCsv(path, options);
    if (!stream) return stream.error();
    std::vector<SensorStream> streams;
    streams.push_back(std::move(*stream));
    return assembleTrial(stem, std::move(streams), options);
  }
  auto streams = readGenericCsv(path, csv.value_or(GenericCsvFormat{}), options);
  if (!streams) return streams.error();
  return assembleTrial(stem, std::move(*streams), options);
}

Expected<std::vector<Trial>> importInputs(const std::vector<std::string>& paths,
                                          const std::optional<GenericCsvFormat>& csv, const ImportOptions& options,
                                          const ScanOptions& scan_options) {
  std::vector<Trial> trials;
  // One trial file, or a folder that holds one: that trial.
  if (paths.size() == 1) {
    fs::path trial_file = paths[0];
    std::error_code ec;
    if (fs::is_directory(trial_file, ec) && fs::is_regular_file(trial_file / "trial.json", ec))
      trial_file /= "trial.json";
    if (trial_file.extension() == ".json") {
      auto file = loadTrialFile(trial_file.string());
      if (!file) return file.error();
      auto trial = importTrial(*file, options);
      if (!trial) return trial.error();
      trials.push_back(std::move(*trial));
      return trials;
    }
  }
  auto scan = scanInputs(paths, scan_options);
  if (!scan) return scan.error();
  for (const auto& session : scan->sessions) {
    auto trial = importMetaBaseSession(session, options);
    if (!trial) return trial.error();
    trials.push_back(std::move(*trial));
  }
  for (const auto& file : scan->other_files) {
    auto trial = importSingleCsv(file, csv, options);
    if (!trial) return trial.error();
    trials.push_back(std::move(*trial));
  }
  if (trials.empty()) {
    std::string message = "no MetaBase exports or CSV files found";
    if (!scan->subfolders_with_exports.empty()) {
      message += "; exports are in its subfolders (search them with --recursive):";
      for (const auto& folder : scan->subfolders_with_exports) message += " " + folder;
    } else {
      message += " (" + std::to_string(scan->ignored.size()) + " other files ignored";
      if (!scan->skipped.empty()) message += ", " + std::to_string(scan->skipped.size()) + " empty or unreadable";
      message += ")";
    }
    return Diagnostic{paths.empty() ? std::string() : paths.front(), 0, message};
  }
  for (Trial& t : trials) t.warnings.insert(t.warnings.end(), scan->skipped.begin(), scan->skipped.end());
  return trials;
}

}  // namespace imutrace
