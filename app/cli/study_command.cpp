// `imutrace-cli study`: many trials processed alike, in parallel, and the thesis's table of their
// final-position errors per group (Table 7.2: mean and standard deviation per axis).
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include "assignment.hpp"
#include "commands.hpp"
#include "imutrace/io/study_file.hpp"
#include "imutrace/io/study_outputs.hpp"
#include "imutrace/nav/study.hpp"

namespace imutrace::cli {
namespace {

struct StudyCommandOptions {
  std::vector<std::string> inputs;
  std::string out;
  std::vector<std::string> sets;
  unsigned jobs = 0;  ///< 0: one per core
};

void printRow(const std::string& what, int width, const nav::AxisStatistics& s) {
  std::printf("%-*s %3zu", width, what.c_str(), s.count);
  for (int a = 0; a < 3; ++a) std::printf(" % 9.4f", s.count ? s.mean[a] : 0.0);
  for (int a = 0; a < 3; ++a) std::printf(" %9.4f", s.count > 1 ? s.sd[a] : 0.0);
  std::printf("\n");
}

void printTrial(const nav::StudyTrial& t) {
  const std::string group = t.group.empty() ? "" : "[" + t.group + "] ";
  if (!t.processed()) {
    std::printf("%s%s: not processed: %s\n", group.c_str(), t.trial_file.c_str(), t.error.c_str());
  } else if (t.final_position_m && t.reference_m) {
    const Eigen::Vector3d e = t.final_position_m->value - *t.reference_m;
    std::printf("%s%s: error [% .4f % .4f % .4f] m\n", group.c_str(), t.trial_file.c_str(), e.x(), e.y(), e.z());
  } else {
    std::printf("%s%s: processed%s\n", group.c_str(), t.trial_file.c_str(),
                t.reference_m ? "" : " (no reference position in the trial file)");
  }
}

int runStudy(const StudyCommandOptions& o) {
  nav::StudyProvenance provenance;
  for (const std::string& s : o.sets) {
    const auto set = parseAssignment(s);
    if (!set) {
      std::cerr << "--set " << s << ": expected NAME=NUMBER\n";
      return kExitBadInput;
    }
    provenance.overrides.push_back(*set);
  }
  StudyFile study;
  if (o.inputs.size() == 1 && isStudyFile(o.inputs.front())) {
    auto loaded = loadStudyFile(o.inputs.front());
    if (!loaded) {
      std::cerr << loaded.error().str() << "\n";
      return kExitBadInput;
    }
    study = std::move(*loaded);
    provenance.study_file = study.location.string();
  } else {
    study = studyOfInputs(o.inputs);
  }
  provenance.name = study.name;
  if (study.groups.front().trial_files.empty()) {
    std::cerr << "no trial files found (a folder is searched for trial.json files)\n";
    return kExitBadInput;
  }
  const unsigned jobs = o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  // On a terminal, a line that counts the trials as they finish (in any order); the rows below
  // are in the study's order whatever the jobs.
  const bool terminal = isatty(fileno(stderr)) != 0;
  const nav::StudyProgress progress = [terminal](std::size_t, const nav::StudyTrial& t, std::size_t done,
                                                 std::size_t total) {
    if (!terminal) return;
    std::fprintf(stderr, "\r\033[K%zu of %zu trials: %s", done, total, t.trial_file.c_str());
    if (done == total) std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
  };
  const std::vector<nav::StudyTrial> trials = nav::processStudy(study, provenance.overrides, jobs, o.out, progress);
  for (const nav::StudyTrial& t : trials) printTrial(t);
  const std::vector<nav::StudySummary> summaries = nav::studySummaries(trials);
  const nav::StudySummary& all = summaries.back();
  std::printf("\n%zu trials, %zu processed, %zu with a reference position\n", all.trials, all.processed,
              all.with_reference);
  const auto label = [&](const nav::StudySummary& s, const char* solution) {
    return (summaries.size() > 1 ? s.group + ": " : "") + solution;
  };
  int width = 0;
  for (const nav::StudySummary& s : summaries)
    width = std::max(width, static_cast<int>(label(s, "base algorithm (w/o KF)").size()));
  std::printf("%-*s   n     mean x    mean y    mean z      sd x      sd y      sd z\n", width,
              "final-position error, m");
  for (const nav::StudySummary& s : summaries) {
    printRow(label(s, "base algorithm (w/o KF)"), width, s.baseline_error_m);
    printRow(label(s, "filter (w/ KF)"), width, s.estimate_error_m);
  }
  if (!o.out.empty()) {
    if (auto error = nav::writeStudyOutputs(trials, provenance, o.out)) {
      std::cerr << error->str() << "\n";
      return kExitBadInput;
    }
    std::printf(
        "wrote %s: trials.csv, table.csv, table.md, table.tex, collisions.csv, speed_along_path.csv, "
        "speed_along_path_mean.csv, summary.json, study.mat, trials/\n",
        o.out.c_str());
  }
  if (all.processed != all.trials) {
    std::cerr << all.trials - all.processed << " of " << all.trials << " trials not processed (see above)\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

std::function<int()> addStudyCommand(CLI::App& app) {
  auto options = std::make_shared<StudyCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "study",
      "Process many trials alike, in parallel: per-trial results and the table of final-position errors per group");
  cmd->add_option("inputs", options->inputs,
                  "A study file (imutrace-study JSON), or trial files and folders searched for trial.json files")
      ->required();
  cmd->add_option("--out", options->out,
                  "Folder for the study's files (trials.csv, the tables, collisions, speed along the path, "
                  "summary.json, study.mat) and each trial's outputs");
  cmd->add_option("--jobs", options->jobs, "Trials processed at once (default: one per core)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--set", options->sets, "NAME=VALUE: a filter setting for every trial, over the files'");
  return [options] { return runStudy(*options); };
}

}  // namespace imutrace::cli
