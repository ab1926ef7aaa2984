#include "imutrace/sim/simulator.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "imutrace/sim/epoch_stamping.hpp"

namespace imutrace::sim {
namespace {

constexpr double kMu0Over4Pi = 1e-7;            // T·m/A
constexpr double kStartEpoch_s = 1767225600.0;  // 2026-01-01T00:00:00Z: simulation time 0

const Parameters& environmentDefaults() {
  static const Parameters p{
      {"perfect", 0},      // 1: no sensor errors, exact time stamps
      {"fusion", 0},       // 1: the board's sensor fusion runs (IMUPlus): its corrected acceleration and angular
                           // velocity, quaternion and linear acceleration instead of the raw sensors
      {"sensor_seed", 0},  // > 0: the sensors' fixed errors (biases, matrices) come from it, so
                           // one simulated device can be calibrated in one run and used in another
      {"gravity_mps2", 9.8017},
      {"field_x_uT", 20.5},
      {"field_y_uT", 0.0},
      {"field_z_uT", -46.5},
      {"magnet_count", 0},
      {"magnet_first_m", 0.08},
      {"magnet_spacing_m", 0.16},
      {"magnet_depth_m", 0.03},
      {"magnet_depth_max_m", 0},  // > magnet_depth_m: each magnet's depth drawn uniformly between the two
      {"magnet_moment_Am2", 0.02},
      {"magnet_tilt_max_deg", 0},  // each moment tilted from up by up to this, any way (180: any direction)
      {"imu_rate_hz", 100},
      {"mag_rate_hz", 25},
      {"imu_drift_ppm", 150},
      {"mag_drift_ppm", -250},
      {"packet_samples", 4},  // samples per Bluetooth packet, stamped together on arrival
      {"latency_min_ms", 2},  // arrival after the packet's last sample (0 and 0: stamped on the clock)
      {"latency_max_ms", 18},
      {"timestamp_noise_ms", 0},  // Gaussian noise on every stamp (symmetric, as software stamps have)
      {"lost_fraction", 0},       // share of the samples lost, in runs of whole packets
      {"lost_run_max_packets", 1},
      {"host_read_ms", 0},  // > 0: no packets; a host polls the buffer about this often, stamping each sample as it
                            // reads it (a logger on an MPU6050), host_read_sample_ms after the previous
      {"host_read_sample_ms", 2.2},
      {"accel_noise_ug_per_rthz", 180},
      {"accel_bias_sigma_mg", 30},
      {"accel_bias_walk_ug_per_rts", 30},
      {"accel_turn_on_bias_mg", 1.5},  // σ of the bias's change at each power-up (what a calibration cannot keep)
      {"accel_scale_sigma", 0.005},
      {"accel_misalignment_sigma", 0.003},
      {"accel_range_g", 4},
      {"accel_lsb_per_g", 8192},
      {"gyro_noise_dps_per_rthz", 0.008},
      {"gyro_bias_sigma_dps", 1.0},
      {"gyro_bias_walk_dps_per_rts", 0.002},
      {"gyro_turn_on_bias_dps", 0.05},
      {"gyro_scale_sigma", 0.003},
      {"gyro_misalignment_sigma", 0.002},
      {"gyro_range_dps", 1000},
      {"gyro_lsb_per_dps", 32.8},
      {"mag_noise_uT_per_rthz", 0.12},
      {"mag_hard_iron_sigma_uT", 40},
      {"mag_bias_walk_uT_per_rts", 0},
      {"mag_soft_scale_sigma", 0.05},
      {"mag_soft_misalignment_sigma", 0.03},
      {"mag_range_uT", 1300},
      {"mag_lsb_uT", 0.3},
  };
  return p;
}

/// One sensor's error model in SI units.
struct ErrorModel {
  double noise_density = 0;  ///< per √Hz
  double bias_sigma = 0;
  double bias_walk = 0;           ///< per √s
  double turn_on_bias_sigma = 0;  ///< of the bias's change from one recording (power-up) to the next
  double scale_sigma = 0, misalignment_sigma = 0;
  double range = 0, lsb = 0;
};

/// The errors the board's own calibration leaves in its corrected streams: a twentieth of the
/// raw biases, a tenth of the scale and misalignment.
ErrorModel corrected(ErrorModel m) {
  m.bias_sigma *= 0.05;
  m.turn_on_bias_sigma *= 0.05;
  m.scale_sigma *= 0.1;
  m.misalignment_sigma *= 0.1;
  return m;
}

ErrorModel errorModel(const Parameters& p, SensorKind kind) {
  const double g = kStandardGravity_mps2;
  if (kind == SensorKind::CorrectedAcceleration) return corrected(errorModel(p, SensorKind::Accelerometer));
  if (kind == SensorKind::CorrectedAngularVelocity) return corrected(errorModel(p, SensorKind::Gyroscope));
  switch (kind) {
    case SensorKind::Accelerometer:
      return {p.at("accel_noise_ug_per_rthz") * 1e-6 * g,
              p.at("accel_bias_sigma_mg") * 1e-3 * g,
              p.at("accel_bias_walk_ug_per_rts") * 1e-6 * g,
              p.at("accel_turn_on_bias_mg") * 1e-3 * g,
              p.at("accel_scale_sigma"),
              p.at("accel_misalignment_sigma"),
              p.at("accel_range_g") * g,
              g / p.at("accel_lsb_per_g")};
    case SensorKind::Gyroscope:
      return {p.at("gyro_noise_dps_per_rthz") * kDegree_rad,
              p.at("gyro_bias_sigma_dps") * kDegree_rad,
              p.at("gyro_bias_walk_dps_per_rts") * kDegree_rad,
              p.at("gyro_turn_on_bias_dps") * kDegree_rad,
              p.at("gyro_scale_sigma"),
              p.at("gyro_misalignment_sigma"),
              p.at("gyro_range_dps") * kDegree_rad,
              kDegree_rad / p.at("gyro_lsb_per_dps")};
    default:
      return {p.at("mag_noise_uT_per_rthz") * 1e-6,
              p.at("mag_hard_iron_sigma_uT") * 1e-6,
              p.at("mag_bias_walk_uT_per_rts") * 1e-6,
              0.0,
              p.at("mag_soft_scale_sigma"),
              p.at("mag_soft_misalignment_sigma"),
              p.at("mag_range_uT") * 1e-6,
              p.at("mag_lsb_uT") * 1e-6};
  }
}

Eigen::Vector3d normal3(std::mt19937_64& rng, double sigma) {
  std::normal_distribution<double> n(0.0, 1.0);
  const double x = n(rng), y = n(rng), z = n(rng);
  return sigma * Eigen::Vector3d(x, y, z);
}

/// The magnetic field at p: the Earth's plus the dipoles of the path's magnets.
struct Field {
  struct Magnet {
    Eigen::Vector3d position_m;
    Eigen::Vector3d moment_Am2;
  };
  Eigen::Vector3d earth_T;
  std::vector<Magnet> magnets;

