// Collisions: a half-sine pulse of known height and length (closed form), and the simulated
// pipe's landing against its truth.
#include <QTest>
#include <cmath>
#include <numbers>

#include "imutrace/conventions.hpp"
#include "imutrace/nav/kinetics.hpp"
#include "imutrace/nav/process.hpp"
#include "simulated_trial.hpp"
#include "simulation_figures.hpp"
#include "test_support.hpp"

using namespace imutrace;

namespace {

/// At rest for 2 s at 100 Hz, moving along x at 1 m/s, with a horizontal half-sine pulse of
/// `peak_mps2` over `length_s` from t = 1 s.
nav::Trajectory pulsed(double peak_mps2, double length_s) {
  nav::Trajectory t;
  for (int k = 0; k < 200; ++k) {
    const double time = 0.01 * k;
    const double u = (time - 1.0) / length_s;
    t.time_s.push_back(time);
    nav::NavState s;
    s.p_global_m = Eigen::Vector3d(time, 0, 0);
    t.states.push_back(s);
    const double pulse = u >= 0 && u <= 1 ? peak_mps2 * std::sin(std::numbers::pi * u) : 0.0;
    t.accel_global_mps2.push_back(Eigen::Vector3d(pulse, 0, 0));
  }
  return t;
}

}  // namespace

class TestKinetics : public QObject {
  Q_OBJECT
 private slots:
  void aPulseIsOneCollisionWithItsPeakLengthAndPlace() {
    // |a − g| = √(pulse² + g²): above 2 g where the pulse exceeds √3 g.
    const double g = 9.81, peak = 5 * g;
    const nav::Trajectory t = pulsed(peak, 0.1);
    const std::vector<Phase> phases = {{PhaseKind::Dynamic, 0.0, 2.0, false}};
    const PathSpec path{.direction_global = Eigen::Vector3d::UnitX(), .length_m = 3};
    const auto found = nav::collisionsOf(t, g, 2 * g, {}, phases, path);
    QCOMPARE(found.size(), std::size_t{1});
    const nav::Collision& c = found.front();
    QVERIFY(std::abs(c.peak_mps2 - std::hypot(peak, g)) < 1e-9);  // a sample lies on the crest
    QVERIFY(std::abs(c.time_s - 1.05) < 1e-9);
    QVERIFY(std::abs(*c.along_path_m - 1.05) < 1e-9);
    // Above √3 g of 5 g: the sine's middle, 1 − 2·asin(√3/5)/π of its length, from its first
    // sample to its last (so up to a sample short at each end).
    const double above_s = 0.1 * (1 - 2 * std::asin(std::sqrt(3.0) / 5) / std::numbers::pi);
    const double span_s = c.end_s - c.start_s;
    QVERIFY2(span_s <= above_s && span_s >= above_s - 0.02, qPrintable(QString::number(span_s)));
    QCOMPARE(*c.phase, PhaseKind::Dynamic);
    QVERIFY(!c.clipped);
    QVERIFY(nav::collisionsOf(t, g, 2 * g, {105}, phases, path).front().clipped);
    QVERIFY(nav::collisionsOf(t, g, 6 * g, {}, phases, std::nullopt).empty());
    QVERIFY(!nav::collisionsOf(t, g, 2 * g, {}, {}, std::nullopt).front().along_path_m);
    // A run that lasts to the last sample is closed there.
    nav::Trajectory cut = t;
    cut.time_s.resize(106);
    cut.states.resize(106);
    cut.accel_global_mps2.resize(106);
    const auto last = nav::collisionsOf(cut, g, 2 * g, {}, phases, path);
    QCOMPARE(last.size(), std::size_t{1});
    QCOMPARE(last.front().end_s, cut.time_s.back());
    QVERIFY(std::abs(last.front().time_s - 1.05) < 1e-9);
  }

  void theSpeedProfileIsTheForwardSpeedPerBinOfDistance() {
    // Out at 2 m/s for 0.5 s, back at 1 m/s: the profile is the way out's, bin by bin, to 1 m.
    nav::Trajectory t;
    for (int k = 0; k <= 150; ++k) {
      const double time = 0.01 * k;
      nav::NavState s;
      s.v_global_mps = Eigen::Vector3d(time <= 0.5 ? 2.0 : -1.0, 0, 0);
      s.p_global_m = Eigen::Vector3d(time <= 0.5 ? 2 * time : 1 - (time - 0.5), 0.3, 0);
      t.time_s.push_back(time);
      t.states.push_back(s);
      t.accel_global_mps2.push_back(Eigen::Vector3d::Zero());
    }
    const PathSpec path{.direction_global = Eigen::Vector3d::UnitX(), .length_m = 1};
    const auto profile = nav::forwardSpeedProfile(t, path, 0.0, 1.5);
    QCOMPARE(profile.size(), std::size_t{21});  // the last sample, at 1 m, opens bin 20
    for (const double v : profile) QCOMPARE(v, 2.0);
    QVERIFY(nav::forwardSpeedProfile(t, path, 0.6, 1.5).empty());  // only the way back
  }

  void thePipesLandingIsAClippedCollisionWhereTheTruthLands() {
    auto run = test::simulatedRun("pipe", 1, {}, "imutrace-test-kinetics");
    QVERIFY(run.ok());
    const auto r = nav::processTrial(run->trial, run->file, *nav::settingsForTrial(run->file));
    QVERIFY(r.ok());
    const double landing_s = test::eventTime(run->truth, "landing"), rest_s = test::eventTime(run->truth, "rest");
    const auto landing = std::find_if(r->collisions.begin(), r->collisions.end(),
                                      [](const nav::Collision& c) { return c.phase == PhaseKind::Impact; });
    QVERIFY(landing != r->collisions.end());
    qInfo("landing at %.3f s (the truth's %.3f to %.3f s), %.1f g, %s", landing->time_s, landing_s, rest_s,
          landing->peak_mps2 / kStandardGravity_mps2, landing->clipped ? "clipped" : "not clipped");
    QVERIFY(landing->time_s >= landing_s - 0.01 && landing->time_s <= rest_s + 0.01);
    QVERIFY(landing->clipped);  // the simulated landing is beyond the accelerometer's ±4 g
    QVERIFY(landing->peak_mps2 > 3.5 * kStandardGravity_mps2);
  }
};

QTEST_GUILESS_MAIN(TestKinetics)
#include "test_kinetics.moc"
