// What rest cannot tell stays unknown. An IMU at rest shows its tilt and gravity, not its heading,
// and an accelerometer bias across gravity is indistinguishable from a tilt; the filter's start
// carries that (initial_state.hpp). Zero-velocity updates over a noisy rest must then leave the
// heading's σ and the σ of the bias across gravity where they began, whatever the updates do to
// the estimate: the prior rest is linearised at its mean reading and first estimate
// (FilterProblem::initial_rest), and everywhere the bias across gravity at its first estimate
// until the IMU turns (bias_linearisation.hpp; at its updated estimate the rest "learnt" it to
// 35 % of its σ, and a run along a rail the roll to 33 %). And a rest is judged by its readings:
// a hand-held one moves (rest_stillness.hpp).
#include <QTest>

#include <random>

#include "imutrace/nav/filter_settings.hpp"
#include "imutrace/nav/rest_stillness.hpp"
#include "sunsided_samples.hpp"
#include "test_support.hpp"

#include "imutrace/nav/baseline.hpp"
#include "imutrace/nav/filter.hpp"
#include "imutrace/nav/initial_state.hpp"
#include "imutrace/nav/measurements.hpp"

using namespace imutrace;
using namespace imutrace::nav;

namespace {

/// The start's σ of an uncalibrated BMI160 (the filter's defaults without a calibration).
InitialUncertainty uncalibratedBmi160() {
  InitialUncertainty sigma;
  sigma.position_m = 0.001;
  sigma.velocity_mps = 0.0005;
  sigma.accel_bias_mps2 = 0.35;
  sigma.gyro_bias_radps = 0.002;
  sigma.accel_matrix = 0.006;
  sigma.gyro_matrix = 0.005;
  sigma.yaw_rad = 0.05;
  return sigma;
}

/// The forward filter (no smoother) over `samples` from `start`, with a BMI160's noise, keeping
/// the whole covariance at the last sample.
FilterProblem forwardFrom(const std::vector<InertialSample>& samples, const InitialState& start) {
  FilterProblem problem;
  problem.samples = &samples;
  problem.initial = start.state;
  problem.initial_covariance = start.covariance;
  const ProcessNoise noise{1.77e-3, 1.4e-4, 3e-4, 3.5e-5};
  problem.noise = [noise](std::size_t) { return noise; };
  problem.smooth = false;
  problem.full_covariance_at = {samples.size() - 1};
  return problem;
}

/// σ after eight seconds of rest of the accelerometer's bias across gravity (the larger of its
/// two components) and of the heading, over σ at the start: 1 when rest told nothing of them.
struct Learnt {
  double bias_across = 0, heading = 0;
};

Learnt afterRest(bool linearised_at_first_estimate) {
  // An uncalibrated BMI160, tilted, at rest: its reading at 100 Hz with its white noise.
  const Eigen::Vector3d force(0.9, -1.4, 9.58);
  const double noise_mps2 = 1.77e-3 * std::sqrt(100.0), rate_noise_radps = 1.4e-4 * std::sqrt(100.0);
  std::mt19937 rng(7);
  std::normal_distribution<double> unit(0.0, 1.0);
  const auto noisy = [&](double sigma) -> Eigen::Vector3d {
    return Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * sigma;
  };
  std::vector<InertialSample> samples(800);
  Eigen::Vector3d mean_force = Eigen::Vector3d::Zero(), mean_rate = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < samples.size(); ++k) {
    samples[k] = {0.01 * static_cast<double>(k), force + noisy(noise_mps2), noisy(rate_noise_radps)};
    mean_force += samples[k].specific_force_imu_mps2 / static_cast<double>(samples.size());
    mean_rate += samples[k].rate_imu_radps / static_cast<double>(samples.size());
  }
  const InitialUncertainty sigma = uncalibratedBmi160();
  // The gravity the rest reads (|f̄| = 9.72 m/s², a bias along it) against the Earth's range,
  // 9.806 ± 0.02, as processTrial takes it: 4σ apart, which moves the biases at once.
  const InitialState start = initialState(mean_force, mean_rate, 0.0, sigma, KnownGravity{9.806, 0.02});

