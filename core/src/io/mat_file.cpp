#include "imutrace/io/mat_file.hpp"

#include <matio.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>

#include "imutrace/conventions.hpp"
#include "imutrace/version.hpp"

namespace imutrace::nav {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A variable matio frees: a struct frees the fields set into it.
using Owned = std::unique_ptr<matvar_t, decltype(&Mat_VarFree)>;

/// A double matrix, rows × columns, from `at(row, column)`.
template <class At>
matvar_t* matrix(std::size_t rows, std::size_t columns, At at) {
  std::vector<double> data(rows * columns);
  for (std::size_t c = 0; c < columns; ++c) {
    for (std::size_t r = 0; r < rows; ++r) data[c * rows + r] = at(r, c);  // column-major, as MATLAB
  }
  std::size_t dims[2] = {rows, columns};
  return Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data.data(), 0);
}

matvar_t* number(double v) {
  return matrix(1, 1, [v](std::size_t, std::size_t) { return v; });
}

matvar_t* vector3(const std::optional<Eigen::Vector3d>& v) {
  return matrix(1, 3, [&](std::size_t, std::size_t c) { return v ? (*v)[static_cast<int>(c)] : kNaN; });
}

matvar_t* column(const std::vector<double>& v) {
  return matrix(v.size(), 1, [&](std::size_t r, std::size_t) { return v[r]; });
}

matvar_t* rows3(const std::vector<Eigen::Vector3d>& v) {
  return matrix(v.size(), 3, [&](std::size_t r, std::size_t c) { return v[r][static_cast<int>(c)]; });
}

/// UTF-16, MATLAB's own char: matio counts a UTF-8 text's dimensions in characters and walks
/// that many through the bytes (beyond them, were it given the bytes' count).
std::vector<std::uint16_t> utf16(const std::string& s) {
  std::vector<std::uint16_t> out;
  for (std::size_t i = 0; i < s.size();) {
    const auto byte = static_cast<unsigned char>(s[i]);
    const std::size_t length = byte < 0x80         ? 1
                               : byte >> 5 == 0x6  ? 2
                               : byte >> 4 == 0xe  ? 3
                               : byte >> 3 == 0x1e ? 4
                                                   : 0;
    char32_t c = 0xfffd;  // a byte that starts no character: the replacement character
    if (length > 0 && i + length <= s.size()) {
      c = length == 1 ? byte : byte & (0x7f >> length);
      for (std::size_t k = 1; k < length; ++k) c = (c << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3f);
    }
    i += length > 0 ? length : 1;
    if (c >= 0x10000) {
      c -= 0x10000;
      out.push_back(static_cast<std::uint16_t>(0xd800 + (c >> 10)));
      out.push_back(static_cast<std::uint16_t>(0xdc00 + (c & 0x3ff)));
    } else {
      out.push_back(static_cast<std::uint16_t>(c));
    }
  }
  return out;
}

matvar_t* text(const std::string& s) {
  std::vector<std::uint16_t> units = utf16(s);
  std::size_t dims[2] = {1, units.size()};
  return Mat_VarCreate(nullptr, MAT_C_CHAR, MAT_T_UINT16, 2, dims, units.data(), 0);
}

/// A 1 × n struct array: `fields` names its fields, `row(i)` gives row i's values in that order.
template <class Row>
matvar_t* structs(const std::vector<const char*>& fields, std::size_t n, Row row) {
  std::vector<const char*> names = fields;
  names.push_back(nullptr);
  const std::size_t dims[2] = {1, n};
  matvar_t* s = Mat_VarCreateStruct2(nullptr, 2, dims, names.data());
  for (std::size_t i = 0; i < n; ++i) {
    const std::vector<matvar_t*> values = row(i);
    // Each field is set once (the names are distinct): nothing is replaced, nothing to free.
    for (std::size_t f = 0; f < fields.size(); ++f) Mat_VarSetStructFieldByIndex(s, f, i, values[f]);
  }
  return s;
}

matvar_t* phasesVar(const std::vector<Phase>& phases) {
  return structs({"kind", "start_s", "end_s", "manual"}, phases.size(), [&](std::size_t i) {
    const Phase& p = phases[i];
    return std::vector<matvar_t*>{text(std::string(phaseKindName(p.kind))), number(p.start_s), number(p.end_s),
                                  number(p.manual ? 1 : 0)};
  });
}

matvar_t* collisionsVar(const std::vector<Collision>& collisions) {
  return structs({"time_s", "start_s", "end_s", "peak_mps2", "clipped", "along_path_m", "phase"}, collisions.size(),
                 [&](std::size_t i) {
                   const Collision& c = collisions[i];
                   return std::vector<matvar_t*>{number(c.time_s),
                                                 number(c.start_s),
                                                 number(c.end_s),
                                                 number(c.peak_mps2),
                                                 number(c.clipped ? 1 : 0),
                                                 number(c.along_path_m.value_or(kNaN)),
                                                 text(c.phase ? std::string(phaseKindName(*c.phase)) : "")};
                 });
}

