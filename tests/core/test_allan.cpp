// Allan deviation: closed forms for white noise and random walk, and the noise densities of a
// simulated 20-minute static recording recovered through its MetaBase export.
#include <QTest>
#include <random>

#include "imutrace/conventions.hpp"
#include "imutrace/io/noise_file.hpp"
#include "imutrace/sim/simulator.hpp"
#include "simulated_trial.hpp"
#include "test_support.hpp"

using namespace imutrace;

class TestAllan : public QObject {
  Q_OBJECT
 private slots:
  void whiteNoiseFallsAsOneOverRootTau() {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0.0, 2.0);
    std::vector<double> x(200000);
    for (double& v : x) v = noise(rng);
    const AllanCurve c = allanDeviation(x, 0.01);
    QVERIFY(c.tau_s.size() > 30);
    IMUTRACE_COMPARE_NEAR(c.tau_s.front(), 0.01, 1e-15, 0);
    for (std::size_t i = 0; i < c.tau_s.size() && c.tau_s[i] < 20; ++i) {
      IMUTRACE_COMPARE_NEAR(c.deviation[i], 2.0 * std::sqrt(0.01 / c.tau_s[i]), 0, 0.06);
    }
    const AllanTerms t = fitAllanTerms(c, 2000);
    IMUTRACE_COMPARE_NEAR(t.white_noise_density, 2.0 * std::sqrt(0.01), 0, 0.02);
  }

  void aRandomWalkRisesAsRootTauOverThree() {
    // x_k = K √T Σ w: σ(τ) = K √(τ/3) once τ spans many samples (at τ = mT the discrete walk
    // gives K² T (2m² + 1) / 6m, half of K² T at m = 1).
    std::mt19937_64 rng(5);
    std::normal_distribution<double> w(0.0, 1.0);
    const double k = 0.01, period = 0.1;
    std::vector<double> x(100000);
    double walk = 0;
    for (double& v : x) v = (walk += k * std::sqrt(period) * w(rng));
    const AllanCurve c = allanDeviation(x, period);
    for (std::size_t i = 0; i < c.tau_s.size() && c.tau_s[i] < 100; ++i) {
      if (c.tau_s[i] < 10 * period) continue;
      IMUTRACE_COMPARE_NEAR(c.deviation[i], k * std::sqrt(c.tau_s[i] / 3), 0, 0.15);
    }
  }

  void aSimulatedStaticRecordingGivesItsNoiseDensities() {
    const auto sim = sim::simulate("static", 11, {{"duration_s", 1200}});
    QVERIFY(sim.ok());
    const auto trial = imutrace::test::throughExport(*sim, "imutrace-test-allan");
    QVERIFY(trial.ok());
    const auto report = identifyNoise(*trial);
    QVERIFY(report.ok());
    const auto& p = sim->parameters;
    const double accel_n = p.at("accel_noise_ug_per_rthz") * 1e-6 * kStandardGravity_mps2;
    const double gyro_n = p.at("gyro_noise_dps_per_rthz") * kPi / 180;
    const double accel_k = p.at("accel_bias_walk_ug_per_rts") * 1e-6 * kStandardGravity_mps2;
    const double gyro_k = p.at("gyro_bias_walk_dps_per_rts") * kPi / 180;
    QCOMPARE(report->sensors.size(), std::size_t{2});
    QVERIFY(report->warnings.empty());
    for (const auto& s : report->sensors) {
      const bool accel = s.name == "accelerometer";
      for (int a = 0; a < 3; ++a) {
        IMUTRACE_COMPARE_NEAR(s.terms[a].white_noise_density, accel ? accel_n : gyro_n, 0, 0.10);
        // Twenty minutes hold only a few independent clusters at long τ: about ±25 % (1σ).
        IMUTRACE_COMPARE_NEAR(s.terms[a].rate_random_walk, accel ? accel_k : gyro_k, 0, 0.5);
      }
    }
    const auto json = toJson(*report);
    IMUTRACE_COMPARE_NEAR(json["filter_settings"]["gyro_noise_density_radps_per_rthz"].get<double>(), gyro_n, 0, 0.10);
    QVERIFY(curvesCsv(*report).starts_with("tau_s,accelerometer_x_mps2,"));
  }

  void aRecordingWithMotionIsFlagged() {
    const auto sim = sim::simulate("rail-straight", 2);
    const auto trial = imutrace::test::throughExport(*sim, "imutrace-test-allan-motion");
    QVERIFY(trial.ok());
    const auto report = identifyNoise(*trial);
    QCOMPARE(report->warnings.size(), std::size_t{1});
    QVERIFY(report->warnings.front().find("looks motionless") != std::string::npos);
  }

  void aShortRecordSaysWhatItCannotTell() {
    std::mt19937_64 rng(1);
    std::normal_distribution<double> noise(0.0, 1.0);
    std::vector<double> x(3000);
    for (double& v : x) v = noise(rng);
    const AllanTerms t = fitAllanTerms(allanDeviation(x, 0.01), 30);
    QCOMPARE(t.rate_random_walk, 0.0);
    QVERIFY(std::any_of(t.warnings.begin(), t.warnings.end(),
                        [](const auto& w) { return w.find("rate random walk") != std::string::npos; }));
  }
};

QTEST_GUILESS_MAIN(TestAllan)
#include "test_allan.moc"
