// Where the filter linearises the accelerometer's bias: its first estimate along the IMU axes
// that have not turned, the current estimate along those that have and along gravity
// (bias_linearisation.hpp), against turns whose swept axes are known.
#include <Eigen/Eigenvalues>
#include <QTest>
#include <cmath>
#include <random>

#include "imutrace/nav/bias_linearisation.hpp"

using namespace imutrace;
using namespace imutrace::nav;

namespace {

const Eigen::Vector3d kFirst(0.1, -0.2, 0.3);
const Eigen::Vector3d kLearnt(0.4, 0.5, -0.6);  // what the updates have since moved it by

/// A 10 ms interval turning at a constant rate (IMU frame).
IntervalMotion interval(const Eigen::Vector3d& rate_imu_radps) {
  IntervalMotion m;
  m.h_s = 0.01;
  m.mean_rate_imu_radps = rate_imu_radps;
  m.q_start_end = rotationFromVector(m.h_s * rate_imu_radps);
  return m;
}

/// Turns at `rate` for `turning_s`, then holds still for as long.
BiasLinearisation afterTurning(const Eigen::Vector3d& rate_imu_radps, double turning_s) {
  BiasLinearisation b(kFirst);
  for (double t = 0; t < turning_s; t += 0.01) b.turn(interval(rate_imu_radps));
  for (double t = 0; t < turning_s; t += 0.01) b.turn(interval(Eigen::Vector3d::Zero()));
  return b;
}

/// The weights of a sweep, as the linearisation point takes them (half turned at 5e-4 rad²·s).
Eigen::Matrix3d weightsOf(const Eigen::Matrix3d& swept) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> axes(swept);
  Eigen::Matrix3d w = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i) {
    const double l = std::max(0.0, axes.eigenvalues()[i]);
    w += l / (l + 5e-4) * axes.eigenvectors().col(i) * axes.eigenvectors().col(i).transpose();
  }
  return w;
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
    const Quaternion on_its_side(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()));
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

  void turnsComposeInTheImuFrame() {
    // 0.5 rad about z, then 0.5 rad about the IMU's x as it then lies: the turn since the start is
    // Rz·Rx (rates in the IMU frame compose on the right), whose sweep differs from Rx·Rz's.
    BiasLinearisation b(kFirst);
    Eigen::Matrix3d swept = Eigen::Matrix3d::Zero();
    const auto add = [&](const Eigen::Matrix3d& R) {
      swept += 0.01 * (R - Eigen::Matrix3d::Identity()).transpose() * (R - Eigen::Matrix3d::Identity());
    };
    for (int k = 1; k <= 100; ++k) {
      b.turn(interval({0, 0, 0.5}));
      add(Eigen::AngleAxisd(0.005 * k, Eigen::Vector3d::UnitZ()).toRotationMatrix());
    }
    for (int k = 1; k <= 100; ++k) {
      b.turn(interval({0.5, 0, 0}));
      add((Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(0.005 * k, Eigen::Vector3d::UnitX()))
              .toRotationMatrix());
    }
    const double error = (b.turned() - weightsOf(swept)).cwiseAbs().maxCoeff();
    qInfo("turned weights against Rz·Rx's sweep: largest difference %.2e", error);
    QVERIFY(error < 1e-9);
  }

  void aLongRestsNoiseIsNoTurn() {
    // Ten minutes of a still gyroscope's noise (1.4e-4 rad/s/√Hz at 100 Hz) and a bias error of
    // 1e-4 rad/s: summed as turns, they would count as turned after about three minutes.
    std::mt19937 rng(3);
    std::normal_distribution<double> unit(0.0, 1.0);
    BiasLinearisation b(kFirst);
    for (int k = 0; k < 60000; ++k) {
      const Eigen::Vector3d noise = 1.4e-3 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
      b.turn(interval(noise + Eigen::Vector3d(1e-4, 0, 0)));
    }
    qInfo("turned weights after a 10 min rest: largest %.2e", b.turned().cwiseAbs().maxCoeff());
    QVERIFY(b.turned().cwiseAbs().maxCoeff() < 1e-6);
  }

  void aTurnCountsInProportionToHowFarAndHowLong() {
    // ∫ (R − I)ᵀ(R − I) dt of a rate ω for T then held for T is about ω²T³/3 + ω²T³ per swept
    // axis (|R − I| ≈ angle), half turned at 5e-4 rad²·s: 0.02 rad/s for 1 s sweeps 5.3e-4, and
    // 0.1 rad/s for 1 s 1.3e-2; 0.005 rad/s is under what counts as turning.
    const double w_half = afterTurning(Eigen::Vector3d(0, 0, 0.02), 1.0).turned()(0, 0);
    const double w_most = afterTurning(Eigen::Vector3d(0, 0, 0.1), 1.0).turned()(0, 0);
    const double w_none = afterTurning(Eigen::Vector3d(0, 0, 0.005), 1.0).turned()(0, 0);
    qInfo("turned weight of x after 0.02, 0.1 and 0.005 rad/s about z for 1 s: %.3f, %.3f, %.3f", w_half, w_most,
          w_none);
    QVERIFY(w_half > 0.45 && w_half < 0.55);
    QVERIFY(w_most > 0.95 && w_most < 0.97);
    QCOMPARE(w_none, 0.0);
  }
};

QTEST_APPLESS_MAIN(TestBiasLinearisation)
#include "test_bias_linearisation.moc"
