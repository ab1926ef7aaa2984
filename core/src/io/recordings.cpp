#include "imutrace/io/recordings.hpp"

#include <algorithm>
#include <filesystem>
#include <map>

#include "imutrace/io/generic_csv.hpp"
#include "imutrace/io/metabase.hpp"
#include "imutrace/io/trial_file.hpp"

namespace fs = std::filesystem;

namespace imutrace {

Expected<InputScan> scanInputs(const std::vector<std::string>& paths) {
  InputScan scan;
  std::map<std::string, MetaBaseSession> sessions;
  const auto addFile = [&](const fs::path& file, bool named_by_user) {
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
      s.device_address = name->device_address;
      s.start_local = name->start_local;
    }
    s.files.push_back(file.string());
  };
  for (const auto& p : paths) {
    std::error_code ec;
    const fs::file_status status = fs::status(p, ec);
    if (ec || !fs::exists(status)) return Diagnostic{p, 0, "no such file or folder"};
    if (fs::is_directory(status)) {
      std::vector<fs::path> files;
      for (const auto& entry : fs::directory_iterator(p, ec)) {
        if (entry.is_regular_file() && entry.path().extension() == ".csv") files.push_back(entry.path());
      }
      if (ec) return Diagnostic{p, 0, "cannot list folder: " + ec.message()};
      std::sort(files.begin(), files.end());
      for (const auto& f : files) addFile(f, false);
    } else {
      addFile(p, true);
    }
  }
  for (auto& [key, s] : sessions) {
    std::sort(s.files.begin(), s.files.end());
    scan.sessions.push_back(std::move(s));
  }
  // Keys start with the start time, so the map order is the time order.
  return scan;
}

Expected<Trial> importMetaBaseSession(const MetaBaseSession& session, const ImportOptions& options) {
  std::vector<SensorStream> streams;
  for (const auto& file : session.files) {
    auto stream = readMetaBaseCsv(file, options);
    if (!stream) return stream.error();
    streams.push_back(std::move(*stream));
  }
  std::string name = session.label.empty() ? session.key : session.label + " " + session.start_local;
  return assembleTrial(std::move(name), std::move(streams), options);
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
                                          const std::optional<GenericCsvFormat>& csv, const ImportOptions& options) {
  std::vector<Trial> trials;
  if (paths.size() == 1 && fs::path(paths[0]).extension() == ".json") {
    auto file = loadTrialFile(paths[0]);
    if (!file) return file.error();
    auto trial = importTrial(*file, options);
    if (!trial) return trial.error();
    trials.push_back(std::move(*trial));
    return trials;
  }
  auto scan = scanInputs(paths);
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
    return Diagnostic{
        paths.empty() ? std::string() : paths.front(), 0,
        "no MetaBase exports or CSV files found (" + std::to_string(scan->ignored.size()) + " other files ignored)"};
  }
  return trials;
}

}  // namespace imutrace