  FilterProblem problem = forwardFrom(samples, start);
  if (linearised_at_first_estimate) problem.initial_rest = RestSpan{0, samples.size() - 1, mean_force, mean_rate};
  problem.observer = [&](std::size_t k, Update& u) {
    if (k % 10 == 0 && k > 0) {
      u.apply(zeroVelocity(u.state(), 0.0005));
      u.apply(zeroRate(u.state(), mean_rate, 1.4e-4 / std::sqrt(0.1)));
    }
  };
  const FilterResult r = runFilter(problem);
  if (r.diverged) qFatal("the rest diverged: %s", r.diverged->cause.c_str());
  const ErrorCovariance& P = r.full_covariance[0];
  // Across gravity: two unit vectors orthogonal to the force, in the IMU's frame.
  const Eigen::Vector3d u = force.normalized();
  const Eigen::Vector3d across_1 = u.cross(Eigen::Vector3d::UnitX()).normalized(), across_2 = u.cross(across_1);
  const Eigen::Matrix3d P_bias = P.block<3, 3>(kAccelBias, kAccelBias),
                        P0_bias = start.covariance.block<3, 3>(kAccelBias, kAccelBias);
  const Eigen::Matrix3d P_att = P.block<3, 3>(kAtt, kAtt), P0_att = start.covariance.block<3, 3>(kAtt, kAtt);
  Learnt out;
  out.bias_across = std::min(std::sqrt(across_1.dot(P_bias * across_1) / across_1.dot(P0_bias * across_1)),
                             std::sqrt(across_2.dot(P_bias * across_2) / across_2.dot(P0_bias * across_2)));
  out.heading = std::sqrt(u.dot(P_att * u) / u.dot(P0_att * u));
  return out;
}

/// σ of the accelerometer's bias along x and of the pitch after a rest and a start along x with
/// a position fix along x, over σ at the start; and the fix's error in its σ.
struct StartAlongX {
  double bias_x = 0, pitch = 0, fix_sigmas = 0;
};

StartAlongX afterAStartAlongX() {
  // A level, uncalibrated BMI160 at rest for 2 s (with 0.51 m/s² of its bias along gravity, so
  // |f̄| is 5 % under the Earth's), then 0.42 m/s² along x for 0.3 s and 0.5 s of cruise.
  const Eigen::Vector3d bias(-0.39, 0.08, -0.51);
  const double g = 9.806, rest_s = 2.0, push_s = 0.3, end_s = 2.8, push_mps2 = 0.42;
  std::vector<InertialSample> samples;
  double v = 0, x = 0, a_before = 0;  // the truth at the last sample, trapezoidal between samples
  for (int k = 0; 0.01 * k <= end_s + 1e-9; ++k) {
    const double t = 0.01 * k, a = (t >= rest_s && t < rest_s + push_s) ? push_mps2 : 0.0;
    samples.push_back({t, Eigen::Vector3d(a, 0, g) + bias, Eigen::Vector3d::Zero()});
    const double v_before = v;
    v += 0.005 * (a_before + a);
    x += 0.005 * (v_before + v);
    a_before = a;
  }
  const std::size_t rest_last = static_cast<std::size_t>(std::lround(rest_s / 0.01)) - 1;  // the push from 2.00 s
  const InitialUncertainty sigma = uncalibratedBmi160();
  const Eigen::Vector3d mean_force = Eigen::Vector3d(0, 0, g) + bias;
  const InitialState start = initialState(mean_force, Eigen::Vector3d::Zero(), 0.0, sigma, KnownGravity{g, 0.02});
  FilterProblem problem = forwardFrom(samples, start);
  problem.initial_rest = RestSpan{0, rest_last, mean_force, Eigen::Vector3d::Zero()};
  StartAlongX out;
  problem.observer = [&](std::size_t k, Update& u) {
    if (k % 10 == 0 && k > 0 && k <= rest_last) u.apply(zeroVelocity(u.state(), 0.0005));
    if (k + 1 == samples.size()) {
      const Observation fix = alongPath(u.state(), Eigen::Vector3d::UnitX(), 0.0, x, 0.001);
      const double s = std::sqrt(fix.H.row(0).dot(u.covariance() * fix.H.row(0).transpose()) + 1e-6);
      out.fix_sigmas = std::abs(fix.measured[0] - fix.predicted[0]) / s;
      u.apply(fix);
    }
  };
  const FilterResult r = runFilter(problem);
  if (r.diverged) qFatal("the start diverged: %s", r.diverged->cause.c_str());
  const ErrorCovariance& P = r.full_covariance[0];
  const ErrorCovariance& P0 = start.covariance;
  out.bias_x = std::sqrt(P(kAccelBias, kAccelBias) / P0(kAccelBias, kAccelBias));
  out.pitch = std::sqrt(P(kAtt + 1, kAtt + 1) / P0(kAtt + 1, kAtt + 1));
  return out;
}

