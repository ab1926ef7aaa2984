#include "imutrace/io/study_outputs.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "imutrace/conventions.hpp"
#include "imutrace/io/atomic_file.hpp"
#include "imutrace/io/file_hash.hpp"
#include "imutrace/io/mat_file.hpp"
#include "imutrace/version.hpp"

namespace imutrace::nav {
namespace {

constexpr std::array<PhaseKind, 6> kPhaseKinds = {PhaseKind::PriorStatic,     PhaseKind::Dynamic,
                                                  PhaseKind::FreeFall,        PhaseKind::Impact,
                                                  PhaseKind::PosteriorStatic, PhaseKind::Handling};

/// A CSV field: quoted when it holds a comma, a quote or a line break.
std::string field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string quoted = "\"";
  for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

void put(std::ostringstream& out, std::optional<double> v) {
  out << ',';
  if (v && std::isfinite(*v)) out << *v;
}

void put(std::ostringstream& out, const std::optional<Eigen::Vector3d>& v) {
  for (int a = 0; a < 3; ++a) put(out, v ? std::optional((*v)[a]) : std::nullopt);
}

/// One digest of a trial's inputs: of their digests in order (not of their paths, which move).
std::string combinedSha256(const StudyTrial& t) {
  if (t.input_sha256.empty()) return "";
  std::string digests;
  for (const auto& [file, sha256] : t.input_sha256) digests += sha256;
  return sha256OfText(digests);
}

std::string meanAndSd(const AxisStatistics& s, int axis) {
  if (s.count == 0) return "–";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(4);
  out << s.mean[axis];
  if (s.count > 1) out << " (" << s.sd[axis] << ")";
  return out.str();
}

std::string latexEscaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
      case '%':
      case '$':
      case '#':
      case '_':
      case '{':
      case '}':
        out += std::string("\\") + c;
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      case '\\':
        out += "\\textbackslash{}";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string provenanceLine(const std::vector<StudySummary>& summaries) {
  std::ostringstream out;
  out << "imutrace " << imutraceVersion() << "; " << summaries.back().trials << " trials, "
      << summaries.back().with_reference
      << " with a reference; final position − reference, m: mean (sample sd); inputs' SHA-256 in summary.json";
  return out.str();
}

nlohmann::json statisticsJson(const AxisStatistics& s) {
  nlohmann::json j{{"count", s.count}};
  const auto array = [](const Eigen::Vector3d& v) {
    nlohmann::json a = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) a.push_back(std::isfinite(v[i]) ? nlohmann::json(v[i]) : nlohmann::json());
    return a;
  };
  if (s.count > 0) j["mean_m"] = array(s.mean);
  if (s.count > 1) j["sd_m"] = array(s.sd);
  return j;
}

}  // namespace

std::vector<StudySummary> studySummaries(const std::vector<StudyTrial>& trials) {
  std::vector<StudySummary> out = summarizeGroups(trials);
  out.push_back(summarizeStudy(trials));
  out.back().group = "all";
  return out;
}

std::string studyTrialsCsv(const std::vector<StudyTrial>& trials) {
  std::ostringstream out;
  out.precision(9);
  out << "group,trial_file,name,status,outputs";
  for (const PhaseKind kind : kPhaseKinds) out << ',' << phaseKindName(kind) << "_s";
  for (const char* what : {"reference", "baseline_final", "final", "sigma_final", "exit", "sigma_exit"})
    out << ',' << what << "_x_m," << what << "_y_m," << what << "_z_m";
  out << ",distance_m,mean_speed_mps,peak_speed_mps,peak_accel_mps2,peak_contact_force_N";
  out << ",collisions,strongest_collision_g,strongest_collision_clipped";
  out << ",baseline_error_x_m,baseline_error_y_m,baseline_error_z_m,error_x_m,error_y_m,error_z_m,inputs_sha256\n";
  for (const StudyTrial& t : trials) {
    const bool ok = t.processed();
    out << field(t.group) << ',' << field(t.trial_file) << ',' << field(t.name) << ',' << field(ok ? "ok" : t.error)
        << ',' << field(t.outputs);
    for (const PhaseKind kind : kPhaseKinds) {
      double seconds = NAN;  // empty for a kind the trial has none of
      for (const Phase& p : t.phases) {
        if (p.kind == kind) seconds = (std::isnan(seconds) ? 0.0 : seconds) + (p.end_s - p.start_s);
      }
      put(out, seconds);
    }
    const std::optional<Eigen::Vector3d> none;
    const auto value = [&](const std::optional<Estimate3>& e) { return e ? std::optional(e->value) : none; };
    const auto sigma = [&](const std::optional<Estimate3>& e) { return e ? std::optional(e->sigma) : none; };
    put(out, t.reference_m);
    put(out, ok ? std::optional(t.baseline_final_m) : none);
    put(out, value(t.final_position_m));
    put(out, sigma(t.final_position_m));
    put(out, value(t.exit_position_m));
    put(out, sigma(t.exit_position_m));
    const auto if_ok = [&](double v) { return ok ? std::optional(v) : std::nullopt; };
    put(out, if_ok(t.motion.distance_m));
    put(out, if_ok(t.motion.mean_speed_mps));
    put(out, if_ok(t.motion.peak_speed_mps));
    put(out, if_ok(t.motion.peak_accel_mps2));
    put(out, t.motion.peak_contact_force_N);
    put(out, if_ok(static_cast<double>(t.collisions.size())));
    const Collision* strongest = strongestCollision(t.collisions);
    put(out, strongest ? std::optional(strongest->peak_mps2 / kStandardGravity_mps2) : std::nullopt);
    out << ',' << (strongest ? (strongest->clipped ? "1" : "0") : "");
    put(out, ok && t.reference_m ? std::optional<Eigen::Vector3d>(t.baseline_final_m - *t.reference_m) : none);
    put(out, t.final_position_m && t.reference_m
                 ? std::optional<Eigen::Vector3d>(t.final_position_m->value - *t.reference_m)
                 : none);
    out << ',' << combinedSha256(t) << '\n';
  }
  return out.str();
}

