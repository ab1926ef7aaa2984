// The smoother (Bierman's modified Bryson–Frazier form, block transitions, H and K kept in
// double precision) against a dense Rauch–Tung–Striebel smoother of the same linear problem: a tilted
// IMU at rest whose readings its state explains exactly, so every innovation is zero and the
// nominal never moves, with zero-velocity and along-path updates.
#include <QTest>

#include <Eigen/LU>

#include "imutrace/nav/filter.hpp"
#include "imutrace/nav/measurements.hpp"

using namespace imutrace;
using namespace imutrace::nav;

class TestSmoother : public QObject {
  Q_OBJECT
 private slots:
  void blockSmootherEqualsDenseRts() {
    FilterState x0;
    x0.nav.q_global_imu = Quaternion(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, -1).normalized()));
    x0.accel_bias_mps2 = {0.05, -0.02, 0.03};
    x0.gyro_bias_radps = {0.01, -0.004, 0.002};
    x0.gravity_mps2 = 9.8;
    const Eigen::Vector3d force = x0.nav.q_global_imu.conjugate() * Eigen::Vector3d(0, 0, 9.8) + x0.accel_bias_mps2;
    std::vector<InertialSample> samples;
    for (int k = 0; k < 60; ++k) samples.push_back({0.01 * k, force, x0.gyro_bias_radps});
    const Eigen::Vector3d d = Eigen::Vector3d(1, 0.2, 0).normalized();
    const auto observe = [&](std::size_t k, const FilterState& x) -> std::vector<Observation> {
      if (k % 20 == 5) return {zeroVelocity(x, 0.01)};
      if (k == 33) return {alongPath(x, d, 0.0, d.dot(x.nav.p_global_m), 0.002)};
      return {};
    };
    const ProcessNoise noise{0.002, 0.0002, 0.001, 0.0001};

    FilterProblem problem;
    problem.samples = &samples;
    problem.initial = x0;
    Eigen::Matrix<double, kErrorStates, 1> sigma0 = Eigen::Matrix<double, kErrorStates, 1>::Constant(0.01);
    sigma0.segment<3>(kAtt).setConstant(0.02);
    problem.initial_covariance = sigma0.cwiseAbs2().asDiagonal();
    problem.noise = [&](std::size_t) { return noise; };
    problem.observer = [&](std::size_t k, Update& u) {
      for (const Observation& o : observe(k, u.state())) u.apply(o);
    };
    problem.covariance_interval_s = 0;  // every sample an epoch: no interpolation to compare
    const FilterResult r = runFilter(problem);
    QVERIFY(!r.diverged && !r.cancelled);

    // Dense forward filter and RTS over the same transitions.
    const std::size_t n = samples.size();
    std::vector<ErrorCovariance> filtered(n), predicted(n), F(n);
    ErrorCovariance P = problem.initial_covariance;
    for (std::size_t k = 0; k < n; ++k) {
      if (k > 0)
        P = predicted[k] = F[k - 1] * filtered[k - 1] * F[k - 1].transpose() + [&] {
          ErrorCovariance Q = ErrorCovariance::Zero();
          Transition(x0.nav.q_global_imu, intervalMotion(samples[k - 1], samples[k], x0)).propagateCovariance(Q, noise);
          return Q;
        }();
      for (const Observation& o : observe(k, x0)) {
        const Eigen::MatrixXd H = o.H.topRows(o.rows);
        const Eigen::MatrixXd R = Eigen::VectorXd(o.sigma.head(o.rows).cwiseAbs2()).asDiagonal();
        const Eigen::MatrixXd P_dense = P;
        const Eigen::MatrixXd K = P_dense * H.transpose() * (H * P_dense * H.transpose() + R).inverse();
        const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(kErrorStates, kErrorStates) - K * H;
        P = I_KH * P_dense * I_KH.transpose() + K * R * K.transpose();
      }
      filtered[k] = P;
      F[k] = Transition(x0.nav.q_global_imu, intervalMotion(samples[k], samples[std::min(k + 1, n - 1)], x0)).dense();
    }
    ErrorCovariance smoothed = filtered[n - 1];
    double worst = 0;
    for (std::size_t k = n - 1; k-- > 0;) {
      const ErrorCovariance C = filtered[k] * F[k].transpose() * predicted[k + 1].inverse();
      smoothed = filtered[k] + C * (smoothed - predicted[k + 1]) * C.transpose();
      const Eigen::Matrix3d dense = smoothed.block<3, 3>(kPos, kPos);
      worst = std::max(worst, (r.position_covariance[k] - dense).cwiseAbs().maxCoeff() / dense.cwiseAbs().maxCoeff());
    }
    qInfo("smoothed position covariance against dense RTS: largest difference %.2g of the block", worst);
    // Rounding only (3·10⁻¹⁴): H and K kept in single precision gave 2·10⁻⁸ here.
    QVERIFY(worst < 1e-11);
    // And the smoother did something: at the first sample it knows more than the filter did.
    const double filtered_trace = filtered[0].block<3, 3>(kPos, kPos).trace();
    QVERIFY(r.position_covariance[0].trace() < 0.9 * filtered_trace);
  }
};

QTEST_GUILESS_MAIN(TestSmoother)
#include "test_smoother.moc"