/// σ of the roll (about the rail, x) after a level, uncalibrated BMI160 rests 2 s, is pushed
/// along x and runs on for 10 s, held on the rail's axis (1 mm) every 0.1 s of its motion, over
/// σ at the start; and the roll's error in that σ.
struct RollOnARail {
  double sigma_ratio = 0, error_sigmas = 0;
};

RollOnARail afterARunAlongARail() {
  const Eigen::Vector3d bias(0.12, 0.44, -0.17);
  const double g = 9.806, rest_s = 2.0, push_s = 0.5, end_s = 12.0, push_mps2 = 0.25;
  std::mt19937 rng(11);
  std::normal_distribution<double> unit(0.0, 1.0);
  const double noise_mps2 = 1.77e-3 * std::sqrt(100.0), rate_noise_radps = 1.4e-4 * std::sqrt(100.0);
  const auto noisy = [&](double sigma) -> Eigen::Vector3d {
    return Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * sigma;
  };
  std::vector<InertialSample> samples;
  Eigen::Vector3d mean_force = Eigen::Vector3d::Zero();
  const std::size_t rest_last = static_cast<std::size_t>(std::lround(rest_s / 0.01)) - 1;
  for (int k = 0; 0.01 * k <= end_s + 1e-9; ++k) {
    const double t = 0.01 * k, a = (t >= rest_s && t < rest_s + push_s) ? push_mps2 : 0.0;
    samples.push_back({t, Eigen::Vector3d(a, 0, g) + bias + noisy(noise_mps2), noisy(rate_noise_radps)});
    if (static_cast<std::size_t>(k) <= rest_last) mean_force += samples.back().specific_force_imu_mps2;
  }
  mean_force /= static_cast<double>(rest_last + 1);
  const InitialState start =
      initialState(mean_force, Eigen::Vector3d::Zero(), 0.0, uncalibratedBmi160(), KnownGravity{g, 0.02});
  FilterProblem problem = forwardFrom(samples, start);
  problem.initial_rest = RestSpan{0, rest_last, mean_force, Eigen::Vector3d::Zero()};
  RollOnARail out;
  problem.observer = [&](std::size_t k, Update& u) {
    if (k + 1 == samples.size()) {
      // The truth is level: the roll's error is the estimate's roll.
      const Eigen::Vector3d up_imu = u.state().nav.q_global_imu.conjugate() * Eigen::Vector3d::UnitZ();
      out.error_sigmas = std::asin(up_imu.y()) / std::sqrt(u.covariance()(kAtt, kAtt));
    }
    if (k % 10 != 0 || k == 0) return;
    if (k <= rest_last) u.apply(zeroVelocity(u.state(), 0.0005));
    if (k > rest_last) u.apply(onAxis(u.state(), Eigen::Vector3d::UnitX(), 0.001));
  };
  const FilterResult r = runFilter(problem);
  if (r.diverged) qFatal("the run diverged: %s", r.diverged->cause.c_str());
  out.sigma_ratio = std::sqrt(r.full_covariance[0](kAtt, kAtt) / start.covariance(kAtt, kAtt));
  return out;
}

