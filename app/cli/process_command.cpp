// `imutrace-cli process`: a trial file to its trajectory, landmarks, kinetics and summary.
#include <cstdio>
#include <iostream>
#include <memory>

#include "assignment.hpp"
#include "commands.hpp"
#include "imutrace/io/process_outputs.hpp"
#include "imutrace/nav/process.hpp"

namespace imutrace::cli {
namespace {

struct ProcessCommandOptions {
  std::string trial;
  std::string out;
  std::vector<std::string> sets;
  bool baseline_only = false;
};

int fail(const std::string& message) {
  std::cerr << message << "\n";
  return kExitBadInput;
}

void printPosition(const char* what, const Eigen::Vector3d& p, const Eigen::Vector3d* sigma) {
  std::printf("  %-16s [% .4f % .4f % .4f] m", what, p.x(), p.y(), p.z());
  if (sigma != nullptr) std::printf("  σ [%.4f %.4f %.4f] m", sigma->x(), sigma->y(), sigma->z());
  std::printf("\n");
}

int runProcess(const ProcessCommandOptions& o) {
  const auto file = loadTrialFile(o.trial);
  if (!file) return fail(file.error().str());
  auto settings = nav::settingsForTrial(*file);
  if (!settings) return fail(settings.error().str());
  for (const std::string& s : o.sets) {
    const auto set = parseAssignment(s);
    if (!set) return fail("--set " + s + ": expected NAME=NUMBER");
    if (auto error = nav::setSetting(*settings, set->first, set->second)) return fail("--set: " + error->message);
  }
  const auto trial = importTrial(*file);
  if (!trial) return fail(trial.error().str());
  nav::ProcessOptions options;
  options.baseline_only = o.baseline_only;
  const auto result = nav::processTrial(*trial, *file, *settings, options);
  if (!result) return fail(o.trial + ": cannot process: " + result.error().message);
  for (const Phase& p : result->phases) {
    std::printf("%-17s %9.3f - %9.3f s%s\n", std::string(phaseKindName(p.kind)).c_str(), p.start_s, p.end_s,
                p.manual ? "  (set by hand)" : "");
  }
  std::printf("gravity %.5f m/s^2\n", result->gravity_mps2);
  for (const std::string& note : result->notes) std::printf("%s\n", note.c_str());
  std::printf("baseline\n");
  printPosition("final position", result->baseline.states[result->final_sample].p_global_m, nullptr);
  if (result->final_position_m) {
    std::printf("%s (%zu updates, %d filter run%s)\n", settings->smoother ? "smoothed" : "filtered", result->updates,
                result->filter_runs, result->filter_runs == 1 ? "" : "s");
    printPosition("final position", result->final_position_m->value, &result->final_position_m->sigma);
    if (result->exit_position_m) {
      printPosition("exit position", result->exit_position_m->value, &result->exit_position_m->sigma);
    }
    std::size_t used = 0;
    for (const auto& f : result->landmarks) used += f.used ? 1 : 0;
    std::printf("  magnet passes    %zu found, %zu used\n", result->landmarks.size(), used);
  }
  if (file->reference_final_position_m) {
    const Eigen::Vector3d& ref = *file->reference_final_position_m;
    printPosition("reference", ref, nullptr);
    printPosition("baseline error", result->baseline.states[result->final_sample].p_global_m - ref, nullptr);
    if (result->final_position_m) printPosition("estimate error", result->final_position_m->value - ref, nullptr);
  }
  if (!o.out.empty()) {
    if (auto error = nav::writeProcessOutputs(*result, *file, o.out)) return fail(error->str());
    std::printf("wrote %s\n", o.out.c_str());
  }
  return kExitOk;
}

}  // namespace

std::function<int()> addProcessCommand(CLI::App& app) {
  auto options = std::make_shared<ProcessCommandOptions>();
  CLI::App* cmd = app.add_subcommand("process", "Reconstruct a trial's trajectory (base algorithm, filter, smoother)");
  cmd->add_option("trial", options->trial, "The trial file (imutrace-trial JSON)")->required();
  cmd->add_option("--out", options->out,
                  "Folder for trajectory.csv, baseline.csv, phases.csv, landmarks.csv, "
                  "kinetics.csv and summary.json");
  cmd->add_option("--set", options->sets, "NAME=VALUE: a filter setting (see the README for the list)");
  cmd->add_flag("--baseline-only", options->baseline_only, "The base algorithm alone, no filter");
  return [options] { return runProcess(*options); };
}

}  // namespace imutrace::cli