  [[nodiscard]] Eigen::Vector3d at(const Eigen::Vector3d& p) const {
    Eigen::Vector3d b = earth_T;
    for (const auto& [magnet, m] : magnets) {
      const Eigen::Vector3d r = p - magnet;
      const double d = r.norm();
      const Eigen::Vector3d u = r / d;
      b += kMu0Over4Pi * (3 * u * u.dot(m) - m) / (d * d * d);
    }
    return b;
  }
};

/// The value a sensor would average over [t - T/2, t + T/2] (4-point Gauss–Legendre).
template <typename F>
Eigen::Vector3d intervalMean(double t, double period, F&& truth) {
  static constexpr double nodes[] = {-0.8611363115940526, -0.3399810435848563, 0.3399810435848563, 0.8611363115940526};
  static constexpr double weights[] = {0.3478548451374538, 0.6521451548625461, 0.6521451548625461, 0.3478548451374538};
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) sum += weights[i] * truth(t + 0.5 * period * nodes[i]);
  return 0.5 * sum;
}

struct StreamPlan {
  SensorKind kind;
  double rate_hz, drift_ppm, first_sample_s;
  std::size_t burst;  ///< samples per Bluetooth packet
};

/// What every stream of one simulation sees.
struct Environment {
  const Motion& motion;
  const Field& field;
  Eigen::Vector3d gravity_global;
  const Parameters& parameters;
  bool perfect;
};

/// One sensor's stream: drawn errors, stamped epochs, and the values it reports.
SimulatedStream simulateStream(const StreamPlan& plan, const Environment& env, std::mt19937_64& rng) {
  const Parameters& p = env.parameters;
  const bool perfect = env.perfect;
  const Motion& m = env.motion;
  const ErrorModel model = errorModel(p, plan.kind);
  SimulatedStream stream;
  stream.kind = plan.kind;
  stream.nominal_rate_hz = plan.rate_hz;
  DrawnErrors& errors = stream.errors;
  errors.drift_ppm = plan.drift_ppm;
  if (!perfect) {
    const auto sensor_seed = static_cast<unsigned>(p.at("sensor_seed"));
    std::mt19937_64 device_rng(sensor_seed * 3u + static_cast<unsigned>(plan.kind));
    std::mt19937_64& draw = sensor_seed > 0 ? device_rng : rng;
    errors.initial_bias = normal3(draw, model.bias_sigma);
    const Eigen::Vector3d scale = normal3(draw, model.scale_sigma);
    const Eigen::Vector3d skew_a = normal3(draw, model.misalignment_sigma),
                          skew_b = normal3(draw, model.misalignment_sigma);
    errors.matrix << 1 + scale.x(), skew_a.x(), skew_a.y(), skew_a.z(), 1 + scale.y(), skew_b.x(), skew_b.y(),
        skew_b.z(), 1 + scale.z();
  }
  StampingSpec stamping;
  stamping.rate_hz = plan.rate_hz;
  stamping.drift_ppm = plan.drift_ppm;
  stamping.start_epoch_s = kStartEpoch_s + plan.first_sample_s;
  stamping.round_to_ms = !perfect;
  stamping.burst = plan.burst;
  stamping.latency_min_s = perfect ? 0 : p.at("latency_min_ms") * 1e-3;
  stamping.latency_max_s = perfect ? 0 : p.at("latency_max_ms") * 1e-3;
  stamping.jitter_s = perfect ? 0 : p.at("timestamp_noise_ms") * 1e-3;
  stamping.loss_fraction = perfect ? 0 : p.at("lost_fraction");
  stamping.loss_run_max = static_cast<std::size_t>(std::max(1.0, p.at("lost_run_max_packets")));
  stamping.host_read_interval_s = perfect ? 0 : p.at("host_read_ms") * 1e-3;
  stamping.host_read_sample_s = std::max(0.0, p.at("host_read_sample_ms")) * 1e-3;
  stamping.seed = static_cast<unsigned>(rng());
  if (!perfect) {
    // This recording's power-up: its own generator, so that the streams' draws stay as they were.
    std::mt19937_64 power_up(stamping.seed ^ 0x9e3779b97f4a7c15ull);
    errors.initial_bias += normal3(power_up, model.turn_on_bias_sigma);
  }
  const double period = (1.0 / plan.rate_hz) * (1.0 + plan.drift_ppm * 1e-6);
  stamping.samples = static_cast<std::size_t>(std::floor((m.duration_s() - plan.first_sample_s) / period)) + 1;
  const StampedEpochs stamps = stampEpochs(stamping);
  stream.epochs_s = stamps.epochs_s;

  std::normal_distribution<double> unit(0.0, 1.0);
  const double noise_sigma = perfect ? 0 : model.noise_density * std::sqrt(plan.rate_hz);
  const double walk_step = perfect ? 0 : model.bias_walk * std::sqrt(period);
  Eigen::Vector3d bias = errors.initial_bias;
  std::int64_t previous_index = -1;
  for (const std::int64_t index : stamps.clock_index) {
    const double t = plan.first_sample_s + static_cast<double>(index) * period;
    for (std::int64_t step = previous_index; step < index; ++step) {
      if (walk_step > 0) bias += walk_step * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    }
    previous_index = index;
    const auto truth = [&](double tau) -> Eigen::Vector3d {
      const MotionState s = m.state(tau);
      const Quaternion q_imu_global = s.q_global_imu.conjugate();
      switch (plan.kind) {
        case SensorKind::Accelerometer:
        case SensorKind::CorrectedAcceleration:
          return q_imu_global * (s.a_global_mps2 - env.gravity_global);
        case SensorKind::Gyroscope:
        case SensorKind::CorrectedAngularVelocity:
          return s.omega_imu_radps;
        default:
          return q_imu_global * env.field.at(s.p_global_m);
      }
    };
    Eigen::Vector3d value = errors.matrix * (intervalMean(t, period, truth) + bias);
    if (!perfect) {
      value += noise_sigma * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      for (int a = 0; a < 3; ++a) {
        value[a] = std::clamp(std::round(value[a] / model.lsb) * model.lsb, -model.range, model.range);
      }
    }
    stream.true_time_s.push_back(t);
    stream.values.push_back(value);
  }
  errors.final_bias = bias;
  return stream;
}

/// The board's sensor fusion (IMUPlus), emulated as a complementary filter on its corrected
/// streams: the rate integrated, the tilt pulled towards the specific force while its magnitude
/// is within a tenth of gravity (so it drifts in a push or a tumble, as the board's does), the
/// heading its own (a random turn of its reference frame about Z). Outputs at the corrected
/// acceleration's samples: the quaternion q_board_imu and the linear acceleration (specific
/// force less the gravity the fusion believes in), both as the board streams them.
void emulateFusion(Simulation& sim, const Environment& env, std::mt19937_64& rng) {
  const SimulatedStream& accel = sim.stream(SensorKind::CorrectedAcceleration);
  const SimulatedStream& gyro = sim.stream(SensorKind::CorrectedAngularVelocity);
  const double g = -env.gravity_global.z();
  const Quaternion q_board_global(
      Eigen::AngleAxisd(std::uniform_real_distribution<double>(-kPi, kPi)(rng), Eigen::Vector3d::UnitZ()));
  SimulatedStream quaternion = accel, linear = accel;
  quaternion.kind = SensorKind::OrientationQuaternion;
  linear.kind = SensorKind::LinearAcceleration;
  quaternion.values.clear();
  linear.values.clear();
  constexpr double kGain = 0.02;  // of the tilt error removed a sample
  Quaternion q = q_board_global * env.motion.state(accel.true_time_s.front()).q_global_imu;
  for (std::size_t k = 0; k < accel.values.size(); ++k) {
    const double t = accel.true_time_s[k];
    if (k > 0) {
      const double dt = t - accel.true_time_s[k - 1];
      const Eigen::Vector3d omega = env.motion.state(t - 0.5 * dt).omega_imu_radps + gyro.errors.initial_bias;
      q = (q * Quaternion(Eigen::AngleAxisd(omega.norm() * dt,
                                            omega.norm() > 0 ? omega.normalized() : Eigen::Vector3d::UnitZ())))
              .normalized();
    }
    const Eigen::Vector3d f = accel.values[k];
    if (std::abs(f.norm() - g) < 0.1 * g) {
      // Up in the IMU frame as the fusion believes it, turned towards the one the specific force
      // shows: the IMU frame turns the other way (q ⊗ R moves up by R⁻¹).
      const Eigen::Vector3d up = q.conjugate() * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d error = up.cross(f.normalized());
      q = (q * Quaternion(Eigen::AngleAxisd(-kGain * std::asin(std::min(1.0, error.norm())),
                                            error.norm() > 0 ? error.normalized() : Eigen::Vector3d::UnitZ())))
              .normalized();
    }
    quaternion.orientation_wxyz.push_back(toWxyz(q));
    linear.values.push_back(f - q.conjugate() * Eigen::Vector3d(0, 0, g));
  }
  sim.streams.push_back(std::move(quaternion));
  sim.streams.push_back(std::move(linear));
}

}  // namespace

