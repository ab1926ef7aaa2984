// Where the filter linearises the accelerometer's bias: its first estimate along the IMU axes
// that have not turned, the current estimate along those that have and along gravity
// (bias_linearisation.hpp), against turns whose swept axes are known.
#include <QTest>

#include "imutrace/nav/bias_linearisation.hpp"

using namespace imutrace;
using namespace imutrace::nav;

namespace {

const Eigen::Vector3d kFirst(0.1, -0.2, 0.3);
const Eigen::Vector3d kLearnt(0.4, 0.5, -0.6);  // what the updates have since moved it by

/// Turns at `rate` for `turning_s`, then holds still for as long, at 100 Hz.
BiasLinearisation afterTurning(const Eigen::Vector3d& rate_imu_radps, double turning_s) {
  BiasLinearisation b(kFirst);
  for (double t = 0; t < turning_s; t += 0.01) b.turn(rate_imu_radps, 0.01);
  for (double t = 0; t < turning_s; t += 0.01) b.turn(Eigen::Vector3d::Zero(), 0.01);
  return b;
}

}  // namespace

class TestBiasLinearisation : public QObject {
  Q_OBJECT
 private slots:
  void aStillImuKeepsTheFirstEstimateAcrossGravity() {
    const BiasLinearisation b(kFirst);
    const Quaternion level = Quaternion::Identity();  // gravity along the IMU's z
    const Eigen::Vector3d at = b.at(kFirst + kLearnt, level);
    QCOMPARE(at.x(), kFirst.x());
    QCOMPARE(at.y(), kFirst.y());
    QCOMPARE(at.z(), kFirst.z() + kLearnt.z());  // along gravity: the current estimate
    // Tilted by 90° about x, gravity lies along the IMU's −y (the up direction is +y).
    const Quaternion on_its_side(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()));
    const Eigen::Vector3d side = b.at(kFirst + kLearnt, on_its_side);
    QVERIFY(std::abs(side.x() - kFirst.x()) < 1e-12);
    QVERIFY(std::abs(side.y() - (kFirst.y() + kLearnt.y())) < 1e-12);
    QVERIFY(std::abs(side.z() - kFirst.z()) < 1e-12);
  }

  void aRollAboutXTurnsYAndZButNotX() {
    // 0.5 rad about x in 1 s: the IMU's y and z axes sweep, its x axis stays put.
    const BiasLinearisation b = afterTurning(Eigen::Vector3d(0.5, 0, 0), 1.0);
    const Eigen::Matrix3d& w = b.turned();
    qInfo("turned weights after 0.5 rad about x: x %.4f, y %.4f, z %.4f", w(0, 0), w(1, 1), w(2, 2));
    QVERIFY(w(0, 0) < 1e-9);
    QVERIFY(w(1, 1) > 0.99 && w(2, 2) > 0.99);
    const Eigen::Vector3d at = b.at(kFirst + kLearnt, Quaternion::Identity());
    QVERIFY(std::abs(at.x() - kFirst.x()) < 1e-9);
    QVERIFY(std::abs(at.y() - (kFirst.y() + kLearnt.y())) < 0.01 * std::abs(kLearnt.y()));
  }

  void aTurnCountsInProportionToHowFarAndHowLong() {
    // ∫ (R − I)ᵀ(R − I) dt of a rate ω for T then held for T is about ω²T³/3 + ω²T³ per swept
    // axis (|R − I| ≈ angle), half turned at 5e-4 rad²·s: 0.02 rad/s for 1 s sweeps 5.3e-4.
    const double w_half = afterTurning(Eigen::Vector3d(0, 0, 0.02), 1.0).turned()(0, 0);
    const double w_small = afterTurning(Eigen::Vector3d(0, 0, 0.002), 1.0).turned()(0, 0);
    qInfo("turned weight of x after 0.02 and 0.002 rad/s about z for 1 s: %.3f, %.4f", w_half, w_small);
    QVERIFY(w_half > 0.4 && w_half < 0.6);
    QVERIFY(w_small < 0.02);
  }
};

QTEST_APPLESS_MAIN(TestBiasLinearisation)
#include "test_bias_linearisation.moc"
