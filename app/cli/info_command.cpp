// `imutrace-cli info`: the streams of a trial and their timing health.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "commands.hpp"
#include "imutrace/io/recordings.hpp"
#include "imutrace/io/trial_file.hpp"
#include "imutrace/phases/phases.hpp"
#include "imutrace/timing/timing_report.hpp"

namespace imutrace::cli {
namespace {

struct InfoOptions {
  std::vector<std::string> inputs;
  bool json = false;
  std::string delimiter;
  bool decimal_comma = false;
  bool no_header = false;
  std::string time_column, time_unit;
  std::vector<std::string> accel_columns, gyro_columns, mag_columns;
  std::string accel_unit, gyro_unit, mag_unit;
  double backwards_tolerance_ms = 100;
};

/// The generic-CSV format the options describe; nothing when none was given (then detect).
std::optional<GenericCsvFormat> csvFormat(const InfoOptions& o) {
  GenericCsvFormat f;
  bool given = false;
  if (!o.delimiter.empty()) f.delimiter = o.delimiter == "tab" ? '\t' : o.delimiter[0], given = true;
  if (o.decimal_comma) f.decimal_comma = true, given = true;
  if (o.no_header) f.header = false, given = true;
  if (!o.time_column.empty()) f.time_column = o.time_column, given = true;
  if (!o.time_unit.empty()) f.time_unit = o.time_unit, given = true;
  for (const auto& [kind, columns, unit] : {std::tuple{SensorKind::Accelerometer, &o.accel_columns, &o.accel_unit},
                                            std::tuple{SensorKind::Gyroscope, &o.gyro_columns, &o.gyro_unit},
                                            std::tuple{SensorKind::Magnetometer, &o.mag_columns, &o.mag_unit}}) {
    if (columns->empty()) continue;
    f.sensors.push_back({kind, *columns, *unit});
    given = true;
  }
  return given ? std::optional(f) : std::nullopt;
}

/// Phases set by hand in a trial file, when the input is one.
std::vector<Phase> manualPhases(const InfoOptions& o) {
  if (o.inputs.size() != 1 || !o.inputs.front().ends_with(".json")) return {};
  const auto file = loadTrialFile(o.inputs.front());
  return file ? file->phases : std::vector<Phase>{};
}

int runInfo(const InfoOptions& o) {
  ImportOptions import;
  import.backwards_tolerance_s = o.backwards_tolerance_ms * 1e-3;
  const auto trials = importInputs(o.inputs, csvFormat(o), import);
  if (!trials) {
    std::cerr << trials.error().str() << "\n";
    return kExitBadInput;
  }
  if (o.json) {
    nlohmann::json out{{"trials", nlohmann::json::array()}, {"streams", nlohmann::json::array()}};
    for (const auto& trial : *trials) {
      nlohmann::json t{{"name", trial.name},
                       {"origin_epoch_ms", std::llround(trial.origin_epoch_s * 1e3)},
                       {"streams", nlohmann::json::array()},
                       {"warnings", nlohmann::json::array()}};
      for (const auto& w : trial.warnings) t["warnings"].push_back(w.str());
      t["phases"] = nlohmann::json::array();
      if (const auto phases = trialPhases(trial, manualPhases(o))) {
        for (const auto& p : *phases) {
          t["phases"].push_back({{"kind", std::string(phaseKindName(p.kind))},
                                 {"start_s", p.start_s},
                                 {"end_s", p.end_s},
                                 {"manual", p.manual},
                                 {"accel_mean_mps2", p.accel_mean_mps2},
                                 {"gyro_peak_radps", p.gyro_peak_radps}});
        }
      }
      for (const auto& h : timingHealth(trial)) {
        auto s = toJson(h);
        s["trial"] = trial.name;
        t["streams"].push_back(s);
        out["streams"].push_back(s);
      }
      out["trials"].push_back(t);
    }
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  }
  for (const auto& trial : *trials) {
    std::cout << "trial " << trial.name << " (time 0 = epoch " << std::llround(trial.origin_epoch_s * 1e3) << " ms)\n";
    for (const auto& w : trial.warnings) std::cout << "warning: " << w.str() << "\n";
    std::cout << formatHealthTable(timingHealth(trial));
    if (const auto phases = trialPhases(trial, manualPhases(o))) {
      std::cout << "phases:";
      for (const auto& p : *phases) {
        std::printf(" %s %.2f-%.2f s%s;", std::string(phaseKindName(p.kind)).c_str(), p.start_s, p.end_s,
                    p.manual ? " (set by hand)" : "");
      }
      std::cout << "\n";
    } else if (trial.specificForce() && trial.angularRate()) {
      std::cout << "phases: " << phases.error().message << "\n";
    }
    std::cout << "\n";
  }
  return kExitOk;
}

}  // namespace

std::function<int()> addInfoCommand(CLI::App& app) {
  auto options = std::make_shared<InfoOptions>();
  CLI::App* info = app.add_subcommand("info", "Streams of a recording and their timing health");
  info->add_option("inputs", options->inputs, "A trial file, MetaBase files or folders, or CSV files")->required();
  info->add_flag("--json", options->json, "Print JSON for other programs");
  info->add_option("--delimiter", options->delimiter, "Generic CSV: ',', ';' or 'tab' (default: detect)");
  info->add_flag("--decimal-comma", options->decimal_comma, "Generic CSV: ',' is the decimal separator");
  info->add_flag("--no-header", options->no_header, "Generic CSV: the first row is data");
  info->add_option("--time-column", options->time_column, "Generic CSV: time column, by header name or 1-based number");
  info->add_option("--time-unit", options->time_unit, "Generic CSV: s, ms, us or ns (default: header, else s)");
  info->add_option("--accel-columns", options->accel_columns, "Generic CSV: accelerometer x,y,z columns")
      ->delimiter(',')
      ->expected(3);
  info->add_option("--accel-unit", options->accel_unit, "Generic CSV: accelerometer unit, e.g. g or m/s^2");
  info->add_option("--gyro-columns", options->gyro_columns, "Generic CSV: gyroscope x,y,z columns")
      ->delimiter(',')
      ->expected(3);
  info->add_option("--gyro-unit", options->gyro_unit, "Generic CSV: gyroscope unit, e.g. deg/s or rad/s");
  info->add_option("--mag-columns", options->mag_columns, "Generic CSV: magnetometer x,y,z columns")
      ->delimiter(',')
      ->expected(3);
  info->add_option("--mag-unit", options->mag_unit, "Generic CSV: magnetometer unit, e.g. uT or T");
  info->add_option("--backwards-tolerance-ms", options->backwards_tolerance_ms,
                   "Refuse epochs that step back by more than this")
      ->capture_default_str();
  return [options] { return runInfo(*options); };
}

}  // namespace imutrace::cli
