#pragma once
/// \file process_outputs.hpp
/// The files of `imutrace-cli process` (columns fixed, documented in the README; more may follow):
/// trajectory.csv, baseline.csv, device_fusion.csv (for a fusion recording), phases.csv,
/// landmarks.csv, kinetics.csv, collisions.csv and summary.json.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "imutrace/diagnostic.hpp"
#include "imutrace/nav/process.hpp"

namespace imutrace::nav {

/// time_s,px_m,py_m,pz_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,qw,qx,qy,qz,sigma_px_m,sigma_py_m,sigma_pz_m,
/// sigma_vx_mps,sigma_vy_mps,sigma_vz_mps (σ empty for a trajectory without uncertainty).
[[nodiscard]] std::string trajectoryCsv(const Trajectory& trajectory);
/// The samples of `trajectory` within [t0_s, t1_s] (a visible range, exported).
[[nodiscard]] Trajectory trajectoryBetween(const Trajectory& trajectory, double t0_s, double t1_s);
/// time_s, the device fusion's px..qz (empty without its trajectory), tilt_difference_rad,
/// heading_difference_rad: the board's own solution against the estimate.
[[nodiscard]] std::string deviceFusionCsv(const DeviceFusion& fusion);
[[nodiscard]] std::string phasesCsv(const std::vector<Phase>& phases);
[[nodiscard]] std::string landmarksCsv(const std::vector<LandmarkFix>& fixes);
/// time_s,speed_mps,fx_N,fy_N,fz_N,force_N,fx_with_gravity_N,fy_with_gravity_N,fz_with_gravity_N,force_with_gravity_N:
/// m·a (the net force) and m·(a − g) (the force of the pipe, the air and the particles on the IMU);
/// then along_path_m,speed_along_mps,accel_along_mps2,accel_across_mps2,contact_along_N,contact_across_N:
/// resolved along the path and across it (empty without a path).
[[nodiscard]] std::string kineticsCsv(const Trajectory& trajectory, double imu_mass_kg, double gravity_mps2,
                                      const std::optional<PathSpec>& path);
/// time_s,start_s,end_s,duration_s,peak_mps2,peak_g,peak_force_N,clipped,along_path_m,phase: a row a
/// collision (kinetics.hpp); the force with the trial's imu_mass_kg.
[[nodiscard]] std::string collisionsCsv(const std::vector<Collision>& collisions, double imu_mass_kg);
[[nodiscard]] nlohmann::json summaryJson(const ProcessResult& result, const TrialFile& file);

/// Writes every file into `folder` (created), each atomically.
[[nodiscard]] std::optional<Diagnostic> writeProcessOutputs(const ProcessResult& result, const TrialFile& file,
                                                            const std::string& folder);

}  // namespace imutrace::nav
