// `imutrace-cli study`: many trials processed alike, and the thesis's table of their
// final-position errors (Table 7.2: mean and standard deviation per axis).
#include <cstdio>
#include <iostream>
#include <memory>

#include "assignment.hpp"
#include "commands.hpp"
#include "imutrace/io/study_outputs.hpp"
#include "imutrace/nav/study.hpp"

namespace imutrace::cli {
namespace {

struct StudyCommandOptions {
  std::vector<std::string> inputs;
  std::string out;
  std::vector<std::string> sets;
};

void printRow(const char* what, const nav::AxisStatistics& s) {
  std::printf("%-24s %3zu", what, s.count);
  for (int a = 0; a < 3; ++a) std::printf(" % 9.4f", s.count ? s.mean[a] : 0.0);
  for (int a = 0; a < 3; ++a) std::printf(" %9.4f", s.count > 1 ? s.sd[a] : 0.0);
  std::printf("\n");
}

int runStudy(const StudyCommandOptions& o) {
  nav::SettingOverrides overrides;
  for (const std::string& s : o.sets) {
    const auto set = parseAssignment(s);
    if (!set) {
      std::cerr << "--set " << s << ": expected NAME=NUMBER\n";
      return kExitBadInput;
    }
    overrides.push_back(*set);
  }
  const std::vector<std::string> files = nav::studyTrialFiles(o.inputs);
  if (files.empty()) {
    std::cerr << "no trial files found (a folder is searched for trial.json files)\n";
    return kExitBadInput;
  }
  std::vector<nav::StudyTrial> trials;
  for (const std::string& f : files) {
    trials.push_back(nav::processStudyTrial(f, overrides));
    const nav::StudyTrial& t = trials.back();
    if (!t.processed()) {
      std::printf("%s: not processed: %s\n", f.c_str(), t.error.c_str());
    } else if (t.final_position_m && t.reference_m) {
      const Eigen::Vector3d e = t.final_position_m->value - *t.reference_m;
      std::printf("%s: error [% .4f % .4f % .4f] m\n", f.c_str(), e.x(), e.y(), e.z());
    } else {
      std::printf("%s: processed%s\n", f.c_str(), t.reference_m ? "" : " (no reference position in the trial file)");
    }
  }
  const nav::StudySummary summary = nav::summarizeStudy(trials);
  std::printf("\n%zu trials, %zu processed, %zu with a reference position\n", summary.trials, summary.processed,
              summary.with_reference);
  std::printf("final-position error, m  n     mean x    mean y    mean z      sd x      sd y      sd z\n");
  printRow("base algorithm (w/o KF)", summary.baseline_error_m);
  printRow("filter (w/ KF)", summary.estimate_error_m);
  if (!o.out.empty()) {
    if (auto error = nav::writeStudyOutputs(trials, summary, o.out)) {
      std::cerr << error->str() << "\n";
      return kExitBadInput;
    }
    std::printf("wrote %s/trials.csv and %s/table.csv\n", o.out.c_str(), o.out.c_str());
  }
  return summary.processed == summary.trials ? kExitOk : kExitBadInput;
}

}  // namespace

std::function<int()> addStudyCommand(CLI::App& app) {
  auto options = std::make_shared<StudyCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "study", "Process many trials alike: per-trial results and the table of final-position errors (mean, sd)");
  cmd->add_option("inputs", options->inputs, "Trial files, or folders searched for trial.json files")->required();
  cmd->add_option("--out", options->out, "Folder for trials.csv and table.csv");
  cmd->add_option("--set", options->sets, "NAME=VALUE: a filter setting for every trial");
  return [options] { return runStudy(*options); };
}

}  // namespace imutrace::cli
