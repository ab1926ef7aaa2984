#include "imutrace/io/study_outputs.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "imutrace/io/atomic_file.hpp"

namespace imutrace::nav {
namespace {

/// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

void put(std::ostringstream& out, const std::optional<Eigen::Vector3d>& v) {
  for (int a = 0; a < 3; ++a) {
    out << ',';
    if (v && std::isfinite((*v)[a])) out << (*v)[a];
  }
}

}  // namespace

std::string studyTrialsCsv(const std::vector<StudyTrial>& trials) {
  std::ostringstream out;
  out.precision(9);
  out << "trial_file,name,status,reference_x_m,reference_y_m,reference_z_m,baseline_final_x_m,baseline_final_y_m,"
         "baseline_final_z_m,final_x_m,final_y_m,final_z_m,sigma_final_x_m,sigma_final_y_m,sigma_final_z_m,"
         "baseline_error_x_m,baseline_error_y_m,baseline_error_z_m,error_x_m,error_y_m,error_z_m\n";
  for (const StudyTrial& t : trials) {
    out << field(t.trial_file) << ',' << field(t.name) << ',' << field(t.processed() ? "ok" : t.error);
    const std::optional<Eigen::Vector3d> none;
    const auto if_processed = [&](const Eigen::Vector3d& v) { return t.processed() ? std::optional(v) : none; };
    put(out, t.reference_m);
    put(out, if_processed(t.baseline_final_m));
    put(out, t.final_position_m ? std::optional(t.final_position_m->value) : none);
    put(out, t.final_position_m ? std::optional(t.final_position_m->sigma) : none);
    put(out,
        t.processed() && t.reference_m ? std::optional<Eigen::Vector3d>(t.baseline_final_m - *t.reference_m) : none);
    put(out, t.final_position_m && t.reference_m
                 ? std::optional<Eigen::Vector3d>(t.final_position_m->value - *t.reference_m)
                 : none);
    out << '\n';
  }
  return out.str();
}

std::string studyTableCsv(const StudySummary& summary) {
  std::ostringstream out;
  out.precision(6);
  out << "solution,trials,mean_x_m,mean_y_m,mean_z_m,sd_x_m,sd_y_m,sd_z_m\n";
  for (const auto& [name, stats] :
       {std::pair{"base algorithm", &summary.baseline_error_m}, std::pair{"filter", &summary.estimate_error_m}}) {
    out << name << ',' << stats->count;
    put(out, stats->count > 0 ? std::optional(stats->mean) : std::nullopt);
    put(out, stats->count > 0 ? std::optional(stats->sd) : std::nullopt);
    out << '\n';
  }
  return out.str();
}

std::optional<Diagnostic> writeStudyOutputs(const std::vector<StudyTrial>& trials, const StudySummary& summary,
                                            const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return Diagnostic{folder, 0, "cannot create the folder: " + ec.message()};
  if (auto error = writeFileAtomically(folder + "/trials.csv", studyTrialsCsv(trials))) return error;
  return writeFileAtomically(folder + "/table.csv", studyTableCsv(summary));
}

}  // namespace imutrace::nav
