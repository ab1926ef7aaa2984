#include "imutrace/io/simulation_files.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "imutrace/conventions.hpp"
#include "imutrace/io/atomic_file.hpp"
#include "imutrace/io/metabase.hpp"
#include "imutrace/io/trial_file.hpp"

namespace fs = std::filesystem;

namespace imutrace::sim {
namespace {

constexpr const char* kDeviceAddress = "D5A1A2B3C4E5";
constexpr const char* kFileStart = "2026-01-01T00.00.00.000";  // the simulator's epoch of simulation time 0

/// The stream as MetaBase writes it: g, deg/s or T with the app's decimals; a quaternion's
/// components as numbers.
std::string metabaseCsv(const SimulatedStream& s) {
  std::vector<MetaBaseColumn> columns;
  std::vector<double> values;
  if (s.kind == SensorKind::OrientationQuaternion) {
    for (const char* c : {"w", "x", "y", "z"}) columns.push_back({std::string(c) + " (number)", 1.0, 6});
    for (const Eigen::Vector4d& q : s.orientation_wxyz) values.insert(values.end(), {q[0], q[1], q[2], q[3]});
    return metabaseCsvText(s.epochs_s, values, columns);
  }
  const Quantity quantity = sensorQuantity(s.kind);
  const bool rate = quantity == Quantity::AngularRate, field = quantity == Quantity::MagneticField;
  const std::string unit = rate ? "deg/s" : field ? "T" : "g";
  const double from_si = rate ? 180.0 / kPi : field ? 1.0 : 1 / kStandardGravity_mps2;
  for (const char* axis : {"x", "y", "z"})
    columns.push_back({std::string(axis) + "-axis (" + unit + ")", from_si, field ? 9 : 3});
  values.reserve(3 * s.values.size());
  for (const Eigen::Vector3d& v : s.values) values.insert(values.end(), {v.x(), v.y(), v.z()});
  return metabaseCsvText(s.epochs_s, values, columns);
}

/// The sensor as MetaBase names it in a file name: "Accelerometer", "Linear Acceleration".
std::string sensorLabel(SensorKind kind) {
  std::string label;
  bool capital = true;
  for (const char c : sensorKindName(kind)) {
    if (c == '-') {
      label += ' ';
      capital = true;
      continue;
    }
    label += capital ? static_cast<char>(c - 'a' + 'A') : c;
    capital = false;
  }
  return kind == SensorKind::OrientationQuaternion ? "Quaternion" : label;
}

std::string fileName(const SimulatedStream& s) {
  const std::string sensor = sensorLabel(s.kind);
  MetaBaseFileName name;
  name.label = "sim";
  name.device_name = "MetaWear";
  name.start_local = kFileStart;
  name.device_address = kDeviceAddress;
  name.sensor = sensor;
  name.rate_hz = s.nominal_rate_hz;
  name.firmware = "1.4.5";
  return metabaseFileName(name);
}

std::string truthCsv(const Simulation& sim) {
  std::string out = "time_s,px_m,py_m,pz_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,qw,qx,qy,qz\n";
  char row[400];
  for (const TruthSample& t : sim.truth) {
    const MotionState& s = t.state;
    const Eigen::Vector4d q = toWxyz(s.q_global_imu);
    const int n = std::snprintf(
        row, sizeof row, "%.6f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.12f,%.12f,%.12f,%.12f\n", t.time_s,
        s.p_global_m.x(), s.p_global_m.y(), s.p_global_m.z(), s.v_global_mps.x(), s.v_global_mps.y(),
        s.v_global_mps.z(), s.a_global_mps2.x(), s.a_global_mps2.y(), s.a_global_mps2.z(), q[0], q[1], q[2], q[3]);
    out.append(row, static_cast<std::size_t>(n));
  }
  return out;
}

nlohmann::json vectorJson(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

std::string truthJson(const Simulation& sim) {
  nlohmann::json j;
  j["format"] = "imutrace-truth";
  j["version"] = 1;
  j["scenario"] = sim.scenario;
  j["seed"] = sim.seed;
  j["parameters"] = sim.parameters;
  j["time_base"] = "trial time: seconds since the epoch of the first accelerometer row";
  j["events"] = nlohmann::json::array();
  for (const auto& e : sim.events) j["events"].push_back({{"name", e.name}, {"time_s", e.time_s}});
  j["gravity_mps2"] = sim.parameters.at("gravity_mps2");
  j["magnet_distances_m"] = sim.magnet_distances_m;
  for (const auto& s : sim.streams) {
    nlohmann::json e;
    e["initial_bias"] = vectorJson(s.errors.initial_bias);
    e["final_bias"] = vectorJson(s.errors.final_bias);
    e["matrix"] = std::vector<double>{s.errors.matrix(0, 0), s.errors.matrix(0, 1), s.errors.matrix(0, 2),
                                      s.errors.matrix(1, 0), s.errors.matrix(1, 1), s.errors.matrix(1, 2),
                                      s.errors.matrix(2, 0), s.errors.matrix(2, 1), s.errors.matrix(2, 2)};
    e["clock_drift_ppm"] = s.errors.drift_ppm;
    e["model"] = "raw = matrix * (true + bias) + noise; bias in SI units (m/s^2, rad/s, T)";
    j["sensors"][std::string(sensorKindName(s.kind))] = e;
  }
  return j.dump(2) + "\n";
}

}  // namespace

std::optional<Diagnostic> writeSimulation(const Simulation& sim, const std::string& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return Diagnostic{folder, 0, "cannot create the folder: " + ec.message()};
  TrialFile trial;
  trial.location = fs::absolute(fs::path(folder) / "trial.json");
  trial.document = nlohmann::json::object();
  for (const auto& s : sim.streams) {
    const fs::path file = fs::path(folder) / fileName(s);
    if (auto error = writeFileAtomically(file.string(), metabaseCsv(s))) return error;
    trial.sensors.push_back({std::string(sensorKindName(s.kind)), fs::absolute(file), std::nullopt});
  }
  if (sim.scenario.starts_with("rail") || sim.scenario == "pipe") {
    const Parameters& p = sim.parameters;
    PathSpec path;
    path.direction_global = Eigen::Vector3d(p.at("direction_x"), p.at("direction_y"), p.at("direction_z")).normalized();
    path.length_m = p.at("length_m");
    path.inner_diameter_m = sim.scenario == "pipe" ? p.at("inner_diameter_m") : 0.0;
    // A straight rail holds its carriage on the axis (2 mm of play); a roll arm or a spin moves
    // the IMU off it, by an amount no bound describes well (a ring of that radius).
    if (sim.scenario.starts_with("rail") && p.at("roll_max_deg") == 0 && p.at("spin_rate_radps") == 0) {
      path.axis_tolerance_m = 0.002;
    }
    if (sim.scenario.starts_with("rail")) {
      // The rig's tolerances, as its user would enter them: the carriage at rest on the axis to
      // 1 mm (or the spin's eccentricity), and still when it rests.
      const double rest_offset_m = p.at("spin_rate_radps") != 0 ? p.at("spin_offset_m") : 0.001;
      trial.document["filter"] = {{"rest_on_axis_sigma_m", std::max(0.001, rest_offset_m)},
                                  {"zero_velocity_sigma_mps", 0.0005}};
    }
    // Magnets placed at various depths, or leaning, as the lab would state them: how deep at
    // most, and how far they may lean.
    auto& filter = trial.document["filter"];
    const double tilt_deg = p.at("magnet_tilt_max_deg"), depth_max_m = p.at("magnet_depth_max_m");
    if (tilt_deg > 0 || depth_max_m > p.at("magnet_depth_m"))
      filter["magnet_offset_m"] = std::max(p.at("magnet_depth_m"), depth_max_m);
    if (tilt_deg > 0) filter["magnet_tilt_max_deg"] = tilt_deg;
    if (filter.empty()) trial.document.erase("filter");
    path.exit_at_end = sim.scenario == "pipe";
    trial.path = path;
  }
  if (sim.scenario == "hand-turns" && !sim.truth.empty()) {
    // Held in the hand, its rests are detected up to 0.8 s into the turns (as it starts, a turn's
    // rate is within what a tremor's strays by): its user sets them, at the turns' start and end.
    const auto at = [&](const char* name) {
      for (const MotionEvent& e : sim.events)
        if (e.name == name) return e.time_s;
      return 0.0;
    };
    trial.phases = {{PhaseKind::PriorStatic, 0, at("motion_start"), true},
                    {PhaseKind::Dynamic, at("motion_start"), at("motion_end"), true},
                    {PhaseKind::PosteriorStatic, at("motion_end"), sim.truth.back().time_s, true}};
  }
  trial.landmark_distances_m = sim.magnet_distances_m;
  // The rest at the end: before the IMU is taken out, when the trial has handling.
  if (!sim.truth.empty()) {
    double rest_end_s = sim.truth.back().time_s;
    for (const MotionEvent& e : sim.events) {
      if (e.name == "handling_start") rest_end_s = e.time_s;
    }
    const auto at =
        std::find_if(sim.truth.begin(), sim.truth.end(), [&](const TruthSample& s) { return s.time_s >= rest_end_s; });
    trial.reference_final_position_m = (at == sim.truth.end() ? sim.truth.back() : *at).state.p_global_m;
  }
  trial.document["simulated"] = {{"scenario", sim.scenario}, {"seed", sim.seed}, {"truth", "truth.csv"}};
  if (auto error = saveTrialFile(trial, trial.location)) return error;
  if (auto error = writeFileAtomically((fs::path(folder) / "truth.csv").string(), truthCsv(sim))) return error;
  return writeFileAtomically((fs::path(folder) / "truth.json").string(), truthJson(sim));
}

}  // namespace imutrace::sim