/// The stillness of the samples from `from_s` to `to_s` with the filter's default noise.
RestStillness stillnessBetween(const std::vector<InertialSample>& s, double from_s, double to_s) {
  std::size_t first = 0, last = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s[k].time_s < from_s) first = k + 1;
    if (s[k].time_s <= to_s) last = k;
  }
  const FilterSettings defaults;
  return restStillness(s, first, last, defaults.accel_noise_density_mps2_per_rthz,
                       defaults.gyro_noise_density_radps_per_rthz);
}

}  // namespace

class TestFilterAtRest : public QObject {
  Q_OBJECT
 private slots:
  void restLeavesTheHeadingAndTheBiasAcrossGravityUnknown() {
    const Learnt first_estimate = afterRest(true), each_sample = afterRest(false);
    qInfo(
        "σ after 8 s of rest over σ at the start: bias across gravity %.3f, heading %.3f (linearised at each "
        "sample: %.3f, %.3f)",
        first_estimate.bias_across, first_estimate.heading, each_sample.bias_across, each_sample.heading);
    QVERIFY(first_estimate.bias_across > 0.99);
    QVERIFY(first_estimate.heading > 0.99);
    // The same rest linearised at each sample's reading: the bias is still taken at its first
    // estimate across gravity (bias_linearisation.hpp; at the updated estimate σ fell to 0.35 and
    // 0.23 of its start); the readings' noise and the attitude's moves teach the rest.
    QVERIFY(each_sample.bias_across > 0.9);
    QVERIFY(each_sample.heading > 0.85);
  }

  void aStartAlongTheBiasTellsNothingOfIt() {
    // Along x, a bias along x and a pitch are one unknown at rest and stay one through a start
    // along x: a fix along x tells neither. The start is linearised at the force as the
    // gravity's magnitude corrects it (initial_state.hpp); linearised at the raw reading, 5 %
    // of the bias across gravity went unexplained, and this fix took σ of both to 14–20 %.
    const StartAlongX start = afterAStartAlongX();
    qInfo("after the fix, over σ at the start: bias along x %.3f, pitch %.3f; the fix %.2f σ from its prediction",
          start.bias_x, start.pitch, start.fix_sigmas);
    QVERIFY(start.bias_x > 0.97);
    QVERIFY(start.pitch > 0.97);
    QVERIFY(start.fix_sigmas < 3);
  }

  void aRunAlongARailTellsNothingOfTheRoll() {
    // A bias across the rail and the roll about it are one unknown while the IMU does not turn;
    // held on the axis, the run tells their sum only. Linearised at the updated bias, the roll's
    // σ fell to 0.33 of its start and the roll ended 3.1 σ off.
    const RollOnARail run = afterARunAlongARail();
    qInfo("roll σ after a 10 s run held on the rail's axis, over σ at the start: %.3f; its error %.2f σ",
          run.sigma_ratio, run.error_sigmas);
    QVERIFY(run.sigma_ratio > 0.9);
    QVERIFY(std::abs(run.error_sigmas) < 3);
  }

