#pragma once
/// \file simulator.hpp
/// An IMU simulator of the thesis rigs: a scenario's true motion seen through a MetaWear C
/// (BMI160 accelerometer and gyroscope, BMM150 magnetometer) as MetaBase would log it.
///
/// Per sensor, the thesis's model raw = M · (true + bias) + noise, with: the true value averaged
/// over each sample interval (centred on the sample's time), a bias drawn at start that then
/// walks, a scale/misalignment matrix M drawn near identity, white noise from the noise density,
/// quantisation to the sensor's resolution and saturation at its range. Specific force uses the
/// local gravity (a parameter, not 9.81); the magnetometer sees the Earth's field plus dipole
/// magnets along the path. Accelerometer and gyroscope share one clock, the magnetometer has its
/// own; epochs are stamped as MetaBase does (epoch_stamping.hpp). The Earth's rotation is left
/// out (7e-5 rad/s, far below the gyroscope's noise over a trial).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/sensor.hpp"
#include "imutrace/sim/motion.hpp"

namespace imutrace::sim {

/// The errors drawn for one sensor (SI units), as written to truth.json.
struct DrawnErrors {
  Eigen::Vector3d initial_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d final_bias = Eigen::Vector3d::Zero();
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();
  double drift_ppm = 0;  ///< of the sensor's clock
};

struct SimulatedStream {
  SensorKind kind = SensorKind::Accelerometer;
  double nominal_rate_hz = 0;
  std::vector<double> epochs_s;                   ///< as MetaBase stamps them
  std::vector<double> true_time_s;                ///< simulation time of each kept sample
  std::vector<Eigen::Vector3d> values;            ///< SI, after quantisation and saturation
  std::vector<Eigen::Vector4d> orientation_wxyz;  ///< for the fusion's quaternion instead of values
  DrawnErrors errors;
};

/// The truth at one accelerometer sample.
struct TruthSample {
  double time_s = 0;  ///< trial time: seconds since the epoch of the first accelerometer row
  MotionState state;
};

struct Simulation {
  std::string scenario;
  unsigned seed = 0;
  Parameters parameters;                 ///< every parameter used, defaults filled in
  std::vector<SimulatedStream> streams;  ///< accelerometer, gyroscope, magnetometer (or the fusion's streams)
  std::vector<TruthSample> truth;
  std::vector<MotionEvent> events;  ///< in trial time
  std::vector<double> magnet_distances_m;
  double sim_time_of_trial_origin_s = 0;  ///< simulation time at trial time 0

  /// The stream of a sensor (throws for one the simulation has not).
  [[nodiscard]] const SimulatedStream& stream(SensorKind kind) const;
};

/// Every parameter a scenario takes (motion, environment and sensors) with its default.
[[nodiscard]] Expected<Parameters> simulationParameters(const std::string& scenario);

/// Runs a scenario. Same scenario, seed and overrides give the same result.
[[nodiscard]] Expected<Simulation> simulate(const std::string& scenario, unsigned seed,
                                            const Parameters& overrides = {});

}  // namespace imutrace::sim
