#include "imutrace/io/calibration_file.hpp"

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "imutrace/io/atomic_file.hpp"
#include "imutrace/io/json_access.hpp"

namespace imutrace {
namespace {

nlohmann::json sensorJson(const SensorCalibration& s) {
  const Eigen::Matrix3d& m = s.matrix;
  return {{"bias", {s.bias.x(), s.bias.y(), s.bias.z()}},
          {"matrix", {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)}},
          {"fitted", s.fitted},
          {"matrix_fitted", s.matrix_fitted},
          {"verdict", s.verdict},
          {"quality", s.quality}};
}

std::optional<Diagnostic> sensorFromJson(const nlohmann::json& j, const std::string& name, const std::string& file,
                                         SensorCalibration& out) {
  if (!j.contains(name)) return std::nullopt;  // identity
  const auto& s = j[name];
  const auto bad = [&](const std::string& what) { return Diagnostic{file, 0, name + "." + what}; };
  if (!s.contains("bias") || !s["bias"].is_array() || s["bias"].size() != 3)
    return bad("bias: expected three numbers (SI)");
  if (!s.contains("matrix") || !s["matrix"].is_array() || s["matrix"].size() != 9) {
    return bad("matrix: expected nine numbers (3x3, row-major)");
  }
  for (int i = 0; i < 3; ++i) {
    if (!s["bias"][static_cast<std::size_t>(i)].is_number()) return bad("bias: expected three numbers (SI)");
    out.bias[i] = s["bias"][static_cast<std::size_t>(i)].get<double>();
  }
  for (int i = 0; i < 9; ++i) {
    if (!s["matrix"][static_cast<std::size_t>(i)].is_number()) return bad("matrix: expected nine numbers");
    out.matrix(i / 3, i % 3) = s["matrix"][static_cast<std::size_t>(i)].get<double>();
  }
  if (std::abs(out.matrix.determinant()) < 1e-9) return bad("matrix: singular");
  const auto fitted = memberOr<bool>(s, "fitted", true);
  if (!fitted) return bad("fitted: expected true or false");
  const auto verdict = memberOr<std::string>(s, "verdict", "");
  if (!verdict) return bad("verdict: expected a text");
  const auto quality = memberOr<nlohmann::json>(s, "quality", nlohmann::json::object());
  if (!quality) return bad("quality: expected an object");
  // Without "matrix_fitted" (files written before it, or by hand) M counts as measured unless
  // the verdict says "bias only" (as imutrace wrote of such a gyroscope) or M is a signed
  // permutation, the axes alone, which no fit gives.
  const bool bias_only = verdict->find("bias only") != std::string::npos;
  const bool axes_only = ((out.matrix.array().abs() == 1).cast<int>().colwise().sum().array() == 1).all() &&
                         ((out.matrix.array().abs() == 1) || (out.matrix.array() == 0)).all();
  const auto matrix_fitted = memberOr<bool>(s, "matrix_fitted", *fitted && !bias_only && !axes_only);
  if (!matrix_fitted) return bad("matrix_fitted: expected true or false");
  out.fitted = *fitted, out.matrix_fitted = *fitted && *matrix_fitted, out.verdict = *verdict, out.quality = *quality;
  return std::nullopt;
}

}  // namespace

nlohmann::json toJson(const Calibration& c) {
  nlohmann::json poses = nlohmann::json::array();
  for (const auto& p : c.poses) {
    const Eigen::Vector3d& a = p.accel_mean;
    const Eigen::Vector3d& g = p.gyro_mean;
    poses.push_back({{"start_s", p.start_s},
                     {"end_s", p.end_s},
                     {"samples", p.samples},
                     {"accel_mean_mps2", {a.x(), a.y(), a.z()}},
                     {"gyro_mean_radps", {g.x(), g.y(), g.z()}}});
  }
  return {{"format", "imutrace-calibration"},
          {"version", kCalibrationFileVersion},
          {"model", "raw = matrix * (true + bias) + noise; bias in SI (m/s^2, rad/s, T); matrix row-major"},
          {"source", c.source},
          {"device_address", c.device_address},
          {"recorded_epoch_ms", std::llround(c.recorded_epoch_s * 1e3)},
          {"inputs", {{"gravity_mps2", c.inputs.gravity_mps2}, {"field_T", c.inputs.field_T}}},
          {"accelerometer", sensorJson(c.accelerometer)},
          {"gyroscope", sensorJson(c.gyroscope)},
          {"magnetometer", sensorJson(c.magnetometer)},
          {"static_poses", poses}};
}