  void aCovarianceThatIsNoneIsADivergence() {
    // A correlation beyond ±1 between two velocity errors (positive variances, an indefinite P),
    // and a P that is not symmetric, are caught at the first stretch; the same P made whole is not.
    std::vector<InertialSample> samples(200);
    for (std::size_t k = 0; k < samples.size(); ++k)
      samples[k] = {0.01 * static_cast<double>(k), Eigen::Vector3d(0, 0, 9.806), Eigen::Vector3d::Zero()};
    const InitialState start = initialState(Eigen::Vector3d(0, 0, 9.806), Eigen::Vector3d::Zero(), 0.0,
                                            uncalibratedBmi160(), KnownGravity{9.806, 0.02});
    const auto causeWith = [&](double upper, double lower) -> std::string {
      FilterProblem problem = forwardFrom(samples, start);
      const double variance = problem.initial_covariance(kVel, kVel);
      problem.initial_covariance(kVel + 1, kVel + 1) = variance;
      problem.initial_covariance(kVel, kVel + 1) = upper * variance;
      problem.initial_covariance(kVel + 1, kVel) = lower * variance;
      const FilterResult r = runFilter(problem);
      if (!r.diverged) return "";
      return std::to_string(r.diverged->sample) + ": " + r.diverged->cause;
    };
    QCOMPARE(causeWith(1.5, 1.5),
             std::string("0: the covariance is not positive semi-definite (a correlation beyond ±1)"));
    QCOMPARE(causeWith(0.5, 0.0), std::string("0: the covariance is not symmetric"));
    QCOMPARE(causeWith(0.5, 0.5), std::string());
  }

  void aHandHeldRestMovesAndATableDoesNot() {
    // sunsided's recordings (SOURCE.md): two turns by hand about z, its first and last seconds
    // held, not set down (3–5 °/s); and the board unmoved on a table for two minutes.
    IMUTRACE_REQUIRE_SHARED("mpu6050-hmc5883l-rotations-sunsided", root);
    const auto turned = test::sunsidedSamples(root / "rotate-ccw-around-z-pointing-up");
    const auto unmoved = test::sunsidedSamples(root / "unmoved-with-x-pointing-forward");
    const RestStillness held_before = stillnessBetween(turned, 0.0, 1.0),
                        held_after = stillnessBetween(turned, 22.0, 24.0);
    const RestStillness table = stillnessBetween(unmoved, 10.0, 20.0);
    qInfo(
        "rate spread, rad/s: held %.4f and %.4f, on the table %.4f (noise %.4f); force spread, m/s²: %.3f, %.3f, %.3f "
        "(noise %.3f)",
        held_before.rate_spread_radps, held_after.rate_spread_radps, table.rate_spread_radps, table.rate_noise_radps,
        held_before.force_spread_mps2, held_after.force_spread_mps2, table.force_spread_mps2, table.force_noise_mps2);
    QVERIFY(held_before.moved() && held_after.moved());
    QVERIFY(!table.moved());
    // Widened to what the readings show: over 3 °/s, where the noise alone would say 0.01 °/s;
    // and as a hand's motion keeps its direction for a second, ten updates 0.1 s apart weigh as
    // one: each by √10 more.
    QVERIFY(held_before.rateSigma(1.0) > 0.05 && table.rateSigma(1.0) == 0.0);
    QCOMPARE(held_before.rateSigma(0.1), held_before.rateSigma(1.0) * std::sqrt(10.0));
    QCOMPARE(held_before.velocitySigma(0.1), held_before.force_spread_mps2 * 0.1 * std::sqrt(10.0));
  }

