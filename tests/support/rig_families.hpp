#pragma once
// The simulated rig families the benchmarks judge the estimator on: each rail as a round trip
// (A→B→A with a stop at B; the straight one also with magnets at any depth and moments any way),
// the pipe with 19 magnets and without, and the pipe with software stamps and lost packets; for
// σ coverage also an IMU turned twice in the hand, without a path (sunsided's recordings).

#include <vector>

#include "imutrace/sim/simulator.hpp"

namespace imutrace::test {

struct RigFamily {
  const char* label;
  const char* scenario;
  sim::Parameters overrides;
  const char* device = "";  ///< set as the trial file's "device" (device_models.hpp), when not the BMI160
};

inline std::vector<RigFamily> rigFamilies() {
  return {
      {"rail straight A-B-A", "rail-straight", {}},
      // Magnets as a lab might place them: 1-10 cm below the rail, their moments any way.
      {"rail straight A-B-A, magnets 1-10 cm, any way",
       "rail-straight",
       {{"magnet_depth_m", 0.01}, {"magnet_depth_max_m", 0.10}, {"magnet_tilt_max_deg", 180}}},
      {"rail roll A-B-A", "rail-roll", {}},
      {"rail spin A-B-A", "rail-spin", {}},
      {"pipe, 19 magnets", "pipe", {{"magnet_count", 19}}},
      {"pipe, no magnets", "pipe", {}},
      // Software stamps (symmetric noise σ 2 ms, one sample a packet) and 2 % of the packets lost.
      {"pipe, 19 magnets, lossy, symmetric stamps",
       "pipe",
       {{"magnet_count", 19},
        {"packet_samples", 1},
        {"latency_min_ms", 0},
        {"latency_max_ms", 0},
        {"timestamp_noise_ms", 2},
        {"lost_fraction", 0.02}}},
  };
}

/// The rigs, and turns in the hand in place without a path: a MetaWear's BMI160, and a device
/// with an MPU6050's datasheet figures (logged by a host that polls its buffer), each turned
/// about a horizontal axis and about the vertical.
inline std::vector<RigFamily> coverageFamilies() {
  std::vector<RigFamily> families = rigFamilies();
  const sim::Parameters about_z{{"turn_axis_x", 0}, {"turn_axis_z", 1}};
  // The datasheet's tolerances drawn as 2σ (sensitivity ±3 %, cross-axis ±2 %, zero-g ±80 mg),
  // where the estimator's device model takes each as one σ: these families cannot show that model
  // too confident (sunsided's gyroscope is 1.4-2.1 % off in scale, within its 3 %).
  const sim::Parameters mpu6050{{"gyro_scale_sigma", 0.015},        {"gyro_misalignment_sigma", 0.01},
                                {"gyro_noise_dps_per_rthz", 0.005}, {"accel_scale_sigma", 0.015},
                                {"accel_misalignment_sigma", 0.01}, {"accel_bias_sigma_mg", 40},
                                {"accel_noise_ug_per_rthz", 400},   {"host_read_ms", 55}};
  sim::Parameters mpu6050_about_z = mpu6050;
  mpu6050_about_z.insert(about_z.begin(), about_z.end());
  families.push_back({"hand turns about x, no path", "hand-turns", {}});
  families.push_back({"hand turns about z, no path", "hand-turns", about_z});
  families.push_back({"hand turns about x, no path, MPU6050", "hand-turns", mpu6050, "mpu6050"});
  families.push_back({"hand turns about z, no path, MPU6050", "hand-turns", mpu6050_about_z, "mpu6050"});
  return families;
}

}  // namespace imutrace::test