matvar_t* trajectoryVar(const Trajectory& t) {
  std::vector<Eigen::Vector3d> p, v;
  for (const NavState& s : t.states) p.push_back(s.p_global_m), v.push_back(s.v_global_mps);
  const auto q = matrix(t.size(), 4, [&](std::size_t r, std::size_t c) {
    const Quaternion& x = t.states[r].q_global_imu;
    return c == 0 ? x.w() : x.vec()[static_cast<int>(c) - 1];  // w first
  });
  const bool sigma = !t.sigma_position_m.empty();
  return structs({"time_s", "position_m", "velocity_mps", "acceleration_mps2", "q_global_imu_wxyz", "sigma_position_m",
                  "sigma_velocity_mps", "sigma_attitude_rad"},
                 1, [&](std::size_t) {
                   return std::vector<matvar_t*>{column(t.time_s),
                                                 rows3(p),
                                                 rows3(v),
                                                 rows3(t.accel_global_mps2),
                                                 q,
                                                 rows3(sigma ? t.sigma_position_m : std::vector<Eigen::Vector3d>{}),
                                                 rows3(sigma ? t.sigma_velocity_mps : std::vector<Eigen::Vector3d>{}),
                                                 rows3(sigma ? t.sigma_attitude_rad : std::vector<Eigen::Vector3d>{})};
                 });
}

matvar_t* signalsVar(const Trial& trial) {
  // Field names MATLAB takes: letters, digits and '_', a letter first, each once.
  std::vector<std::string> names;
  for (const SensorStream& s : trial.streams) {
    std::string name = s.name;
    for (char& c : name) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    if (name.empty() || !std::isalpha(static_cast<unsigned char>(name.front()))) name = "s_" + name;
    const std::string stem = name;
    for (int k = 2; std::find(names.begin(), names.end(), name) != names.end(); ++k)
      name = stem + "_" + std::to_string(k);
    names.push_back(name);
  }
  std::vector<const char*> fields;
  for (const std::string& n : names) fields.push_back(n.c_str());
  return structs(fields, 1, [&](std::size_t) {
    std::vector<matvar_t*> out;
    for (const SensorStream& s : trial.streams) {
      out.push_back(structs({"time_s", "values", "unit", "calibrated"}, 1, [&](std::size_t) {
        return std::vector<matvar_t*>{
            column(s.time_s),
            matrix(s.size(), s.channels(), [&](std::size_t r, std::size_t c) { return s.value(r, c); }), text(s.unit),
            number(s.calibrated ? 1 : 0)};
      }));
    }
    return out;
  });
}

std::optional<Eigen::Vector3d> valueOf(const std::optional<Estimate3>& e) {
  return e ? std::optional(e->value) : std::nullopt;
}
std::optional<Eigen::Vector3d> sigmaOf(const std::optional<Estimate3>& e) {
  return e ? std::optional(e->sigma) : std::nullopt;
}

Owned owned(matvar_t* var) {
  return Owned(var, &Mat_VarFree);
}

/// Writes into `path` atomically (a file beside it, renamed over it once closed).
template <class Write>
std::optional<Diagnostic> writeMat(const std::string& path, Write write) {
  const std::string partial = path + ".partial";
  const std::string header = "MATLAB 5.0 MAT-file, written by imutrace " + std::string(imutraceVersion());
  mat_t* mat = Mat_CreateVer(partial.c_str(), header.c_str(), MAT_FT_MAT5);
  if (mat == nullptr) return Diagnostic{path, 0, "cannot create the MAT file"};
  const bool written = write(mat);
  const bool closed = Mat_Close(mat) == 0;
  std::error_code ec;
  if (!written || !closed) {
    std::filesystem::remove(partial, ec);
    return Diagnostic{path, 0, "cannot write the MAT file"};
  }
  std::filesystem::rename(partial, path, ec);
  if (ec) return Diagnostic{path, 0, "cannot replace the MAT file: " + ec.message()};
  return std::nullopt;
}

/// Writes `var` as the variable `name`.
bool put(mat_t* mat, const std::string& name, matvar_t& var) {
  std::free(var.name);
  var.name = strdup(name.c_str());
  return Mat_VarWrite(mat, &var, MAT_COMPRESSION_ZLIB) == 0;
}

}  // namespace