  void aStopHeldByHandEndsWhereItsAttitudeRunsAway() {
    // A tremor of 2 mrad at 3.7 Hz (rates up to 0.05 rad/s) throughout; a minimum-jerk turn in
    // the hand ends at 1 s, another starts at 4 s. For their first half second, the turns'
    // rates are within the tremor's, so a window's mean rate cannot tell them apart.
    constexpr double h = 0.01, w = 2 * kPi * 3.7, tremor = 0.002, turn_s = 8, turn_rate = 2 * kPi / turn_s;
    const auto turning = [&](double since_s) {  // a minimum-jerk turn's rate, since_s into it
      const double u = std::clamp(since_s / turn_s, 0.0, 1.0);
      return turn_rate * 30 * u * u * (1 - u) * (1 - u);
    };
    const auto stop = [&](bool with_turns) {
      std::vector<InertialSample> s(501);
      for (std::size_t k = 0; k < s.size(); ++k) {
        const double t = h * static_cast<double>(k);
        s[k].time_s = t;
        s[k].specific_force_imu_mps2 = {0, 0, 9.81};
        s[k].rate_imu_radps = tremor * w * Eigen::Vector3d(std::cos(w * t), std::cos(1.31 * w * t + 1), 0);
        if (with_turns) s[k].rate_imu_radps.z() += turning(1.0 - t) + turning(t - 4.0);
      }
      return s;
    };
    const auto turned = stop(true);
    constexpr double gyro_noise = 1e-4;  // rad/s/√Hz
    const auto [first, last] = unturnedPart(turned, 0, turned.size() - 1, gyro_noise);
    qInfo("held from %.2f to %.2f s (the turns end at 1 s and start at 4 s)", turned[first].time_s,
          turned[last].time_s);
    QVERIFY(turned[first].time_s > 0.5 && turned[first].time_s < 1.0);
    QVERIFY(turned[last].time_s > 4.0 && turned[last].time_s < 4.5);
    // A tremor alone swings about the stop's attitude: all of it is kept.
    const auto held = stop(false);
    QCOMPARE(unturnedPart(held, 0, held.size() - 1, gyro_noise), std::make_pair(std::size_t{0}, held.size() - 1));
    // Too short to tell: as it is.
    QCOMPARE(unturnedPart(turned, 0, 6, gyro_noise), std::make_pair(std::size_t{0}, std::size_t{6}));
  }

  void aHandsTremorIsTheFirstSamplesVelocitySigma() {
    // Moved at V sin(ωt) along y: the specific force's running integral less its mean is that
    // sinusoid, whose RMS over whole periods is V/√2.
    constexpr double V = 0.008, w = 2 * kPi * 2.0, g = 9.81;
    std::vector<InertialSample> s(201);
    for (std::size_t k = 0; k < s.size(); ++k) {
      const double t = 0.01 * static_cast<double>(k);
      s[k].time_s = t;
      s[k].specific_force_imu_mps2 = {0, V * w * std::cos(w * t), g};
    }
    QVERIFY(stillnessBetween(s, 0.0, 2.0).moved());
    const FirstFrameRest held = firstFrameRest(s, 0, 200, Eigen::Vector3d::Zero());
    IMUTRACE_COMPARE_NEAR(held.velocity_spread_mps, V / std::sqrt(2.0), 0.01 * V, 0);
    QCOMPARE(held.mean_time_s, 0.5);  // the direction's: of the first second
  }