std::string studyTableCsv(const std::vector<StudySummary>& summaries) {
  std::ostringstream out;
  out.precision(6);
  out << "group,solution,trials,mean_x_m,mean_y_m,mean_z_m,sd_x_m,sd_y_m,sd_z_m\n";
  for (const StudySummary& s : summaries) {
    for (const auto& [name, stats] :
         {std::pair{"base algorithm", &s.baseline_error_m}, std::pair{"filter", &s.estimate_error_m}}) {
      out << field(s.group) << ',' << name << ',' << stats->count;
      put(out, stats->count > 0 ? std::optional(stats->mean) : std::nullopt);
      put(out, stats->count > 1 ? std::optional(stats->sd) : std::nullopt);
      out << '\n';
    }
  }
  return out.str();
}

std::string studyTableMarkdown(const std::vector<StudySummary>& summaries) {
  std::ostringstream out;
  out << "| | n | X w/ KF | X w/o KF | Y w/ KF | Y w/o KF | Z w/ KF | Z w/o KF |\n";
  out << "|---|---|---|---|---|---|---|---|\n";
  for (const StudySummary& s : summaries) {
    out << "| " << s.group << " | " << s.with_reference;
    for (int a = 0; a < 3; ++a)
      out << " | " << meanAndSd(s.estimate_error_m, a) << " | " << meanAndSd(s.baseline_error_m, a);
    out << " |\n";
  }
  out << "\n" << provenanceLine(summaries) << "\n";
  return out.str();
}

std::string studyTableLatex(const std::vector<StudySummary>& summaries) {
  std::ostringstream out;
  out << "% " << provenanceLine(summaries) << "\n"
      << "\\begin{table}\n\\centering\n\\begin{tabular}{lrllllll}\n\\hline\n"
      << " & & \\multicolumn{2}{c}{X axis (m)} & \\multicolumn{2}{c}{Y axis (m)} & \\multicolumn{2}{c}{Z axis (m)} "
         "\\\\\n"
      << " & $n$ & w/ KF & w/o KF & w/ KF & w/o KF & w/ KF & w/o KF \\\\\n\\hline\n";
  for (const StudySummary& s : summaries) {
    out << latexEscaped(s.group) << " & " << s.with_reference;
    for (int a = 0; a < 3; ++a)
      out << " & " << meanAndSd(s.estimate_error_m, a) << " & " << meanAndSd(s.baseline_error_m, a);
    out << " \\\\\n";
  }
  out << "\\hline\n\\end{tabular}\n"
      << "\\caption{Final position error, mean (standard deviation), with and without the filter}\n"
      << "\\end{table}\n";
  std::string text = out.str();
  // An empty cell's dash, in LaTeX's own spelling.
  for (std::size_t at = text.find("–"); at != std::string::npos; at = text.find("–", at)) text.replace(at, 3, "--");
  return text;
}

std::string studyCollisionsCsv(const std::vector<StudyTrial>& trials) {
  std::ostringstream out;
  out.precision(9);
  out << "group,trial_file,name,time_s,duration_s,peak_g,clipped,along_path_m,phase\n";
  for (const StudyTrial& t : trials) {
    for (const Collision& c : t.collisions) {
      out << field(t.group) << ',' << field(t.trial_file) << ',' << field(t.name);
      put(out, c.time_s);
      put(out, c.end_s - c.start_s);
      put(out, c.peak_mps2 / kStandardGravity_mps2);
      out << ',' << (c.clipped ? 1 : 0);
      put(out, c.along_path_m);
      out << ',' << (c.phase ? phaseKindName(*c.phase) : "") << '\n';
    }
  }
  return out.str();
}

