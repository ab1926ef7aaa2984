#include "imutrace/sim/motion.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace imutrace::sim {
namespace {

/// Minimum-jerk step from 0 to 1 over x in [0, 1]: C², zero rate and curvature at both ends.
double step01(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10 - 15 * x + 6 * x * x);
}

/// Distance covered from rest by a speed that rises to `peak` in `ramp` seconds (minimum-jerk
/// speed, so acceleration is continuous) and then holds.
double rampedStart(double t, double peak, double ramp) {
  if (t <= 0) return 0;
  if (t >= ramp) return 0.5 * peak * ramp + peak * (t - ramp);
  const double x = t / ramp;  // ∫ step01
  return peak * ramp * x * x * x * x * (2.5 - 3 * x + x * x);
}

/// A move of `duration`: rampedStart, then the same ramp down to rest at its end.
/// Total: peak · (duration − ramp).
double rampedMove(double t, double duration, double peak, double ramp) {
  if (t >= duration) return peak * (duration - ramp);
  if (t > duration - ramp) return peak * (duration - ramp) - rampedStart(duration - t, peak, ramp);
  return rampedStart(t, peak, ramp);
}

Quaternion fromRollPitchYaw(double roll, double pitch, double yaw) {
  return Quaternion(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

Eigen::Vector3d unitOr(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  return v.norm() > 1e-12 ? Eigen::Vector3d(v.normalized()) : fallback;
}

double get(const Parameters& p, const char* name) {
  return p.at(name);
}

/// q_global_imu of the IMU as mounted: the mount_roll/pitch/yaw_deg parameters (Z-Y-X order).
Quaternion mounting(const Parameters& p) {
  return fromRollPitchYaw(get(p, "mount_roll_deg") * kDegree_rad, get(p, "mount_pitch_deg") * kDegree_rad,
                          get(p, "mount_yaw_deg") * kDegree_rad);
}

/// The rigs of thesis chapter 6: a plate on a rail moved by a stepper (A to B, dwell, back),
/// the rail optionally rolling 0 → roll_max → 0 about its own axis during the forward move, the
/// IMU optionally spinning about a body axis, slightly off the spin centre.
class RailMotion final : public Motion {
 public:
  explicit RailMotion(const Parameters& p)
      : prior_(get(p, "prior_static_s")),
        length_(get(p, "length_m")),
        speed_(get(p, "speed_mps")),
        ramp_(get(p, "ramp_s")),
        dwell_(get(p, "dwell_s")),
        round_trip_(get(p, "round_trip") != 0),
        posterior_(get(p, "posterior_static_s")),
        direction_(
            unitOr({get(p, "direction_x"), get(p, "direction_y"), get(p, "direction_z")}, Eigen::Vector3d::UnitX())),
        mount_(mounting(p)),
        roll_max_(get(p, "roll_max_deg") * kDegree_rad),
        spin_rate_(get(p, "spin_rate_radps")),
        spin_axis_imu_(
            unitOr({get(p, "spin_axis_x"), get(p, "spin_axis_y"), get(p, "spin_axis_z")}, Eigen::Vector3d::UnitZ())),
        lever_imu_m_(get(p, "spin_offset_m"), 0, 0) {
    move_ = length_ / speed_ + ramp_;
    const Eigen::Vector3d up = Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(direction_) * direction_;
    roll_arm_m_ = get(p, "roll_arm_m") * unitOr(up, Eigen::Vector3d::UnitY());
  }

  void pose(double t, Eigen::Vector3d& p, Quaternion& q) const override {
    const double forward_start = prior_, back_start = prior_ + move_ + dwell_;
    double s = rampedMove(t - forward_start, move_, speed_, ramp_);
    if (round_trip_) s -= rampedMove(t - back_start, move_, speed_, ramp_);
    const double x = (t - forward_start) / move_;
    const double roll = roll_max_ * (x < 0.5 ? step01(2 * x) : step01(2 - 2 * x));
    const double spin = rampedMove(t - forward_start, move_, spin_rate_, std::min(ramp_, move_ / 2));
    const Quaternion q_rail(Eigen::AngleAxisd(roll, direction_));
    const Quaternion q_spin(Eigen::AngleAxisd(spin, spin_axis_imu_));
    q = q_rail * mount_ * q_spin;
    // The spin centre rides on the rolled rail; the sensor sits off the centre by the lever arm.
    p = s * direction_ + q_rail * roll_arm_m_ - roll_arm_m_ + q * lever_imu_m_ - mount_ * lever_imu_m_;
  }

  [[nodiscard]] double duration_s() const override {
    return prior_ + move_ + dwell_ + (round_trip_ ? move_ : 0) + posterior_;
  }

  [[nodiscard]] std::vector<MotionEvent> events() const override {
    std::vector<MotionEvent> e{{"motion_start", prior_}, {"arrival_b", prior_ + move_}};
    if (round_trip_) {
      e.push_back({"departure_b", prior_ + move_ + dwell_});
      e.push_back({"arrival_a", prior_ + 2 * move_ + dwell_});
    }
    e.push_back({"motion_end", e.back().time_s});
    return e;
  }

 private:
  double prior_, length_, speed_, ramp_, dwell_;
  bool round_trip_;
  double posterior_;
  Eigen::Vector3d direction_;
  Quaternion mount_;
  double roll_max_, spin_rate_;
  Eigen::Vector3d spin_axis_imu_, lever_imu_m_, roll_arm_m_;
  double move_ = 0;
};

/// A motionless IMU, for Allan deviation.
class StaticMotion final : public Motion {
 public:
  explicit StaticMotion(const Parameters& p) : duration_(get(p, "duration_s")), q_(mounting(p)) {}
  void pose(double, Eigen::Vector3d& p, Quaternion& q) const override {
    p.setZero();
    q = q_;
  }
  [[nodiscard]] double duration_s() const override { return duration_; }
  [[nodiscard]] std::vector<MotionEvent> events() const override { return {}; }

 private:
  double duration_;
  Quaternion q_;
};

/// Static poses for the ellipsoid fits, joined by hand-like turns (minimum-jerk slerp with a
/// small wobble of the hand): the six faces up, then the eight corners, then more on request.
class CalibrationMotion final : public Motion {
 public:
  explicit CalibrationMotion(const Parameters& p)
      : hold_(get(p, "pose_s")), turn_(get(p, "turn_s")), wobble_(get(p, "hand_wobble_m")) {
    const std::size_t count = static_cast<std::size_t>(std::max(2.0, get(p, "poses")));
    // Which IMU axis points up in each pose: faces, then corners, then a golden-angle spiral.
    std::vector<Eigen::Vector3d> up_imu = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}, {-1, 0, 0}, {0, -1, 0}};
    for (int sx : {1, -1})
      for (int sy : {1, -1})
        for (int sz : {1, -1}) up_imu.emplace_back(Eigen::Vector3d(sx, sy, sz).normalized());
    for (std::size_t k = up_imu.size(); k < count; ++k) {
      const double z = 1 - 2 * (static_cast<double>(k) + 0.5) / static_cast<double>(count);
      const double phi = static_cast<double>(k) * kPi * (3 - std::sqrt(5.0));
      up_imu.emplace_back(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
    }
    up_imu.resize(count);
    for (std::size_t k = 0; k < count; ++k) {
      // q_global_imu turning up_imu onto global Z, with a yaw that changes from pose to pose.
      const Quaternion level = Quaternion::FromTwoVectors(up_imu[k], Eigen::Vector3d::UnitZ());
      poses_.push_back(Quaternion(Eigen::AngleAxisd(0.7 * static_cast<double>(k), Eigen::Vector3d::UnitZ())) * level);
    }
  }

  void pose(double t, Eigen::Vector3d& p, Quaternion& q) const override {
    const double cycle = hold_ + turn_;
    const double k = std::floor(std::max(t, 0.0) / cycle);  // before the start: the first pose
    const std::size_t i = static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(poses_.size() - 1)));
    const double in_turn = std::max(t, 0.0) - k * cycle - hold_;
    p.setZero();
    if (i + 1 >= poses_.size() || in_turn <= 0) {
      q = poses_[i];
      return;
    }
    const double x = in_turn / turn_;
    q = poses_[i].slerp(step01(x), poses_[i + 1]);
    const double bump = std::sin(kPi * step01(x));
    p = wobble_ * bump * Eigen::Vector3d(0.6, -0.3, 1.0);
  }

  [[nodiscard]] double duration_s() const override {
    return static_cast<double>(poses_.size()) * (hold_ + turn_) - turn_;
  }
  [[nodiscard]] std::vector<MotionEvent> events() const override {
    std::vector<MotionEvent> e;
    for (std::size_t i = 0; i < poses_.size(); ++i)
      e.push_back({"pose_" + std::to_string(i + 1), static_cast<double>(i) * (hold_ + turn_)});
    return e;
  }

 private:
  double hold_, turn_, wobble_;
  std::vector<Quaternion> poses_;
};

