#pragma once
/// \file motion.hpp
/// Ground-truth motion for the simulator: where the IMU is and how it is turned at any time.
/// Scenarios give position and attitude in closed form from smooth (minimum-jerk) profiles;
/// velocity, acceleration and body rate follow by central differences of those exact
/// functions, which for C² motions is accurate to ~1e-8 of the signal.

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "imutrace/conventions.hpp"
#include "imutrace/diagnostic.hpp"

namespace imutrace::sim {

/// The true state at one instant (global frame, Z up; conventions.hpp).
struct MotionState {
  Eigen::Vector3d p_global_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_global_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_global_mps2 = Eigen::Vector3d::Zero();  ///< kinematic, without gravity
  Quaternion q_global_imu = Quaternion::Identity();
  Eigen::Vector3d omega_imu_radps = Eigen::Vector3d::Zero();  ///< body rate, IMU frame
};

/// A named instant of the motion (motion start, arrival at B, pipe exit, landing...).
struct MotionEvent {
  std::string name;
  double time_s = 0;  ///< simulation time
};

class Motion {
 public:
  virtual ~Motion() = default;
  /// Position and attitude at simulation time t (seconds from the start of the recording).
  virtual void pose(double t, Eigen::Vector3d& p_global_m, Quaternion& q_global_imu) const = 0;
  [[nodiscard]] virtual double duration_s() const = 0;
  [[nodiscard]] virtual std::vector<MotionEvent> events() const = 0;

  /// The full state, derivatives by central differences of pose().
  [[nodiscard]] MotionState state(double t) const;
};

/// Scenario parameters: names with numeric values (see scenarioParameters for each default).
using Parameters = std::map<std::string, double>;

/// Names of the scenarios: "rail-straight", "rail-roll", "rail-spin", "pipe", "hand-turns", "calibration",
/// "static".
[[nodiscard]] std::vector<std::string> scenarioNames();
/// The parameters of a scenario with their defaults (and the units in their names).
[[nodiscard]] Expected<Parameters> scenarioParameters(const std::string& scenario);
/// The motion of a scenario; `overrides` must name known parameters.
[[nodiscard]] Expected<std::shared_ptr<const Motion>> makeMotion(const std::string& scenario,
                                                                 const Parameters& overrides);

}  // namespace imutrace::sim
