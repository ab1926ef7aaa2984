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
#include "input_options.hpp"

namespace imutrace::cli {
namespace {

struct InfoOptions {
  InputOptions input;
  bool json = false;
};

/// Phases set by hand in a trial file, when the input is one.
std::vector<Phase> manualPhases(const InfoOptions& o) {
  if (o.input.inputs.size() != 1 || !o.input.inputs.front().ends_with(".json")) return {};
  const auto file = loadTrialFile(o.input.inputs.front());
  return file ? file->phases : std::vector<Phase>{};
}

int runInfo(const InfoOptions& o) {
  const auto trials = o.input.importAll();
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
  addInputOptions(*info, options->input, "A trial file, MetaBase files or folders, or CSV files");
  info->add_flag("--json", options->json, "Print JSON for other programs");
  return [options] { return runInfo(*options); };
}

}  // namespace imutrace::cli