/// Turns in the hand, in place, as in sunsided's rotation recordings: held by hand, turned
/// `turns` times through 360° about an IMU axis (a minimum-jerk turn each, a pause after all but
/// the last) and brought back where it started. The hand's tremor moves and turns it a little
/// throughout, rests included; the IMU sits `lever_m` off the turn's axis (a wrist's), so each
/// turn carries it round a small circle.
class HandTurnsMotion final : public Motion {
 public:
  explicit HandTurnsMotion(const Parameters& p)
      : prior_(get(p, "prior_static_s")),
        turn_(get(p, "turn_s")),
        pause_(get(p, "pause_s")),
        turns_(std::max(1.0, std::round(get(p, "turns")))),
        posterior_(get(p, "posterior_static_s")),
        axis_imu_(
            unitOr({get(p, "turn_axis_x"), get(p, "turn_axis_y"), get(p, "turn_axis_z")}, Eigen::Vector3d::UnitX())),
        mount_(mounting(p)),
        tremor_rad_(get(p, "tremor_rad")),
        tremor_m_(get(p, "tremor_m")),
        tremor_w_(2 * kPi * get(p, "tremor_hz")) {
    // The lever: perpendicular to the turn's axis, in the IMU frame.
    const Eigen::Vector3d other = std::abs(axis_imu_.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    lever_imu_m_ = get(p, "lever_m") * axis_imu_.cross(other).normalized();
  }

  void pose(double t, Eigen::Vector3d& p, Quaternion& q) const override {
    double angle = 0;
    for (int i = 0; i < static_cast<int>(turns_); ++i) angle += 2 * kPi * step01((t - turnStart(i)) / turn_);
    const double w = tremor_w_ * t;
    const Eigen::Vector3d shake_rad =
        tremor_rad_ * Eigen::Vector3d(std::sin(w), std::sin(1.31 * w + 1.0), std::sin(0.73 * w + 2.0));
    const Quaternion shake(Eigen::AngleAxisd(shake_rad.norm(), unitOr(shake_rad, Eigen::Vector3d::UnitX())));
    q = shake * mount_ * Quaternion(Eigen::AngleAxisd(angle, axis_imu_));
    // The turn's axis stays put: the IMU goes round it at the lever's distance.
    p = mount_ * (Quaternion(Eigen::AngleAxisd(angle, axis_imu_)) * lever_imu_m_ - lever_imu_m_) +
        tremor_m_ * Eigen::Vector3d(std::sin(1.13 * w + 0.3), std::sin(0.89 * w + 1.7), std::sin(1.21 * w + 2.5));
  }

  [[nodiscard]] double duration_s() const override { return motionEnd() + posterior_; }
  [[nodiscard]] std::vector<MotionEvent> events() const override {
    return {{"motion_start", prior_}, {"motion_end", motionEnd()}};
  }

 private:
  [[nodiscard]] double turnStart(int i) const { return prior_ + i * (turn_ + pause_); }
  [[nodiscard]] double motionEnd() const { return turnStart(static_cast<int>(turns_) - 1) + turn_; }

  double prior_, turn_, pause_, turns_, posterior_;
  Eigen::Vector3d axis_imu_;
  Quaternion mount_;
  double tremor_rad_, tremor_m_, tremor_w_;
  Eigen::Vector3d lever_imu_m_;
};

/// The pneumatic rig of thesis chapters 3 and 5: the IMU at rest in the pipe, pushed by the
/// particle plug to its conveying speed while tumbling, surging and wandering sideways within
/// the pipe, leaving it at its end, falling into the bucket, landing (hard: the impact exceeds
/// the accelerometer's range) and lying still.
class PipeMotion final : public Motion {
 public:
  explicit PipeMotion(const Parameters& p)
      : prior_(get(p, "prior_static_s")),
        length_(get(p, "length_m")),
        speed_(get(p, "speed_mps")),
        push_(get(p, "push_s")),
        surge_(get(p, "surge_mps")),
        surge_hz_(get(p, "surge_hz")),
        lateral_(get(p, "lateral_m")),
        lateral_hz_(get(p, "lateral_hz")),
        tumble_(get(p, "tumble_radps")),
        tumble_s_(get(p, "tumble_s")),
        roll_(get(p, "ride_roll_radps")),
        fall_tumble_(get(p, "fall_tumble_radps")),
        drop_(get(p, "fall_height_m")),
        landing_(get(p, "landing_s")),
        posterior_(get(p, "posterior_static_s")),
        handling_(get(p, "handling_s")),
        gravity_(get(p, "gravity_mps2")),
        direction_(
            unitOr({get(p, "direction_x"), get(p, "direction_y"), get(p, "direction_z")}, Eigen::Vector3d::UnitY())),
        mount_(mounting(p)) {
    side_ = unitOr(Eigen::Vector3d::UnitZ().cross(direction_), Eigen::Vector3d::UnitX());
    up_ = direction_.cross(side_);
    // The exit: where the path coordinate reaches the pipe's length (it only grows).
    double lo = prior_, hi = prior_ + 100 * length_ / speed_ + push_;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (along(mid) < length_) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    exit_ = hi;
    Quaternion q;
    pipePose(exit_, exit_position_, q);
    Eigen::Vector3d before, after;
    pipePose(exit_ - 1e-5, before, q);
    pipePose(exit_ + 1e-5, after, q);
    exit_velocity_ = (after - before) / 2e-5;
    // Ballistic until the exit height less the drop: ½ g τ² − v_z τ − drop = 0.
    const double vz = exit_velocity_.z();
    fall_ = (vz + std::sqrt(vz * vz + 2 * gravity_ * drop_)) / gravity_;
    landing_position_ = ballistic(fall_);
    landing_velocity_ = exit_velocity_ - gravity_ * fall_ * Eigen::Vector3d::UnitZ();
  }