const SimulatedStream& Simulation::stream(SensorKind kind) const {
  const auto it = std::find_if(streams.begin(), streams.end(), [&](const auto& s) { return s.kind == kind; });
  if (it == streams.end()) throw std::out_of_range("simulation without a " + std::string(sensorKindName(kind)));
  return *it;
}

Expected<Parameters> simulationParameters(const std::string& scenario) {
  auto p = scenarioParameters(scenario);
  if (!p) return p.error();
  for (const auto& [name, value] : environmentDefaults()) p->emplace(name, value);
  if (scenario.starts_with("rail")) (*p)["magnet_count"] = 8;  // every 0.16 m below the rail (thesis ch. 7)
  return p;
}

Expected<Simulation> simulate(const std::string& scenario, unsigned seed, const Parameters& overrides) {
  auto all = simulationParameters(scenario);
  if (!all) return all.error();
  const auto motion_defaults = scenarioParameters(scenario);
  Parameters motion_parameters;
  for (const auto& [name, value] : overrides) {
    if (!all->contains(name)) return Diagnostic{"", 0, "scenario '" + scenario + "' has no parameter '" + name + "'"};
    (*all)[name] = value;
    if (motion_defaults->contains(name)) motion_parameters[name] = value;
  }
  auto motion = makeMotion(scenario, motion_parameters);
  if (!motion) return motion.error();
  const Parameters& p = *all;
  const bool perfect = p.at("perfect") != 0;

  Simulation sim;
  sim.scenario = scenario;
  sim.seed = seed;
  sim.parameters = p;
  Field field{1e-6 * Eigen::Vector3d(p.at("field_x_uT"), p.at("field_y_uT"), p.at("field_z_uT")), {}};
  const Eigen::Vector3d direction =
      p.contains("direction_x")
          ? Eigen::Vector3d(p.at("direction_x"), p.at("direction_y"), p.at("direction_z")).normalized()
          : Eigen::Vector3d::UnitX();
  // The magnets' depths and tilts from a stream of their own, so that a rig without them draws
  // everything else as before.
  std::mt19937_64 magnet_rng(seed ^ 0x6d61676e657473ULL);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double depth_min = p.at("magnet_depth_m"), depth_max = std::max(depth_min, p.at("magnet_depth_max_m"));
  const double tilt_cos_min = std::cos(std::clamp(p.at("magnet_tilt_max_deg"), 0.0, 180.0) * kDegree_rad);
  for (int i = 0; i < static_cast<int>(p.at("magnet_count")); ++i) {
    const double d = p.at("magnet_first_m") + i * p.at("magnet_spacing_m");
    sim.magnet_distances_m.push_back(d);
    const double depth = depth_max > depth_min ? depth_min + (depth_max - depth_min) * unit(magnet_rng) : depth_min;
    Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    if (tilt_cos_min < 1) {
      // Uniform over the cap of directions within the tilt of up.
      const double c = 1 - (1 - tilt_cos_min) * unit(magnet_rng), azimuth = 2 * kPi * unit(magnet_rng);
      const double sine = std::sqrt(std::max(0.0, 1 - c * c));
      up = Eigen::Vector3d(sine * std::cos(azimuth), sine * std::sin(azimuth), c);
    }
    field.magnets.push_back({d * direction - depth * Eigen::Vector3d::UnitZ(), p.at("magnet_moment_Am2") * up});
  }
  const Eigen::Vector3d gravity_global = gravity_global_mps2(p.at("gravity_mps2"));
  const Motion& m = **motion;

  std::mt19937_64 rng(seed);
  const std::size_t burst = perfect ? 1 : static_cast<std::size_t>(std::max(1.0, p.at("packet_samples")));
  const bool fusion = p.at("fusion") != 0;
  std::vector<StreamPlan> plans{{fusion ? SensorKind::CorrectedAcceleration : SensorKind::Accelerometer,
                                 p.at("imu_rate_hz"), perfect ? 0 : p.at("imu_drift_ppm"), 0.0, burst},
                                {fusion ? SensorKind::CorrectedAngularVelocity : SensorKind::Gyroscope,
                                 p.at("imu_rate_hz"), perfect ? 0 : p.at("imu_drift_ppm"), 0.0, burst}};
  if (!fusion)
    plans.push_back({SensorKind::Magnetometer, p.at("mag_rate_hz"), perfect ? 0 : p.at("mag_drift_ppm"), 0.0037, 1});
  const Environment environment{m, field, gravity_global, p, perfect};
  for (const StreamPlan& plan : plans) sim.streams.push_back(simulateStream(plan, environment, rng));
  if (fusion) emulateFusion(sim, environment, rng);

  const SimulatedStream& accel = sim.stream(fusion ? SensorKind::CorrectedAcceleration : SensorKind::Accelerometer);
  sim.sim_time_of_trial_origin_s = accel.epochs_s.front() - kStartEpoch_s;
  for (const double t : accel.true_time_s) sim.truth.push_back({t - sim.sim_time_of_trial_origin_s, m.state(t)});
  for (MotionEvent e : m.events()) {
    e.time_s -= sim.sim_time_of_trial_origin_s;
    sim.events.push_back(e);
  }
  return sim;
}

}  // namespace imutrace::sim
