#include "imutrace/io/process_outputs.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>

#include "imutrace/io/atomic_file.hpp"

namespace imutrace::nav {
namespace {

/// Appends a number with `decimals` digits after the point (trailing zeros dropped), or nothing
/// for NaN (an empty field). Fixed point by integers: a one-hour trajectory has six million of
/// them, and the general formatting of the standard library takes most of the time there.
void put(std::string& out, double v, char after = ',', int decimals = 6) {
  static constexpr double kPowers[] = {1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
  if (!std::isfinite(v)) {
    out.push_back(after);
    return;
  }
  const double scaled = std::abs(v) * kPowers[decimals];
  char buffer[40];
  char* end = buffer;
  if (scaled < 9e15) {
    auto units = static_cast<std::uint64_t>(std::llround(scaled));
    int shown = decimals;
    while (shown > 0 && units % 10 == 0) units /= 10, --shown;
    char digits[24];
    int n = 0;
    do {
      digits[n++] = static_cast<char>('0' + units % 10);
      units /= 10;
    } while (units > 0 || n <= shown);
    if (v < 0 && (n > 1 || digits[0] != '0')) *end++ = '-';
    for (int i = n - 1; i >= 0; --i) {
      *end++ = digits[i];
      if (i == shown && shown > 0) *end++ = '.';
    }
  } else {
    end = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general, 9).ptr;
  }
  out.append(buffer, end);
  out.push_back(after);
}

void put3(std::string& out, const Eigen::Vector3d& v, char after = ',', int decimals = 6) {
  put(out, v.x(), ',', decimals);
  put(out, v.y(), ',', decimals);
  put(out, v.z(), after, decimals);
}

nlohmann::json array3(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

/// Distance along the trajectory and the peak speed between two samples.
struct Travel {
  double distance_m = 0, peak_speed_mps = 0;
};

Travel travel(const Trajectory& t, std::size_t from, std::size_t to) {
  Travel out;
  for (std::size_t k = from; k <= to && k < t.size(); ++k) {
    if (k > from) out.distance_m += (t.states[k].p_global_m - t.states[k - 1].p_global_m).norm();
    out.peak_speed_mps = std::max(out.peak_speed_mps, t.states[k].v_global_mps.norm());
  }
  return out;
}

nlohmann::json solutionJson(const ProcessResult& r, const Trajectory& t) {
  nlohmann::json j;
  const Travel moved = travel(t, r.motion_start_sample, r.final_sample);
  j["final_position_m"] = array3(t.states[r.final_sample].p_global_m);
  if (r.exit_sample) j["exit_position_m"] = array3(t.states[*r.exit_sample].p_global_m);
  j["distance_travelled_m"] = moved.distance_m;
  j["peak_speed_mps"] = moved.peak_speed_mps;
  const std::size_t path_end = r.exit_sample.value_or(r.final_sample);
  const double duration = t.time_s[path_end] - t.time_s[r.motion_start_sample];
  if (duration > 0) j["mean_speed_mps"] = travel(t, r.motion_start_sample, path_end).distance_m / duration;
  return j;
}

}  // namespace

Trajectory trajectoryBetween(const Trajectory& t, double t0_s, double t1_s) {
  const auto first =
      static_cast<std::size_t>(std::lower_bound(t.time_s.begin(), t.time_s.end(), t0_s) - t.time_s.begin());
  const auto last =
      static_cast<std::size_t>(std::upper_bound(t.time_s.begin(), t.time_s.end(), t1_s) - t.time_s.begin());
  const auto slice = [&](const auto& v) {
    using V = std::decay_t<decltype(v)>;
    return v.empty() ? V{}
                     : V(v.begin() + static_cast<std::ptrdiff_t>(first), v.begin() + static_cast<std::ptrdiff_t>(last));
  };
  return {slice(t.time_s),
          slice(t.states),
          slice(t.accel_global_mps2),
          slice(t.sigma_position_m),
          slice(t.sigma_velocity_mps),
          slice(t.sigma_attitude_rad)};
}

std::string trajectoryCsv(const Trajectory& t) {
  std::string out =
      "time_s,px_m,py_m,pz_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,qw,qx,qy,qz,sigma_px_m,sigma_py_m,sigma_pz_"
      "m,sigma_vx_mps,sigma_vy_mps,sigma_vz_mps,sigma_tilt_x_rad,sigma_tilt_y_rad,sigma_heading_rad\n";
  out.reserve(out.size() + t.size() * 240);
  const bool with_sigma = !t.sigma_position_m.empty();
  const bool with_velocity_sigma = !t.sigma_velocity_mps.empty();
  const bool with_attitude_sigma = !t.sigma_attitude_rad.empty();
  const Eigen::Vector3d unknown = Eigen::Vector3d::Constant(NAN);
  for (std::size_t k = 0; k < t.size(); ++k) {
    const NavState& s = t.states[k];
    put(out, t.time_s[k]);
    put3(out, s.p_global_m);
    put3(out, s.v_global_mps);
    put3(out, t.accel_global_mps2[k]);
    const Eigen::Vector4d q = toWxyz(s.q_global_imu);
    for (int i = 0; i < 4; ++i) put(out, q[i], ',', 9);
    put3(out, with_sigma ? t.sigma_position_m[k] : unknown);
    put3(out, with_velocity_sigma ? t.sigma_velocity_mps[k] : unknown);
    put3(out, with_attitude_sigma ? t.sigma_attitude_rad[k] : unknown, '\n');
  }
  return out;
}

std::string deviceFusionCsv(const DeviceFusion& fusion) {
  std::string out =
      "time_s,px_m,py_m,pz_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,qw,qx,qy,qz,tilt_difference_rad,"
      "heading_difference_rad\n";
  const Trajectory& t = fusion.trajectory;
  const Eigen::Vector3d unknown = Eigen::Vector3d::Constant(NAN);
  for (std::size_t k = 0; k < fusion.time_s.size(); ++k) {
    const bool moved = k < t.size();
    put(out, fusion.time_s[k]);
    put3(out, moved ? t.states[k].p_global_m : unknown);
    put3(out, moved ? t.states[k].v_global_mps : unknown);
    put3(out, moved ? t.accel_global_mps2[k] : unknown);
    const Eigen::Vector4d q = moved ? toWxyz(t.states[k].q_global_imu) : Eigen::Vector4d::Constant(NAN);
    for (int i = 0; i < 4; ++i) put(out, q[i], ',', 9);
    put(out, fusion.tilt_difference_rad[k], ',', 9);
    put(out, fusion.heading_difference_rad[k], '\n', 9);
  }
  return out;
}

std::string phasesCsv(const std::vector<Phase>& phases) {
  std::string out =
      "kind,start_s,end_s,manual,accel_mean_mps2,accel_std_mps2,accel_peak_mps2,gyro_mean_radps,gyro_peak_radps\n";
  for (const Phase& p : phases) {
    out += std::string(phaseKindName(p.kind)) + ",";
    put(out, p.start_s);
    put(out, p.end_s);
    out += p.manual ? "1," : "0,";
    put(out, p.accel_mean_mps2);
    put(out, p.accel_std_mps2);
    put(out, p.accel_peak_mps2);
    put(out, p.gyro_mean_radps);
    put(out, p.gyro_peak_radps, '\n');
  }
  return out;
}

std::string landmarksCsv(const std::vector<LandmarkFix>& fixes) {
  std::string out =
      "time_s,distance_m,residual_m,status,reason,innovation_m,sigma_m,timing_sigma_s,peak_excess_uT,samples\n";
  for (const LandmarkFix& f : fixes) {
    put(out, f.peak.time_s);
    put(out, f.distance_m.value_or(NAN));
    put(out, f.distance_m ? f.residual_m : NAN);
    out += f.used ? "used," : "rejected,";
    out += "\"" + f.reason + "\",";
    put(out, f.distance_m ? f.innovation_m : NAN);
    put(out, f.sigma_m > 0 ? f.sigma_m : NAN);
    put(out, f.timing_sigma_s > 0 ? f.timing_sigma_s : NAN);
    put(out, f.peak.excess_T * 1e6);
    out += std::to_string(f.peak.samples) + "\n";
  }
  return out;
}

std::string kineticsCsv(const Trajectory& t, double mass, double gravity, const std::optional<PathSpec>& path) {
  std::string out =
      "time_s,speed_mps,fx_N,fy_N,fz_N,force_N,fx_with_gravity_N,fy_with_gravity_N,fz_with_gravity_N,"
      "force_with_gravity_N,along_path_m,speed_along_mps,accel_along_mps2,accel_across_mps2,"
      "contact_along_N,contact_across_N\n";
  out.reserve(out.size() + t.size() * 200);
  const Eigen::Vector3d g = gravity_global_mps2(gravity);
  for (std::size_t k = 0; k < t.size(); ++k) {
    const Eigen::Vector3d& a = t.accel_global_mps2[k];
    const Eigen::Vector3d net = mass * a, contact = mass * (a - g);
    put(out, t.time_s[k]);
    put(out, t.states[k].v_global_mps.norm());
    put3(out, net);
    put(out, net.norm());
    put3(out, contact);
    put(out, contact.norm());
    // Resolved along the path's direction d and across it (the rest's magnitude).
    const Eigen::Vector3d d = path ? path->direction_global : Eigen::Vector3d::Constant(NAN);
    const auto across = [&](const Eigen::Vector3d& v) { return (v - d.dot(v) * d).norm(); };
    put(out, d.dot(t.states[k].p_global_m));
    put(out, d.dot(t.states[k].v_global_mps));
    put(out, d.dot(a));
    put(out, across(a));
    put(out, d.dot(contact));
    put(out, across(contact), '\n');
  }
  return out;
}

std::string collisionsCsv(const std::vector<Collision>& collisions, double mass) {
  std::string out = "time_s,start_s,end_s,duration_s,peak_mps2,peak_g,peak_force_N,clipped,along_path_m,phase\n";
  for (const Collision& c : collisions) {
    put(out, c.time_s);
    put(out, c.start_s);
    put(out, c.end_s);
    put(out, c.end_s - c.start_s);
    put(out, c.peak_mps2);
    put(out, c.peak_mps2 / kStandardGravity_mps2, ',', 3);
    put(out, mass * c.peak_mps2);
    out += c.clipped ? "1," : "0,";
    put(out, c.along_path_m.value_or(NAN));
    out += c.phase ? std::string(phaseKindName(*c.phase)) : std::string();
    out += '\n';
  }
  return out;
}

nlohmann::json summaryJson(const ProcessResult& r, const TrialFile& file) {
  nlohmann::json j{{"format", "imutrace-summary"}, {"version", 1}};
  j["trial"] = file.location.string();
  nlohmann::json phases = nlohmann::json::array();
  for (const Phase& p : r.phases) {
    phases.push_back({{"kind", std::string(phaseKindName(p.kind))},
                      {"start_s", p.start_s},
                      {"end_s", p.end_s},
                      {"manual", p.manual}});
  }
  j["phases"] = phases;
  j["gravity_mps2"] = r.gravity_mps2;
  if (r.heading_correction_rad) j["heading_correction_deg"] = *r.heading_correction_rad / kDegree_rad;
  if (r.exit_time_s) j["exit_time_s"] = *r.exit_time_s;
  j["final_time_s"] = r.baseline.time_s[r.final_sample];
  j["baseline"] = solutionJson(r, r.baseline);
  if (r.device_fusion && r.device_fusion->trajectory.size() > 0) {
    j["device_fusion"] = solutionJson(r, r.device_fusion->trajectory);
    j["device_fusion"]["uncertainty"] = "none: the board gives none";
  }
  if (r.estimate) {
    nlohmann::json e = solutionJson(r, *r.estimate);
    e["final_position_m"] = array3(r.final_position_m->value);
    e["final_position_sigma_m"] = array3(r.final_position_m->sigma);
    if (r.exit_position_m) {
      e["exit_position_m"] = array3(r.exit_position_m->value);
      e["exit_position_sigma_m"] = array3(r.exit_position_m->sigma);
    }
    e["accel_bias_mps2"] = array3(r.accel_bias_mps2->value);
    e["accel_bias_sigma_mps2"] = array3(r.accel_bias_mps2->sigma);
    e["gyro_bias_radps"] = array3(r.gyro_bias_radps->value);
    e["gyro_bias_sigma_radps"] = array3(r.gyro_bias_radps->sigma);
    e["gyro_scale_error"] = array3(r.gyro_scale->value);
    e["gyro_scale_error_sigma"] = array3(r.gyro_scale->sigma);
    e["accel_scale_error"] = array3(r.accel_scale->value);
    e["accel_scale_error_sigma"] = array3(r.accel_scale->sigma);
    e["updates"] = r.updates;
    e["filter_runs"] = r.filter_runs;
    std::size_t used = 0;
    for (const LandmarkFix& f : r.landmarks) used += f.used ? 1 : 0;
    e["landmarks_used"] = used;
    e["landmarks_rejected"] = r.landmarks.size() - used;
    e["smoothed"] = r.settings.smoother;
    j["estimate"] = e;
  }
  if (file.reference_final_position_m) {
    const Eigen::Vector3d& ref = *file.reference_final_position_m;
    nlohmann::json reference{{"final_position_m", array3(ref)}};
    reference["baseline_error_m"] = array3(r.baseline.states[r.final_sample].p_global_m - ref);
    if (r.final_position_m) reference["estimate_error_m"] = array3(r.final_position_m->value - ref);
    j["reference"] = reference;
  }
  nlohmann::json collisions{{"count", r.collisions.size()},
                            {"threshold_g", r.settings.collision_threshold_g},
                            {"clipped", std::count_if(r.collisions.begin(), r.collisions.end(),
                                                      [](const Collision& c) { return c.clipped; })}};
  if (const Collision* strongest = strongestCollision(r.collisions)) {
    collisions["strongest"] = {{"time_s", strongest->time_s},
                               {"peak_g", strongest->peak_mps2 / kStandardGravity_mps2},
                               {"clipped", strongest->clipped}};
  }
  j["collisions"] = collisions;
  j["settings"] = toJson(r.settings);
  j["notes"] = r.notes;
  return j;
}

std::optional<Diagnostic> writeProcessOutputs(const ProcessResult& r, const TrialFile& file,
                                              const std::string& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) return Diagnostic{folder, 0, "cannot create the output folder: " + ec.message()};
  const auto write = [&](const char* name, const std::string& text) {
    return writeFileAtomically((fs::path(folder) / name).string(), text);
  };
  const Trajectory& best = r.estimate ? *r.estimate : r.baseline;
  if (r.estimate) {
    if (auto e = write("trajectory.csv", trajectoryCsv(*r.estimate))) return e;
  }
  if (auto e = write("baseline.csv", trajectoryCsv(r.baseline))) return e;
  if (r.device_fusion) {
    if (auto e = write("device_fusion.csv", deviceFusionCsv(*r.device_fusion))) return e;
  }
  if (auto e = write("phases.csv", phasesCsv(r.phases))) return e;
  if (auto e = write("landmarks.csv", landmarksCsv(r.landmarks))) return e;
  const double mass = file.imu_mass_kg.value_or(NAN);
  if (auto e = write("kinetics.csv", kineticsCsv(best, mass, r.gravity_mps2, file.path))) return e;
  if (auto e = write("collisions.csv", collisionsCsv(r.collisions, mass))) return e;
  return write("summary.json", summaryJson(r, file).dump(2) + "\n");
}

}  // namespace imutrace::nav