  void pose(double t, Eigen::Vector3d& p, Quaternion& q) const override {
    if (t <= exit_) {
      pipePose(t, p, q);
    } else if (t <= exit_ + fall_) {
      p = ballistic(t - exit_);
    } else {
      // Landing: the velocity falls smoothly to zero within landing_s (φ' = 1 − 3x² + 2x³).
      const double x = std::min(1.0, (t - exit_ - fall_) / landing_);
      p = landing_position_ + landing_velocity_ * landing_ * (x - x * x * x + 0.5 * x * x * x * x);
    }
    q = attitude(t);
    // Handling (thesis C–D): the IMU found, lifted out of the bucket and turned over.
    const double lift = handling_ > 0 ? step01((t - handlingStart()) / handling_) : 0.0;
    p += lift * Eigen::Vector3d(0.1, 0.2, 0.4);
    q = q * Quaternion(Eigen::AngleAxisd(2.0 * lift, Eigen::Vector3d::UnitX()));
  }

  [[nodiscard]] double duration_s() const override { return handlingStart() + handling_; }
  [[nodiscard]] std::vector<MotionEvent> events() const override {
    std::vector<MotionEvent> e{
        {"motion_start", prior_}, {"pipe_exit", exit_}, {"landing", exit_ + fall_}, {"rest", exit_ + fall_ + landing_}};
    if (handling_ > 0) e.push_back({"handling_start", handlingStart()});
    return e;
  }