  void aHeldRestsDirectionIsItsFirstSecondsItsMagnitudeTheWholeRests() {
    // Two seconds held still but for a push of 0.5 m/s² along x in the second: the level's
    // direction is the first second's (gravity's), its magnitude the whole rest's mean force.
    const Eigen::Vector3d gravity_first(0.3, -0.4, 9.81);
    std::vector<InertialSample> s(201);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < s.size(); ++k) {
      s[k].time_s = 0.01 * static_cast<double>(k);
      s[k].specific_force_imu_mps2 =
          gravity_first + (s[k].time_s > 1.0 ? Eigen::Vector3d(0.5, 0, 0) : Eigen::Vector3d::Zero());
      mean += s[k].specific_force_imu_mps2 / static_cast<double>(s.size());
    }
    const FirstFrameRest held = firstFrameRest(s, 0, 200, Eigen::Vector3d::Zero());
    IMUTRACE_COMPARE_NEAR((held.level_force_imu_mps2.normalized() - gravity_first.normalized()).norm(), 0.0, 1e-12, 0);
    IMUTRACE_COMPARE_NEAR(held.level_force_imu_mps2.norm(), mean.norm(), 1e-12, 0);
    QVERIFY(mean.normalized().dot(gravity_first.normalized()) < 1 - 1e-4);  // the whole rest's would tilt it
  }

  void aTurningRestIsLevelledAtItsFirstSample() {
    // Held by hand and turning for a second about an axis that itself turns (0.2 rad/s about x,
    // up to 0.3 about y; the gyroscope's bias b on top): its plain mean reading levels the
    // attitude of no sample and is shorter than gravity; turned into the first sample's frame by
    // the rate less b it is gravity there, and the IMU did not move. With the bias wrong by δb,
    // the start tilts by δb times the samples' mean time from the first, as the initial
    // covariance says it may.
    constexpr double g = 9.81;
    const Eigen::Vector3d bias(0.01, -0.02, 0.005), gravity_first(0.3, -0.4, g);
    const auto rate = [](double t) { return Eigen::Vector3d(0.2, 0.3 * std::cos(2 * t), 0); };
    std::vector<InertialSample> s(101);
    Quaternion q_first_k = Quaternion::Identity();  // integrated finely, 100 steps a sample
    for (std::size_t k = 0; k < s.size(); ++k) {
      const double t = 0.01 * static_cast<double>(k);
      if (k > 0) {
        for (int i = 0; i < 100; ++i) {
          const double u = t - 0.01 + 1e-4 * (i + 0.5);
          q_first_k = (q_first_k * rotationFromVector(1e-4 * rate(u))).normalized();
        }
      }
      s[k].time_s = t;
      s[k].rate_imu_radps = rate(t) + bias;
      s[k].specific_force_imu_mps2 = q_first_k.conjugate() * gravity_first;
    }
    const RestStillness plain = stillnessBetween(s, 0.0, 1.0);
    const FirstFrameRest turned = firstFrameRest(s, 0, 100, bias);
    QVERIFY(gravity_first.norm() - plain.mean_force_imu_mps2.norm() > 0.02);
    // (Turned the other way round, q = Exp(ω h) q, 2e-3 m/s² off: 50 times this.)
    IMUTRACE_COMPARE_NEAR((turned.level_force_imu_mps2 - gravity_first).norm(), 0.0, 2e-4, 0);
    QCOMPARE(turned.mean_time_s, 0.5);
    QVERIFY(turned.velocity_spread_mps < 1e-4);  // turned, not moved
    // The bias 2 mrad/s off about y: the start's tilt off by about 1 mrad, its sign and size
    // those of the covariance's column for the bias.
    const Eigen::Vector3d bias_error(0, 0.002, 0);  // true − estimated
    const FirstFrameRest off = firstFrameRest(s, 0, 100, bias - bias_error);
    const Quaternion q_estimated = levelAttitude(off.level_force_imu_mps2, 0.0);
    const Quaternion q_true = levelAttitude(gravity_first, 0.0);
    const Eigen::AngleAxisd tilt(q_estimated.conjugate() * q_true);  // q_true = q̂ ⊗ Exp(δθ)
    const Eigen::Vector3d delta_theta = tilt.angle() * tilt.axis();
    const Eigen::Vector3d up = gravity_first.normalized();
    const Eigen::Vector3d expected = turned.mean_time_s * (bias_error - up.dot(bias_error) * up);
    IMUTRACE_COMPARE_NEAR((delta_theta - up.dot(delta_theta) * up - expected).norm(), 0.0, 0.1 * expected.norm(), 0);
    InitialUncertainty sigma;
    sigma.gyro_bias_radps = 0.002;
    sigma.rest_turned_for_s = turned.mean_time_s;
    const ErrorCovariance P = initialState(gravity_first, bias, 0.0, sigma).covariance;
    const Eigen::Matrix3d attitude_bias = P.block<3, 3>(kAtt, kGyroBias);
    IMUTRACE_COMPARE_NEAR(
        (attitude_bias - 0.5 * 0.002 * 0.002 * (Eigen::Matrix3d::Identity() - up * up.transpose())).norm(), 0.0, 1e-12,
        0);
  }
};

QTEST_APPLESS_MAIN(TestFilterAtRest)
#include "test_filter_at_rest.moc"