std::string studySpeedProfilesCsv(const std::vector<StudyTrial>& trials) {
  std::ostringstream out;
  out.precision(9);
  out << "group,trial_file,along_path_m,speed_mps\n";
  for (const StudyTrial& t : trials) {
    for (std::size_t i = 0; i < t.speed_profile_mps.size(); ++i) {
      if (!std::isfinite(t.speed_profile_mps[i])) continue;
      out << field(t.group) << ',' << field(t.trial_file);
      put(out, (static_cast<double>(i) + 0.5) * kSpeedProfileBin_m);
      put(out, t.speed_profile_mps[i]);
      out << '\n';
    }
  }
  return out.str();
}

std::string studyMeanSpeedProfileCsv(const std::vector<StudyTrial>& trials) {
  std::ostringstream out;
  out.precision(9);
  out << "group,along_path_m,trials,mean_speed_mps,sd_speed_mps\n";
  for (const std::string& g : studyGroups(trials)) {
    std::vector<std::vector<double>> by_bin;
    for (const StudyTrial& t : trials) {
      if (t.group != g) continue;
      if (t.speed_profile_mps.size() > by_bin.size()) by_bin.resize(t.speed_profile_mps.size());
      for (std::size_t i = 0; i < t.speed_profile_mps.size(); ++i) {
        if (std::isfinite(t.speed_profile_mps[i])) by_bin[i].push_back(t.speed_profile_mps[i]);
      }
    }
    for (std::size_t i = 0; i < by_bin.size(); ++i) {
      if (by_bin[i].empty()) continue;
      double mean = 0, sq = 0;
      for (const double v : by_bin[i]) mean += v / static_cast<double>(by_bin[i].size());
      for (const double v : by_bin[i]) sq += (v - mean) * (v - mean);
      const std::size_t n = by_bin[i].size();
      out << field(g);
      put(out, (static_cast<double>(i) + 0.5) * kSpeedProfileBin_m);
      out << ',' << n;
      put(out, mean);
      put(out, n > 1 ? std::optional(std::sqrt(sq / static_cast<double>(n - 1))) : std::nullopt);
      out << '\n';
    }
  }
  return out.str();
}

nlohmann::json studySummaryJson(const std::vector<StudyTrial>& trials, const std::vector<StudySummary>& summaries,
                                const StudyProvenance& provenance) {
  nlohmann::json j{{"format", "imutrace-study-summary"}, {"version", 1}};
  j["imutrace_version"] = std::string(imutraceVersion());
  j["study"] = provenance.name;
  if (!provenance.study_file.empty()) {
    j["study_file"] = provenance.study_file;
    if (auto digest = sha256OfFile(provenance.study_file)) j["study_file_sha256"] = *digest;
  }
  nlohmann::json overrides = nlohmann::json::object();
  for (const auto& [name, value] : provenance.overrides) overrides[name] = value;
  j["settings_set"] = overrides;
  nlohmann::json tables = nlohmann::json::array();
  for (const StudySummary& s : summaries) {
    tables.push_back({{"group", s.group},
                      {"trials", s.trials},
                      {"processed", s.processed},
                      {"with_reference", s.with_reference},
                      {"base_algorithm_error", statisticsJson(s.baseline_error_m)},
                      {"filter_error", statisticsJson(s.estimate_error_m)}});
  }
  j["tables"] = tables;
  nlohmann::json rows = nlohmann::json::array();
  for (const StudyTrial& t : trials) {
    nlohmann::json inputs = nlohmann::json::array();
    for (const auto& [file, sha256] : t.input_sha256) inputs.push_back({{"file", file}, {"sha256", sha256}});
    rows.push_back({{"group", t.group},
                    {"trial_file", t.trial_file},
                    {"status", t.processed() ? "ok" : t.error},
                    {"outputs", t.outputs},
                    {"inputs", inputs}});
  }
  j["trials"] = rows;
  return j;
}

std::optional<Diagnostic> writeStudyOutputs(const std::vector<StudyTrial>& trials, const StudyProvenance& provenance,
                                            const std::string& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return Diagnostic{folder, 0, "cannot create the folder: " + ec.message()};
  const std::vector<StudySummary> summaries = studySummaries(trials);
  for (const auto& [name, text] :
       {std::pair{"trials.csv", studyTrialsCsv(trials)}, std::pair{"table.csv", studyTableCsv(summaries)},
        std::pair{"table.md", studyTableMarkdown(summaries)}, std::pair{"table.tex", studyTableLatex(summaries)},
        std::pair{"collisions.csv", studyCollisionsCsv(trials)},
        std::pair{"speed_along_path.csv", studySpeedProfilesCsv(trials)},
        std::pair{"speed_along_path_mean.csv", studyMeanSpeedProfileCsv(trials)},
        std::pair{"summary.json", studySummaryJson(trials, summaries, provenance).dump(2) + "\n"}}) {
    if (auto error = writeFileAtomically(folder + "/" + name, text)) return error;
  }
  return writeStudyMat(trials, summaries, provenance, folder);
}

}  // namespace imutrace::nav
