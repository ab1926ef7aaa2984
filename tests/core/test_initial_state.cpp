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
    const Eigen::Vector3d b(0.25, -0.1, 0.22);
    Eigen::Matrix3d S;  // and a matrix error (scale, misalignment) of a few per mille
    S << 0.004, -0.002, 0.003, 0.001, -0.005, 0.002, -0.003, 0.002, 0.006;
    // The reading at rest: (I + S)(f − b) is the truth's.
    const Eigen::Vector3d f =
        (Eigen::Matrix3d::Identity() + S).inverse() * (q_true.conjugate() * Eigen::Vector3d(0, 0, g)) + b;
    InitialUncertainty sigma;
    sigma.accel_bias_mps2 = 0.3;
    sigma.yaw_rad = 0.1;
    const InitialState start = initialState(f, Eigen::Vector3d::Zero(), 0.0, sigma);
    const FilterState& x = start.state;
    QCOMPARE(x.gravity_mps2, f.norm());
    // The start explains the rest: its attitude turns f̄ onto the vertical.
    QVERIFY(((x.nav.q_global_imu * f).normalized() - Eigen::Vector3d::UnitZ()).norm() < 1e-12);

    // Its error against the truth (the truth's yaw taken as the start's) is T z for z = (b, S):
    // both act at rest as the bias b − S f̄.
    FilterState truth = x;
    const Eigen::Vector3d u = f.normalized();
    truth.accel_bias_mps2 = b;
    truth.accel_matrix_error = S;
    const Eigen::Vector3d b_at_rest = b - S * f;
    truth.gravity_mps2 = g;
    Quaternion q_level = q_true;  // the truth turned about the vertical onto the start's heading
    const Eigen::Vector3d heading_true = q_true * Eigen::Vector3d::UnitX(),
                          heading_start = x.nav.q_global_imu * Eigen::Vector3d::UnitX();
    const double turn =
        std::atan2(heading_start.y(), heading_start.x()) - std::atan2(heading_true.y(), heading_true.x());
    q_level = Quaternion(Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ())) * q_true;
    truth.nav.q_global_imu = q_level;
    const ErrorVector e = difference(truth, x);
    const Eigen::Vector3d tilt_predicted = skew(f) * b_at_rest / f.squaredNorm();
    const Eigen::Vector3d tilt = e.segment<3>(kAtt) - u * u.dot(e.segment<3>(kAtt));  // the yaw is free
    // First order: within |b|/g (3 %) of it.
    QVERIFY2((tilt - tilt_predicted).norm() < b_at_rest.norm() / g * tilt_predicted.norm(),
             qPrintable(QString("tilt error %1 rad, predicted %2").arg(tilt.norm()).arg(tilt_predicted.norm())));
    // |f̄| = g + ûᵀb + |b⊥|²/2g + …: first order, so to within the second.
    QVERIFY(std::abs(e[kGravity] + u.dot(b_at_rest)) < b_at_rest.squaredNorm() / g);
    QVERIFY(std::abs(u.dot(b_at_rest)) > 3 * b_at_rest.squaredNorm() / g);  // and the first order matters
    // The covariance says so: the start's error predicted from (b, S) by P's own regression.
    InitialUncertainty with_matrix = sigma;
    with_matrix.accel_matrix = 0.006;
    const ErrorCovariance P_m = initialState(f, Eigen::Vector3d::Zero(), 0.0, with_matrix).covariance;
    ErrorVector z = ErrorVector::Zero();
    z.segment<3>(kAccelBias) = b;
    Eigen::Map<Eigen::Matrix3d>(z.data() + kAccelMatrix) = S;
    const Eigen::Matrix<double, 12, 12> P_zz = [&] {
      Eigen::Matrix<double, 12, 12> m;
      m << P_m.block<3, 3>(kAccelBias, kAccelBias), P_m.block<3, 9>(kAccelBias, kAccelMatrix),
          P_m.block<9, 3>(kAccelMatrix, kAccelBias), P_m.block<9, 9>(kAccelMatrix, kAccelMatrix);
      return m;
    }();
    Eigen::Matrix<double, 4, 12> P_ez;  // tilt and gravity against (b, S)
    P_ez << P_m.block<3, 3>(kAtt, kAccelBias), P_m.block<3, 9>(kAtt, kAccelMatrix),
        P_m.block<1, 3>(kGravity, kAccelBias), P_m.block<1, 9>(kGravity, kAccelMatrix);
    Eigen::Matrix<double, 12, 1> zz;
    zz << b, Eigen::Map<const Eigen::Matrix<double, 9, 1>>(S.data());
    const Eigen::Vector4d regressed = P_ez * P_zz.ldlt().solve(zz);
    QVERIFY((regressed.head<3>() - tilt_predicted).norm() < 1e-9);
    QVERIFY(std::abs(regressed[3] + u.dot(b_at_rest)) < 1e-9);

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

  void aKnownGravityTellsTheBiasAlongIt() {
    // Level, with 0.5 m/s² of bias along gravity: |f̄| = 9.306 against the Earth's 9.806 ± 0.02.
    const Eigen::Vector3d f(0.1, -0.05, 9.306);
    InitialUncertainty sigma;
    sigma.accel_bias_mps2 = 0.3;
    sigma.accel_matrix = 0.006;
    sigma.yaw_rad = 0.1;
    const InitialState start = initialState(f, Eigen::Vector3d::Zero(), 0.0, sigma, KnownGravity{9.806, 0.02});
    const FilterState& x = start.state;
    // The closed form of one scalar measurement: the bias seen along gravity has the variance of
    // the bias and of the matrix's column sums, s² = σ_b² + |f̄|² σ_S².
    const double s2 = 0.09 + f.squaredNorm() * 0.006 * 0.006, gain = s2 / (s2 + 0.02 * 0.02);
    const double excess = f.norm() - 9.806;
    const Eigen::Vector3d force = (Eigen::Matrix3d::Identity() + x.accel_matrix_error) * (f - x.accel_bias_mps2);
    // To first order: the matrix's share (3 % of it) acts on the corrected force, 5 % smaller.
    QVERIFY(std::abs(x.gravity_mps2 - (9.806 + (1 - gain) * excess)) < 1e-3);
    QCOMPARE(x.gravity_mps2, force.norm());
    // The start explains the rest: its attitude turns the corrected force onto the vertical.
    QVERIFY(((x.nav.q_global_imu * force).normalized() - Eigen::Vector3d::UnitZ()).norm() < 1e-12);
    // Its σ as the measurement leaves it, within 2 % (the map relinearised at the corrected force).
    const double gravity_sigma = std::sqrt(s2 * 0.0004 / (s2 + 0.0004));
    QVERIFY(std::abs(std::sqrt(start.covariance(kGravity, kGravity)) / gravity_sigma - 1) < 0.02);
    // Across gravity nothing is learnt: the bias there keeps its σ and the tilt with it.
    const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(f).normalized().cross(f).normalized();
    QVERIFY(std::abs(std::sqrt(across.dot(start.covariance.block<3, 3>(kAccelBias, kAccelBias) * across)) - 0.3) <
            1e-3);
  }
  void aStartLinearisedAtTheTrueSensorErrorsIsTheTruth() {
    // A later run starts from sensor errors learnt earlier: at the truth's (with gravity known
    // exactly), the rest's reading tells nothing new, and the start is the truth up to its yaw.
    const Quaternion q_true(Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 2, 0).normalized()));
    const double g = 9.806;
    SensorErrorEstimate truth;
    truth.accel_bias_mps2 << 0.25, -0.1, 0.22;
    truth.accel_matrix_error << 0.004, -0.002, 0.003, 0.001, -0.005, 0.002, -0.003, 0.002, 0.006;
    truth.gyro_matrix_error << 0.003, 0.001, 0, -0.001, -0.002, 0, 0, 0.002, 0.001;
    const Eigen::Vector3d f = (Eigen::Matrix3d::Identity() + truth.accel_matrix_error).inverse() *
                                  (q_true.conjugate() * Eigen::Vector3d(0, 0, g)) +
                              truth.accel_bias_mps2;
    InitialUncertainty sigma;
    sigma.accel_bias_mps2 = 0.3;
    sigma.accel_matrix = 0.006;
    sigma.gyro_matrix = 0.005;
    sigma.yaw_rad = 0.1;
    const InitialState start = initialState(f, Eigen::Vector3d::Zero(), 0.0, sigma, KnownGravity{g, 0.02}, truth);
    const FilterState& x = start.state;
    QVERIFY((x.accel_bias_mps2 - truth.accel_bias_mps2).norm() < 1e-12);
    QVERIFY((x.accel_matrix_error - truth.accel_matrix_error).norm() < 1e-12);
    QVERIFY((x.gyro_matrix_error - truth.gyro_matrix_error).norm() < 1e-15);
    QVERIFY(std::abs(x.gravity_mps2 - g) < 1e-12);
    // Levelled: the truth's tilt (its yaw aside), where the rest at no sensor errors is 36 mrad off.
    const Eigen::Vector3d up_true = q_true.conjugate() * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d up = x.nav.q_global_imu.conjugate() * Eigen::Vector3d::UnitZ();
    QVERIFY((up - up_true).norm() < 1e-12);
    const Eigen::Vector3d up_unlinearised =
        initialState(f, Eigen::Vector3d::Zero(), 0.0, sigma).state.nav.q_global_imu.conjugate() *
        Eigen::Vector3d::UnitZ();
    QVERIFY((up_unlinearised - up_true).norm() > 0.02);
  }
};

QTEST_GUILESS_MAIN(TestInitialState)
#include "test_initial_state.moc"
