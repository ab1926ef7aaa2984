// `imutrace-cli allan`: noise terms of a static recording, and the filter settings they give.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "imutrace/io/atomic_file.hpp"
#include "imutrace/io/noise_file.hpp"
#include "imutrace/io/recordings.hpp"
#include "input_options.hpp"

namespace imutrace::cli {
namespace {

struct AllanOptions {
  InputOptions input;
  std::string out;
};

int runAllan(const AllanOptions& o) {
  const auto trials = o.input.importAll();
  if (!trials) {
    std::cerr << trials.error().str() << "\n";
    return kExitBadInput;
  }
  const auto report = identifyNoise(trials->front());
  if (!report) {
    std::cerr << report.error().str() << "\n";
    return kExitBadInput;
  }
  std::printf("static record of %.1f s (%s)\n", report->record_s, report->source.c_str());
  for (const auto& w : report->warnings) std::printf("warning: %s\n", w.c_str());
  std::printf("%-14s %4s %16s %16s %10s %16s\n", "sensor", "axis", "noise density", "bias instab.", "at tau s",
              "rate rand. walk");
  for (const auto& s : report->sensors) {
    const std::string per = s.unit + "/rtHz";
    for (int a = 0; a < 3; ++a) {
      const AllanTerms& t = s.terms[a];
      std::printf("%-14s %4c %16.4g %16.4g %10.1f %16.4g\n", s.name.c_str(), "xyz"[a], t.white_noise_density,
                  t.bias_instability, t.bias_instability_tau_s, t.rate_random_walk);
    }
    std::printf("%-14s      units: %s, %s, s, %s/s/rtHz\n", "", per.c_str(), s.unit.c_str(), s.unit.c_str());
    for (int a = 0; a < 3; ++a)
      for (const auto& w : s.terms[a].warnings)
        std::printf("warning: %s %c: %s\n", s.name.c_str(), "xyz"[a], w.c_str());
  }
  const auto json = toJson(*report);
  std::cout << "filter settings: " << json["filter_settings"].dump() << "\n";
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    for (const auto& [name, text] :
         {std::pair{"allan.csv", curvesCsv(*report)}, std::pair{"noise.json", json.dump(2) + "\n"}}) {
      const std::string path = (std::filesystem::path(o.out) / name).string();
      if (const auto error = writeFileAtomically(path, text)) {
        std::cerr << error->str() << "\n";
        return kExitBadInput;
      }
      std::cout << "wrote " << path << "\n";
    }
  }
  return kExitOk;
}

}  // namespace

std::function<int()> addAllanCommand(CLI::App& app) {
  auto options = std::make_shared<AllanOptions>();
  CLI::App* cmd = app.add_subcommand("allan", "Allan deviation of a static recording: noise terms and filter settings");
  addInputOptions(*cmd, options->input, "A static recording: trial file, MetaBase files or folder");
  cmd->add_option("--out", options->out, "Folder for allan.csv (the curves) and noise.json (the terms)");
  return [options] { return runAllan(*options); };
}

}  // namespace imutrace::cli