 private:
  /// Distance along the pipe: a minimum-jerk push to the speed, then surges that only add speed.
  [[nodiscard]] double along(double t) const {
    const double push = rampedStart(t - prior_, speed_, push_);
    const double tau = t - prior_ - push_;
    if (tau <= 0) return push;
    const double w = 2 * kPi * surge_hz_;
    return push + 0.5 * surge_ * (tau - std::sin(w * tau) / w);
  }

  /// Sideways wander inside the pipe, from nothing at the start of the motion.
  [[nodiscard]] Eigen::Vector3d lateral(double t) const {
    const double tau = t - prior_;
    if (tau <= 0) return Eigen::Vector3d::Zero();
    const double envelope = step01(tau / 0.3);
    const double w = 2 * kPi * lateral_hz_;
    return lateral_ * envelope * (std::sin(w * tau) * side_ + std::sin(1.37 * w * tau + 0.5) * up_);
  }

  void pipePose(double t, Eigen::Vector3d& p, Quaternion& q) const {
    p = along(t) * direction_ + lateral(t);
    q = attitude(t);
  }

  [[nodiscard]] double handlingStart() const { return exit_ + fall_ + landing_ + posterior_; }

  [[nodiscard]] Eigen::Vector3d ballistic(double tau) const {
    return exit_position_ + exit_velocity_ * tau - 0.5 * gravity_ * tau * tau * Eigen::Vector3d::UnitZ();
  }