Expected<Calibration> loadCalibration(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Diagnostic{path, 0, "cannot open"};
  std::ostringstream text;
  text << in.rdbuf();
  auto parsed = parseJson(text.str(), path);
  if (!parsed) return parsed.error();
  const nlohmann::json& j = *parsed;
  if (!j.is_object() || memberOr<std::string>(j, "format", "") != "imutrace-calibration") {
    return Diagnostic{path, 0, "expected \"format\": \"imutrace-calibration\""};
  }
  if (!j.contains("version") || !j["version"].is_number_integer() ||
      j["version"].get<int>() > kCalibrationFileVersion) {
    return Diagnostic{path, 0, "version: expected 1 (a newer file needs a newer imutrace)"};
  }
  Calibration c;
  const auto wrong = [&](const std::string& key, const std::string& expected) {
    return Diagnostic{path, 0, key + ": expected " + expected};
  };
  const auto source = memberOr<std::string>(j, "source", "");
  const auto address = memberOr<std::string>(j, "device_address", "");
  const auto epoch_ms = memberOr<double>(j, "recorded_epoch_ms", 0.0);
  if (!source) return wrong("source", "a text");
  if (!address) return wrong("device_address", "the board's MAC address, a text");
  if (!epoch_ms) return wrong("recorded_epoch_ms", "a number (ms since 1970)");
  c.source = *source, c.device_address = *address, c.recorded_epoch_s = *epoch_ms * 1e-3;
  if (j.contains("inputs")) {
    if (!j["inputs"].is_object()) return wrong("inputs", "an object with gravity_mps2 and field_T");
    const auto gravity = memberOr<double>(j["inputs"], "gravity_mps2", c.inputs.gravity_mps2);
    const auto field = memberOr<double>(j["inputs"], "field_T", c.inputs.field_T);
    if (!gravity) return wrong("inputs.gravity_mps2", "a number (m/s²)");
    if (!field) return wrong("inputs.field_T", "a number (T)");
    c.inputs.gravity_mps2 = *gravity, c.inputs.field_T = *field;
  }
  for (const auto& [name, target] : {std::pair{"accelerometer", &c.accelerometer}, std::pair{"gyroscope", &c.gyroscope},
                                     std::pair{"magnetometer", &c.magnetometer}}) {
    if (auto error = sensorFromJson(j, name, path, *target)) return *error;
  }
  // The poses, for showing the fit (files of earlier versions have no means: left out).
  const auto vector = [](const nlohmann::json& v) -> std::optional<Eigen::Vector3d> {
    if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
      return std::nullopt;
    return Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
  };
  if (j.contains("static_poses")) {
    if (!j["static_poses"].is_array()) return wrong("static_poses", "a list of poses");
    for (const auto& p : j["static_poses"]) {
      if (!p.is_object() || !p.contains("accel_mean_mps2")) break;  // an earlier version's
      const auto a = vector(p["accel_mean_mps2"]);
      const auto g = vector(p.value("gyro_mean_radps", nlohmann::json()));
      const auto start = memberOr<double>(p, "start_s", 0.0), end = memberOr<double>(p, "end_s", 0.0);
      const auto samples = memberOr<std::size_t>(p, "samples", 0);
      if (!a || !g || !start || !end || !samples)
        return wrong("static_poses", "poses of start_s, end_s, samples, accel_mean_mps2 and gyro_mean_radps");
      c.poses.push_back({*start, *end, *samples, *a, *g});
    }
  }
  return c;
}

std::optional<Diagnostic> saveCalibration(const Calibration& calibration, const std::string& path) {
  return writeFileKeepingBackup(path, toJson(calibration).dump(2) + "\n");
}

Expected<FoundCalibration> findCalibration(const std::filesystem::path& folder, const std::string& device_address,
                                           double epoch_s) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::optional<FoundCalibration> before, after;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".json") continue;
    auto c = loadCalibration(entry.path().string());
    if (!c || c->device_address != device_address) continue;
    // The latest recorded before the trial; failing that, the earliest after it.
    auto& slot = c->recorded_epoch_s <= epoch_s ? before : after;
    const bool better =
        !slot || (c->recorded_epoch_s <= epoch_s ? c->recorded_epoch_s > slot->calibration.recorded_epoch_s
                                                 : c->recorded_epoch_s < slot->calibration.recorded_epoch_s);
    if (better) slot = FoundCalibration{entry.path(), std::move(*c)};
  }
  if (ec) return Diagnostic{folder.string(), 0, "cannot list the calibrations folder: " + ec.message()};
  if (before) return *before;
  if (after) return *after;
  return Diagnostic{folder.string(), 0, "no calibration of board " + device_address + " in this folder"};
}

void applyBoardCalibration(Trial& trial, const std::filesystem::path& folder) {
  const SensorStream* accel = trial.specificForce();
  if (accel == nullptr || accel->provenance.device_address.empty()) return;
  const std::string& board = accel->provenance.device_address;
  auto found = findCalibration(folder, board, trial.origin_epoch_s);
  if (!found) {
    trial.warnings.push_back({folder.string(), 0, "no calibration of board " + board + ": the sensors are as read"});
    return;
  }
  applyCalibration(found->calibration, trial);
  trial.calibration = found->file.string();
  const double days = (trial.origin_epoch_s - found->calibration.recorded_epoch_s) / 86400;
  char when[96];
  std::snprintf(when, sizeof when, "recorded %.1f days %s the trial", std::abs(days), days >= 0 ? "before" : "after");
  trial.warnings.push_back({found->file.string(), 0,
                            "calibration of board " + board + " applied (" +
                                (found->calibration.recorded_epoch_s > 0 ? std::string(when) : "its date unknown") +
                                ")"});
}

}  // namespace imutrace
