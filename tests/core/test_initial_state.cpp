// The filter's start from a static phase, against the closed case of a tilted device with a
// known accelerometer bias: the error of the levelled start is exactly what the covariance says
// it is correlated with.
#include <QTest>

#include "imutrace/nav/initial_state.hpp"
#include "imutrace/units.hpp"

using namespace imutrace;
using namespace imutrace::nav;

class TestInitialState : public QObject {
  Q_OBJECT
 private slots:
  void aBiasIsATiltAndADifferenceInGravity() {
    // The truth: tilted by 0.2 rad, gravity 9.79 m/s², a bias of 0.3 m/s² (an uncalibrated
    // BMI160's) in no particular direction.
    const Quaternion q_true(Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 2, 0).normalized()));
    const double g = 9.79;
    const Eigen::Vector3d b(0.25, -0.1, 0.12);
    const Eigen::Vector3d f = q_true.conjugate() * Eigen::Vector3d(0, 0, g) + b;
    InitialUncertainty sigma;
    sigma.accel_bias_mps2 = 0.3;
    sigma.yaw_rad = 0.1;
    const InitialState start = initialState(f, Eigen::Vector3d::Zero(), 0.0, sigma);
    const FilterState& x = start.state;
    QCOMPARE(x.gravity_mps2, f.norm());
    // The start explains the rest: its attitude turns f̄ onto the vertical.
    QVERIFY(((x.nav.q_global_imu * f).normalized() - Eigen::Vector3d::UnitZ()).norm() < 1e-12);

    // Its error against the truth (the truth's yaw taken as the start's) is T z for z = b.
    FilterState truth = x;
    const Eigen::Vector3d u = f.normalized();
    truth.accel_bias_mps2 = b;
    truth.gravity_mps2 = g;
    Quaternion q_level = q_true;  // the truth turned about the vertical onto the start's heading
    const Eigen::Vector3d heading_true = q_true * Eigen::Vector3d::UnitX(),
                          heading_start = x.nav.q_global_imu * Eigen::Vector3d::UnitX();
    const double turn =
        std::atan2(heading_start.y(), heading_start.x()) - std::atan2(heading_true.y(), heading_true.x());
    q_level = Quaternion(Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ())) * q_true;
    truth.nav.q_global_imu = q_level;
    const ErrorVector e = difference(truth, x);
    const Eigen::Vector3d tilt_predicted = skew(f) * b / f.squaredNorm();
    const Eigen::Vector3d tilt = e.segment<3>(kAtt) - u * u.dot(e.segment<3>(kAtt));  // the yaw is free
    QVERIFY2((tilt - tilt_predicted).norm() < 0.01 * tilt_predicted.norm(),
             qPrintable(QString("tilt error %1 rad, predicted %2").arg(tilt.norm()).arg(tilt_predicted.norm())));
    // |f̄| = g + ûᵀb + |b⊥|²/2g + …: first order, so to within the second.
    QVERIFY(std::abs(e[kGravity] + u.dot(b)) < b.squaredNorm() / g);
    QVERIFY(std::abs(u.dot(b)) > 3 * b.squaredNorm() / g);  // and the first order matters

    // The covariance: a tilt as uncertain as the bias across gravity (σ_b/g), carried by it
    // exactly (correlation −1 or +1), and gravity as uncertain as the bias along it.
    const ErrorCovariance& P = start.covariance;
    const Eigen::Vector3d across = u.unitOrthogonal();
    const Eigen::Vector3d tilt_axis = u.cross(across);  // a bias along `across` tilts about it
    const double var_tilt = tilt_axis.dot(P.block<3, 3>(kAtt, kAtt) * tilt_axis);
    const double var_bias = across.dot(P.block<3, 3>(kAccelBias, kAccelBias) * across);
    const double cov = tilt_axis.dot(P.block<3, 3>(kAtt, kAccelBias) * across);
    QVERIFY(std::abs(std::sqrt(var_tilt) - 0.3 / f.norm()) < 1e-12);
    QVERIFY(std::abs(std::abs(cov) / std::sqrt(var_tilt * var_bias) - 1) < 1e-12);
    QVERIFY(std::abs(std::sqrt(P(kGravity, kGravity)) - 0.3) < 1e-12);
    QVERIFY(std::abs(u.dot(P.block<3, 3>(kAtt, kAtt) * u) - 0.01) < 1e-12);  // the yaw's σ²
  }
};

QTEST_GUILESS_MAIN(TestInitialState)
#include "test_initial_state.moc"