  [[nodiscard]] Quaternion attitude(double t) const {
    const double tumble = rampedMove(t - prior_, tumble_s_, tumble_, 0.5 * tumble_s_);
    const double ride = rampedMove(t - prior_ - push_, std::max(exit_ - prior_ - push_, 0.2), roll_, 0.1);
    const double settle = fall_ + landing_;
    const double fall = rampedMove(t - exit_, settle, fall_tumble_, std::min(0.1, 0.5 * settle));
    return Quaternion(Eigen::AngleAxisd(ride, direction_)) * mount_ *
           Quaternion(Eigen::AngleAxisd(tumble, Eigen::Vector3d(1, 1, 0).normalized())) *
           Quaternion(Eigen::AngleAxisd(fall, Eigen::Vector3d(0, 1, 1).normalized()));
  }

  double prior_, length_, speed_, push_, surge_, surge_hz_, lateral_, lateral_hz_, tumble_, tumble_s_, roll_,
      fall_tumble_;
  double drop_, landing_, posterior_, handling_, gravity_;
  Eigen::Vector3d direction_, side_, up_;
  Quaternion mount_;
  double exit_ = 0, fall_ = 0;
  Eigen::Vector3d exit_position_, exit_velocity_, landing_position_, landing_velocity_;
};

const std::map<std::string, Parameters>& defaults() {
  static const Parameters rail{
      {"prior_static_s", 8}, {"length_m", 1.25},  {"speed_mps", 0.125},      {"ramp_s", 0.3},
      {"dwell_s", 2},        {"round_trip", 1},   {"posterior_static_s", 8}, {"direction_x", 1},
      {"direction_y", 0},    {"direction_z", 0},  {"mount_roll_deg", 0},     {"mount_pitch_deg", 0},
      {"mount_yaw_deg", 0},  {"roll_max_deg", 0}, {"roll_arm_m", 0.18},      {"spin_rate_radps", 0},
      {"spin_axis_x", 0},    {"spin_axis_y", 0},  {"spin_axis_z", 1},        {"spin_offset_m", 0.005}};
  static const std::map<std::string, Parameters> all = [] {
    std::map<std::string, Parameters> m;
    m["rail-straight"] = rail;
    m["rail-roll"] = rail;
    m["rail-roll"]["roll_max_deg"] = 30;
    m["rail-spin"] = m["rail-roll"];
    m["rail-spin"]["spin_rate_radps"] = 2;
    m["pipe"] = {
        {"prior_static_s", 8},   {"length_m", 3},        {"speed_mps", 3},          {"push_s", 0.3},
        {"surge_mps", 0.4},      {"surge_hz", 2},        {"lateral_m", 0.004},      {"lateral_hz", 1.5},
        {"tumble_radps", 15},    {"tumble_s", 0.35},     {"ride_roll_radps", 1},    {"fall_tumble_radps", 6},
        {"fall_height_m", 0.45}, {"landing_s", 0.05},    {"posterior_static_s", 8}, {"gravity_mps2", 9.8017},
        {"handling_s", 0},       {"direction_x", 0},     {"direction_y", 1},        {"direction_z", 0},
        {"mount_roll_deg", 0},   {"mount_pitch_deg", 0}, {"mount_yaw_deg", 0},      {"inner_diameter_m", 0.02}};
    m["static"] = {{"duration_s", 1200}, {"mount_roll_deg", 0}, {"mount_pitch_deg", 0}, {"mount_yaw_deg", 0}};
    // Two turns of 8 s (peak 1.5 rad/s) about the IMU's x, pointing forward, with a hand's
    // tremor of 2 mrad and 0.3 mm at 3.7 Hz: its rests' rates spread by 0.04 rad/s and their
    // specific force by 0.17 m/s² (sunsided's by 0.05-0.26 rad/s and 0.24-0.98 m/s²).
    m["hand-turns"] = {{"prior_static_s", 3},     {"turn_s", 8},          {"pause_s", 2.5},     {"turns", 2},
                       {"posterior_static_s", 3}, {"turn_axis_x", 1},     {"turn_axis_y", 0},   {"turn_axis_z", 0},
                       {"lever_m", 0.03},         {"tremor_rad", 0.002},  {"tremor_m", 0.0003}, {"tremor_hz", 3.7},
                       {"mount_roll_deg", 0},     {"mount_pitch_deg", 0}, {"mount_yaw_deg", 0}};
    m["calibration"] = {{"poses", 14}, {"pose_s", 4}, {"turn_s", 2}, {"hand_wobble_m", 0.01}};
    return m;
  }();
  return all;
}

}  // namespace

