// Pins every statement of core/include/imutrace/conventions.hpp.
#include <QTest>
#include <cmath>

#include "imutrace/conventions.hpp"
#include "imutrace/trial.hpp"
#include "imutrace/units.hpp"
#include "test_support.hpp"

using namespace imutrace;

class TestConventions : public QObject {
  Q_OBJECT
 private slots:
  void quaternionIsScalarFirstWhenWritten() {
    const Quaternion q = quaternionFromWxyz(0.1, 0.2, 0.3, 0.4);
    QCOMPARE(q.w(), 0.1);
    QCOMPARE(q.x(), 0.2);
    const Eigen::Vector4d wxyz = toWxyz(q);
    QCOMPARE(wxyz[0], 0.1);
    QCOMPARE(wxyz[3], 0.4);
    // The trap: Eigen's storage is (x, y, z, w).
    QCOMPARE(q.coeffs()[0], 0.2);
    QCOMPARE(q.coeffs()[3], 0.1);
  }

  void qGlobalImuMapsImuVectorsIntoTheGlobalFrame() {
    // The IMU yawed +90° about global Z: its x axis points along global y.
    const Quaternion q_global_imu(Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()));
    const Eigen::Vector3d v_global = q_global_imu * Eigen::Vector3d::UnitX();
    IMUTRACE_COMPARE_NEAR(v_global.y(), 1.0, 1e-15, 0);
    IMUTRACE_COMPARE_NEAR(v_global.x(), 0.0, 1e-15, 0);
  }

  void rotationMatrixElement32IsTwoQ2Q3PlusQ0Q1() {
    // Thesis eq. 4-23 prints 2(q2q3 − q0q1); for a Hamilton quaternion it is 2(q2q3 + q0q1).
    const Quaternion q = quaternionFromWxyz(0.8, 0.2, -0.3, 0.4).normalized();
    const Eigen::Matrix3d r = q.toRotationMatrix();
    IMUTRACE_COMPARE_NEAR(r(2, 1), 2 * (q.y() * q.z() + q.w() * q.x()), 1e-15, 0);
  }

  void chainsComposeTargetFirst() {
    const Quaternion q_a_b(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
    const Quaternion q_b_c(Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitY()));
    const Quaternion q_a_c = q_a_b * q_b_c;
    const Eigen::Vector3d v_c(0.3, -1.2, 2.0);
    const Eigen::Vector3d direct = q_a_c * v_c;
    const Eigen::Vector3d stepwise = q_a_b * (q_b_c * v_c);
    IMUTRACE_COMPARE_NEAR((direct - stepwise).norm(), 0.0, 1e-14, 0);
  }

  void bodyRateKinematicsIntegrateToTheKnownRotation() {
    // q̇ = ½ q ⊗ (0, ω_imu): integrating a constant body rate gives exp(ω t) applied on the right.
    const Eigen::Vector3d omega_imu(0.4, -0.2, 1.1);  // rad/s
    const Quaternion q0(Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()));
    Quaternion q = q0;
    const double dt = 1e-4;
    const int steps = 20000;  // 2 s
    for (int i = 0; i < steps; ++i) {
      const Quaternion omega(0, omega_imu.x(), omega_imu.y(), omega_imu.z());
      Quaternion dq = q * omega;
      q.coeffs() += 0.5 * dt * dq.coeffs();
      q.normalize();
    }
    const double t = dt * steps;
    const Quaternion expected = q0 * Quaternion(Eigen::AngleAxisd(omega_imu.norm() * t, omega_imu.normalized()));
    IMUTRACE_COMPARE_NEAR(q.angularDistance(expected), 0.0, 1e-6, 0);
  }

  void globalFrameIsZUp() {
    const Eigen::Vector3d g = gravity_global_mps2(9.81);
    QCOMPARE(g.z(), -9.81);
    QCOMPARE(g.head<2>().norm(), 0.0);
    // Right-handed: x × y = z.
    QCOMPARE(Eigen::Vector3d::UnitX().cross(Eigen::Vector3d::UnitY()), Eigen::Vector3d::UnitZ());
  }

  void unitsBecomeSi() {
    IMUTRACE_COMPARE_NEAR(unitConversion("g")->scale, 9.80665, 0, 1e-15);
    IMUTRACE_COMPARE_NEAR(unitConversion("deg/s")->scale, kPi / 180, 0, 1e-15);
    IMUTRACE_COMPARE_NEAR(unitConversion("uT")->scale, 1e-6, 0, 1e-15);
    IMUTRACE_COMPARE_NEAR(unitConversion("\xC2\xB5T")->scale, 1e-6, 0, 1e-15);
    IMUTRACE_COMPARE_NEAR(unitConversion("C")->offset, 273.15, 0, 1e-15);
    QVERIFY(!unitConversion("furlong"));
  }

  void timeZeroIsTheFirstAccelerometerRow() {
    SensorStream accel, gyro;
    accel.kind = SensorKind::Accelerometer, accel.name = "accelerometer", accel.channel_names = {"x", "y", "z"};
    gyro.kind = SensorKind::Gyroscope, gyro.name = "gyroscope", gyro.channel_names = {"x", "y", "z"};
    for (int i = 0; i < 200; ++i) {
      accel.raw_epoch_s.push_back(1000.0 + 0.01 * i);
      gyro.raw_epoch_s.push_back(999.99 + 0.01 * i);  // the gyroscope file starts 10 ms earlier
      for (int c = 0; c < 3; ++c) accel.values.push_back(0), gyro.values.push_back(0);
    }
    auto trial = assembleTrial("t", {gyro, accel});
    QVERIFY(trial.ok());
    QCOMPARE(trial->origin_epoch_s, 1000.0);
    IMUTRACE_COMPARE_NEAR(trial->find(SensorKind::Accelerometer)->time_s.front(), 0.0, 1e-9, 0);
    IMUTRACE_COMPARE_NEAR(trial->find(SensorKind::Gyroscope)->time_s.front(), -0.01, 1e-9, 0);
  }
};

QTEST_GUILESS_MAIN(TestConventions)
#include "test_conventions.moc"
