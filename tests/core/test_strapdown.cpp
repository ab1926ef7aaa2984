// Strapdown integration: closed-form motions and the simulator's perfect sensors.
#include <QTest>

#include "imutrace/nav/baseline.hpp"
#include "imutrace/nav/strapdown.hpp"
#include "imutrace/sim/simulator.hpp"
#include "test_support.hpp"

using namespace imutrace;
using namespace imutrace::nav;

namespace {

/// The simulator's sensor values (SI, before any export) as inertial samples on trial time.
std::vector<InertialSample> samplesOf(const sim::Simulation& s) {
  const auto& accel = s.stream(SensorKind::Accelerometer);
  const auto& gyro = s.stream(SensorKind::Gyroscope);
  std::vector<InertialSample> out(accel.values.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i] = {accel.true_time_s[i] - s.sim_time_of_trial_origin_s, accel.values[i], gyro.values[i]};
  }
  return out;
}

/// Integrates perfect samples from the true initial state; the largest position error up to the
/// event `until` (or the end), m. Values straight from the simulator: the 1 mg steps of MetaBase's
/// three decimals would bias noiseless data (real data dither them with the sensor's noise).
double worstPositionError(const std::string& scenario, const char* until = nullptr) {
  const auto s = sim::simulate(scenario, 1, {{"perfect", 1}});
  if (!s) qFatal("%s", s.error().str().c_str());
  const std::vector<InertialSample> samples = samplesOf(*s);
  NavState state;
  state.q_global_imu = s->truth.front().state.q_global_imu;
  state.p_global_m = s->truth.front().state.p_global_m;
  state.v_global_mps = s->truth.front().state.v_global_mps;
  const Eigen::Vector3d g = gravity_global_mps2(s->parameters.at("gravity_mps2"));
  double end_s = samples.back().time_s;
  for (const auto& e : s->events) {
    if (until != nullptr && e.name == until) end_s = e.time_s;
  }
  double worst = 0;
  for (std::size_t k = 0; k + 1 < samples.size() && samples[k + 1].time_s <= end_s; ++k) {
    state = propagate(state,
                      intervalMotion(samples[k], samples[k + 1], Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), g);
    worst = std::max(worst, (state.p_global_m - s->truth[k + 1].state.p_global_m).norm());
  }
  return worst;
}

}  // namespace

class TestStrapdown : public QObject {
  Q_OBJECT
 private slots:
  void theRotationExponentialIsExactEverywhere() {
    // Against Eigen's angle-axis at 0, in the series' range, on both sides of the switch to
    // sines at 0.05 rad, and up to and past π (where the axis's sign flips the quaternion's).
    const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.8, 0.52).normalized();
    QCOMPARE(rotationFromVector(Eigen::Vector3d::Zero()).coeffs(), Quaternion::Identity().coeffs());
    double worst = 0;
    for (const double angle : {1e-300, 1e-12, 1e-6, 1e-3, 0.03, 0.05 - 1e-12, 0.05, 0.05 + 1e-12, 0.5, 2.0, kPi - 1e-9,
                               kPi, kPi + 1e-9, 5.0}) {
      const Quaternion q = rotationFromVector(angle * axis);
      const Quaternion truth(Eigen::AngleAxisd(angle, axis));
      worst = std::max(worst, (q.coeffs() - truth.coeffs()).cwiseAbs().maxCoeff());
      QVERIFY(std::abs(q.norm() - 1) < 2e-16);
    }
    qInfo("rotation exponential: largest difference to angle-axis %.2g", worst);
    QVERIFY(worst < 4e-16);
  }

  void constantRateTurnsByTheExactAngle() {
    const Eigen::Vector3d w(0.3, -1.2, 2.0);  // rad/s, body frame
    std::vector<InertialSample> s(101);
    for (std::size_t k = 0; k < s.size(); ++k) s[k] = {0.01 * static_cast<double>(k), Eigen::Vector3d::Zero(), w};
    NavState state;
    for (std::size_t k = 0; k + 1 < s.size(); ++k) {
      state = propagate(state, intervalMotion(s[k], s[k + 1], Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
                        Eigen::Vector3d::Zero());
    }
    const Quaternion exact(Eigen::AngleAxisd(w.norm() * 1.0, w.normalized()));
    QVERIFY(state.q_global_imu.angularDistance(exact) < 1e-12);
  }

  void constantAccelerationGivesAParabola() {
    // Level IMU, 0.5 m/s² forward, gravity supported: p = a t² / 2 after 2 s.
    const double g = 9.81, a = 0.5;
    std::vector<InertialSample> s(201);
    for (std::size_t k = 0; k < s.size(); ++k)
      s[k] = {0.01 * static_cast<double>(k), {a, 0, g}, Eigen::Vector3d::Zero()};
    const Trajectory t = integrateBaseline(s, 0, Quaternion::Identity(), Eigen::Vector3d::Zero(), g);
    IMUTRACE_COMPARE_NEAR(t.states.back().p_global_m.x(), 0.5 * a * 4, 1e-12, 0);
    IMUTRACE_COMPARE_NEAR(t.states.back().v_global_mps.x(), a * 2, 1e-12, 0);
    QVERIFY(t.states.back().p_global_m.tail<2>().norm() < 1e-12);
  }

  void levelAttitudeUsesTheAtan2Forms() {
    // Roll 20°, pitch −35° (thesis-notes item 3): the specific force of gravity in that attitude.
    const Quaternion q = levelAttitude(Eigen::Vector3d::UnitZ(), 0.0);
    QVERIFY(q.angularDistance(Quaternion::Identity()) < 1e-15);
    const Quaternion truth(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                           Eigen::AngleAxisd(-35 * kDegree_rad, Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(20 * kDegree_rad, Eigen::Vector3d::UnitX()));
    const Eigen::Vector3d f_imu = truth.conjugate() * Eigen::Vector3d(0, 0, 9.81);
    QVERIFY(levelAttitude(f_imu, 0.4).angularDistance(truth) < 1e-12);
  }

  void perfectSensorsReproduceTheSimulatedMotions() {
    // 100 Hz interval means through the mean-rate, coning and Simpson integration, against the
    // simulator's closed-form motion. The spin leaves 7 µrad of tilt after 20 rad of turning,
    // which then drifts: millimetres to the end of the motion, ~1.5 cm 8 s later. The pipe is
    // checked to its exit (the landing's 6 g within 5 samples is not integrable at 100 Hz).
    const double straight = worstPositionError("rail-straight");
    const double roll = worstPositionError("rail-roll");
    const double spin_motion = worstPositionError("rail-spin", "arrival_b");
    const double spin = worstPositionError("rail-spin");
    const double pipe = worstPositionError("pipe", "pipe_exit");
    qInfo(
        "worst position error: straight %.2g m, roll %.2g m, spin %.2g m (to B) %.2g m (to the end), pipe to its "
        "exit %.2g m",
        straight, roll, spin_motion, spin, pipe);
    QVERIFY(straight < 1e-4);
    QVERIFY(roll < 1e-3);
    QVERIFY(spin_motion < 4e-3);
    QVERIFY(spin < 2e-2);
    QVERIFY(pipe < 5e-3);
  }
};

QTEST_GUILESS_MAIN(TestStrapdown)
#include "test_strapdown.moc"