MotionState Motion::state(double t) const {
  constexpr double h = 1e-4;  // s; central differences of the exact pose
  MotionState s;
  Eigen::Vector3d p_before, p_after;
  Quaternion q_before, q_after;
  pose(t, s.p_global_m, s.q_global_imu);
  pose(t - h, p_before, q_before);
  pose(t + h, p_after, q_after);
  s.v_global_mps = (p_after - p_before) / (2 * h);
  s.a_global_mps2 = (p_after - 2 * s.p_global_m + p_before) / (h * h);
  // ω_imu from q̇ = ½ q ⊗ (0, ω): the rotation from q(t−h) to q(t+h) in the body frame.
  const Quaternion delta = q_before.conjugate() * q_after;
  const Eigen::AngleAxisd turn(delta.normalized());
  s.omega_imu_radps = turn.axis() * turn.angle() / (2 * h);
  return s;
}

std::vector<std::string> scenarioNames() {
  std::vector<std::string> names;
  for (const auto& [name, parameters] : defaults()) names.push_back(name);
  return names;
}

Expected<Parameters> scenarioParameters(const std::string& scenario) {
  const auto it = defaults().find(scenario);
  if (it == defaults().end()) {
    std::string known;
    for (const auto& n : scenarioNames()) known += (known.empty() ? "" : ", ") + n;
    return Diagnostic{"", 0, "unknown scenario '" + scenario + "' (known: " + known + ")"};
  }
  return it->second;
}

Expected<std::shared_ptr<const Motion>> makeMotion(const std::string& scenario, const Parameters& overrides) {
  auto parameters = scenarioParameters(scenario);
  if (!parameters) return parameters.error();
  for (const auto& [name, value] : overrides) {
    if (!parameters->contains(name))
      return Diagnostic{"", 0, "scenario '" + scenario + "' has no parameter '" + name + "'"};
    (*parameters)[name] = value;
  }
  if (scenario == "static") return std::shared_ptr<const Motion>(std::make_shared<StaticMotion>(*parameters));
  if (scenario == "calibration") return std::shared_ptr<const Motion>(std::make_shared<CalibrationMotion>(*parameters));
  if (scenario == "hand-turns") {
    if (parameters->at("turn_s") <= 0 || parameters->at("pause_s") < 0)
      return Diagnostic{"", 0, "hand-turns: expected turn_s > 0 and pause_s >= 0"};
    return std::shared_ptr<const Motion>(std::make_shared<HandTurnsMotion>(*parameters));
  }
  if (scenario == "pipe") {
    const Parameters& p = *parameters;
    if (p.at("speed_mps") <= 0 || p.at("length_m") <= 0 || p.at("push_s") <= 0 || p.at("landing_s") <= 0 ||
        p.at("fall_height_m") < 0 || p.at("lateral_m") * std::sqrt(2.0) >= 0.5 * p.at("inner_diameter_m")) {
      return Diagnostic{"", 0,
                        "pipe: expected positive speed_mps, length_m, push_s, landing_s, fall_height_m >= 0, and the "
                        "sideways wander (lateral_m · √2) inside the pipe's radius"};
    }
    return std::shared_ptr<const Motion>(std::make_shared<PipeMotion>(p));
  }
  const Parameters& p = *parameters;
  if (p.at("speed_mps") <= 0 || p.at("length_m") <= 0 || p.at("ramp_s") <= 0 ||
      p.at("ramp_s") > p.at("length_m") / p.at("speed_mps")) {
    return Diagnostic{"", 0, "rail: expected speed_mps > 0, length_m > 0 and 0 < ramp_s <= length_m / speed_mps"};
  }
  return std::shared_ptr<const Motion>(std::make_shared<RailMotion>(p));
}

}  // namespace imutrace::sim