std::optional<Diagnostic> writeTrialMat(const ProcessResult& r, const Trial& trial, const TrialFile& file,
                                        const std::string& path) {
  const Owned var =
      owned(structs({"name", "trial_file", "imutrace_version", "signals", "phases", "gravity_mps2", "estimate",
                     "baseline", "final_position_m", "sigma_final_position_m", "exit_position_m",
                     "sigma_exit_position_m", "exit_time_s", "reference_final_position_m", "collisions"},
                    1, [&](std::size_t) {
                      return std::vector<matvar_t*>{text(trial.name),
                                                    text(file.location.string()),
                                                    text(std::string(imutraceVersion())),
                                                    signalsVar(trial),
                                                    phasesVar(r.phases),
                                                    number(r.gravity_mps2),
                                                    trajectoryVar(r.estimate ? *r.estimate : Trajectory{}),
                                                    trajectoryVar(r.baseline),
                                                    vector3(valueOf(r.final_position_m)),
                                                    vector3(sigmaOf(r.final_position_m)),
                                                    vector3(valueOf(r.exit_position_m)),
                                                    vector3(sigmaOf(r.exit_position_m)),
                                                    number(r.exit_time_s.value_or(kNaN)),
                                                    vector3(file.reference_final_position_m),
                                                    collisionsVar(r.collisions)};
                    }));
  return writeMat(path, [&](mat_t* mat) { return put(mat, "trial", *var); });
}

std::optional<Diagnostic> writeStudyMat(const std::vector<StudyTrial>& trials,
                                        const std::vector<StudySummary>& summaries, const StudyProvenance& provenance,
                                        const std::string& folder) {
  const auto statistics = [](const AxisStatistics& s) {
    return structs({"count", "mean_m", "sd_m"}, 1, [&](std::size_t) {
      return std::vector<matvar_t*>{number(static_cast<double>(s.count)),
                                    vector3(s.count > 0 ? std::optional(s.mean) : std::nullopt),
                                    vector3(s.count > 1 ? std::optional(s.sd) : std::nullopt)};
    });
  };
  const Owned study = owned(structs({"name", "imutrace_version", "study_file", "table"}, 1, [&](std::size_t) {
    return std::vector<matvar_t*>{
        text(provenance.name), text(std::string(imutraceVersion())), text(provenance.study_file),
        structs({"group", "trials", "processed", "with_reference", "base_algorithm_error", "filter_error"},
                summaries.size(), [&](std::size_t i) {
                  const StudySummary& s = summaries[i];
                  return std::vector<matvar_t*>{text(s.group),
                                                number(static_cast<double>(s.trials)),
                                                number(static_cast<double>(s.processed)),
                                                number(static_cast<double>(s.with_reference)),
                                                statistics(s.baseline_error_m),
                                                statistics(s.estimate_error_m)};
                })};
  }));
  const Owned rows =
      owned(structs({"group", "trial_file", "name", "status", "outputs", "phases", "reference_m", "baseline_final_m",
                     "final_m", "sigma_final_m", "exit_m", "sigma_exit_m", "distance_m", "mean_speed_mps",
                     "peak_speed_mps", "peak_accel_mps2", "collisions", "speed_profile_mps", "mat_variable"},
                    trials.size(), [&](std::size_t i) {
                      const StudyTrial& t = trials[i];
                      const bool ok = t.processed();
                      const auto if_ok = [ok](double v) { return ok ? v : kNaN; };
                      return std::vector<matvar_t*>{text(t.group),
                                                    text(t.trial_file),
                                                    text(t.name),
                                                    text(ok ? "ok" : t.error),
                                                    text(t.outputs),
                                                    phasesVar(t.phases),
                                                    vector3(t.reference_m),
                                                    vector3(ok ? std::optional(t.baseline_final_m) : std::nullopt),
                                                    vector3(valueOf(t.final_position_m)),
                                                    vector3(sigmaOf(t.final_position_m)),
                                                    vector3(valueOf(t.exit_position_m)),
                                                    vector3(sigmaOf(t.exit_position_m)),
                                                    number(if_ok(t.motion.distance_m)),
                                                    number(if_ok(t.motion.mean_speed_mps)),
                                                    number(if_ok(t.motion.peak_speed_mps)),
                                                    number(if_ok(t.motion.peak_accel_mps2)),
                                                    collisionsVar(t.collisions),
                                                    column(t.speed_profile_mps),
                                                    text(t.outputs.empty() ? "" : studyPlaceName(i, "trial_"))};
                    }));
  return writeMat(folder + "/study.mat", [&](mat_t* mat) {
    if (!put(mat, "study", *study) || !put(mat, "trials", *rows)) return false;
    // Each trial's own struct, read from its trial.mat and written on, one at a time.
    for (std::size_t i = 0; i < trials.size(); ++i) {
      if (trials[i].outputs.empty()) continue;
      mat_t* own = Mat_Open((folder + "/" + trials[i].outputs + "/trial.mat").c_str(), MAT_ACC_RDONLY);
      if (own == nullptr) return false;
      const Owned var = owned(Mat_VarRead(own, "trial"));
      Mat_Close(own);
      if (!var || !put(mat, studyPlaceName(i, "trial_"), *var)) return false;
    }
    return true;
  });
}

}  // namespace imutrace::nav
