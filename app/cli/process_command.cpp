// `imutrace-cli process`: a trial file to its trajectory, landmarks, kinetics and summary.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "assignment.hpp"
#include "commands.hpp"
#include "imutrace/io/mat_file.hpp"
#include "imutrace/io/process_outputs.hpp"
#include "imutrace/nav/process.hpp"
#include "input_options.hpp"

namespace imutrace::cli {
namespace {

struct ProcessCommandOptions {
  InputOptions input;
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

/// The trial file named, or one for the single recording the inputs hold (no path, no
/// landmarks: the IMU's own motion).
Expected<std::pair<TrialFile, Trial>> trialOf(const InputOptions& input) {
  const std::vector<std::string>& inputs = input.inputs;
  // A folder with a trial file is that trial (as the workbench opens it).
  const std::filesystem::path in_folder = std::filesystem::path(inputs.front()) / "trial.json";
  if (inputs.size() == 1 && (inputs.front().ends_with(".json") || std::filesystem::is_regular_file(in_folder))) {
    auto file = loadTrialFile(inputs.front().ends_with(".json") ? inputs.front() : in_folder.string());
    if (!file) return file.error();
    auto trial = importTrial(*file, input.importOptions());
    if (!trial) return trial.error();
    return std::pair{std::move(*file), std::move(*trial)};
  }
  auto trials = input.importAll();
  if (!trials) return trials.error();
  if (trials->size() != 1) {
    std::string names;
    for (const auto& t : *trials) names += " '" + t.name + "'";
    return Diagnostic{
        inputs.front(), 0,
        std::to_string(trials->size()) + " recordings:" + names + "; name one (its files, or its trial file)"};
  }
  TrialFile file = trialFileOf(trials->front());
  file.location = std::filesystem::absolute(inputs.front()).lexically_normal();
  return std::pair{std::move(file), std::move(trials->front())};
}

int runProcess(const ProcessCommandOptions& o) {
  const auto loaded = trialOf(o.input);
  if (!loaded) return fail(loaded.error().str());
  const TrialFile* file = &loaded->first;
  const Trial* trial = &loaded->second;
  const std::string& where = o.input.inputs.front();
  auto settings = nav::settingsForTrial(*file);
  if (!settings) return fail(settings.error().str());
  for (const std::string& s : o.sets) {
    const auto set = parseAssignment(s);
    if (!set) return fail("--set " + s + ": expected NAME=NUMBER");
    if (auto error = nav::setSetting(*settings, set->first, set->second)) return fail("--set: " + error->message);
  }
  nav::ProcessOptions options;
  options.baseline_only = o.baseline_only;
  const auto result = nav::processTrial(*trial, *file, *settings, options);
  if (!result) return fail(where + ": cannot process: " + result.error().message);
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
    if (auto error = nav::writeTrialMat(*result, *trial, *file, o.out + "/trial.mat")) return fail(error->str());
    std::printf("wrote %s\n", o.out.c_str());
  }
  return kExitOk;
}

}  // namespace

std::function<int()> addProcessCommand(CLI::App& app) {
  auto options = std::make_shared<ProcessCommandOptions>();
  CLI::App* cmd = app.add_subcommand("process", "Reconstruct a trial's trajectory (base algorithm, filter, smoother)");
  addInputOptions(*cmd, options->input, "The trial file (imutrace-trial JSON), or one recording's files or folder");
  cmd->add_option("--out", options->out,
                  "Folder for trajectory.csv, baseline.csv, phases.csv, landmarks.csv, "
                  "kinetics.csv, collisions.csv, summary.json and trial.mat");
  cmd->add_option("--set", options->sets, "NAME=VALUE: a filter setting (see the README for the list)");
  cmd->add_flag("--baseline-only", options->baseline_only, "The base algorithm alone, no filter");
  return [options] { return runProcess(*options); };
}

}  // namespace imutrace::cli
