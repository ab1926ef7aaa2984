// The filter's Jacobians against finite differences: the transition of the error state (through
// the real strapdown step) and every measurement, at a state far from identity.
#include <QTest>

#include "imutrace/nav/error_state.hpp"
#include "imutrace/nav/measurements.hpp"

using namespace imutrace;
using namespace imutrace::nav;

namespace {

FilterState someState() {
  FilterState x;
  x.nav.q_global_imu = Quaternion(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()));
  x.nav.p_global_m = {0.3, 1.2, -0.05};
  x.nav.v_global_mps = {0.4, 2.5, -0.3};
  x.accel_bias_mps2 = {0.02, -0.01, 0.03};
  x.gyro_bias_radps = {0.001, 0.002, -0.003};
  x.gyro_scale = {0.001, -0.002, 0.0005};
  return x;
}

ErrorVector unit(int i, double size) {
  ErrorVector e = ErrorVector::Zero();
  e[i] = size;
  return e;
}

/// Largest difference between H and the central differences of h, relative to H's scale.
double jacobianError(const std::function<Observation(const FilterState&)>& h, const FilterState& x) {
  const Observation o = h(x);
  double worst = 0, scale = 1e-12;
  for (int i = 0; i < kErrorStates; ++i) {
    const double step = 1e-6;
    const Eigen::Vector3d numeric =
        (h(inject(x, unit(i, step))).predicted - h(inject(x, unit(i, -step))).predicted) / (2 * step);
    for (int r = 0; r < o.rows; ++r) {
      worst = std::max(worst, std::abs(numeric[r] - o.H(r, i)));
      scale = std::max(scale, std::abs(o.H(r, i)));
    }
  }
  return worst / scale;
}

}  // namespace

class TestMeasurements : public QObject {
  Q_OBJECT
 private slots:
  void measurementJacobiansMatchFiniteDifferences() {
    const FilterState x = someState();
    const Eigen::Vector3d d = Eigen::Vector3d(0.2, 1, 0.1).normalized();
    QVERIFY(jacobianError([](const FilterState& s) { return zeroVelocity(s, 0.01); }, x) < 1e-7);
    QVERIFY(jacobianError([](const FilterState& s) { return zeroRate(s, Eigen::Vector3d::Zero(), 0.01); }, x) < 1e-7);
    QVERIFY(jacobianError([&](const FilterState& s) { return alongPath(s, d, 0.013, 1.0, 0.01); }, x) < 1e-7);
    QVERIFY(jacobianError([&](const FilterState& s) { return onAxis(s, d, 0.01); }, x) < 1e-7);
    // The wall: only near or beyond the radius (the state is 0.3 m off the axis, σ 1 cm).
    const ErrorCovariance P = 1e-4 * ErrorCovariance::Identity();
    QVERIFY(pipeWall(x, P, d, 1.0) == std::nullopt);
    QVERIFY(jacobianError([&](const FilterState& s) { return *pipeWall(s, P, d, 0.01); }, x) < 1e-7);
  }

  void onAxisMeasuresTheTwoComponentsAcross() {
    FilterState x = someState();
    const Eigen::Vector3d d = Eigen::Vector3d::UnitX();
    x.nav.p_global_m = {0.7, 0.03, -0.04};
    const Observation o = onAxis(x, d, 0.01);
    QCOMPARE(o.rows, 2);
    QVERIFY(std::abs(o.predicted.head<2>().norm() - 0.05) < 1e-15);
    QVERIFY((o.H.block<2, 3>(0, kPos).col(0).norm() < 1e-15));  // nothing along the path
  }

  void transitionMatchesTheStrapdownStep() {
    // δx' ≈ Φ δx: propagate x ⊕ δx and x through the same samples and compare x' ⊕ Φ δx.
    const FilterState x = someState();
    const InertialSample a{0.0, {0.3, -0.2, 9.9}, {1.5, -0.4, 2.0}}, b{0.01, {0.8, 0.1, 9.5}, {1.7, -0.2, 1.6}};
    const Eigen::Vector3d g = gravity_global_mps2(9.81);
    const auto step = [&](const FilterState& s) {
      FilterState out = s;
      out.nav = propagate(s.nav, intervalMotion(a, b, s.accel_bias_mps2, s.gyro_bias_radps, s.gyro_scale), g);
      return out;
    };
    const ErrorCovariance F =
        Transition(x.nav.q_global_imu, intervalMotion(a, b, x.accel_bias_mps2, x.gyro_bias_radps, x.gyro_scale))
            .dense();
    const FilterState next = step(x);
    double worst = 0;
    for (int i = 0; i < kErrorStates; ++i) {
      const double size = 1e-6;
      const ErrorVector numeric =
          (difference(step(inject(x, unit(i, size))), next) - difference(step(inject(x, unit(i, -size))), next)) /
          (2 * size);
      worst = std::max(worst, (numeric - F.col(i)).cwiseAbs().maxCoeff());
    }
    qInfo("transition: largest difference to finite differences %.2g", worst);
    // First order in h: the neglected terms are O(h²)·rate (e.g. the bias's effect through the
    // interval's own turning).
    QVERIFY(worst < 2e-4);
  }

  void blockPropagationEqualsTheDenseProduct() {
    const FilterState x = someState();
    const InertialSample a{0.0, {0.3, -0.2, 9.9}, {1.5, -0.4, 2.0}}, b{0.01, {0.8, 0.1, 9.5}, {1.7, -0.2, 1.6}};
    const Transition t(x.nav.q_global_imu, intervalMotion(a, b, x.accel_bias_mps2, x.gyro_bias_radps, x.gyro_scale));
    ErrorCovariance P = ErrorCovariance::Random();
    P = (P * P.transpose()).eval();
    const ErrorCovariance F = t.dense();
    ErrorCovariance block = P;
    t.propagateCovariance(block, ProcessNoise{});
    QVERIFY((block - F * P * F.transpose()).cwiseAbs().maxCoeff() < 1e-12);
    ErrorCovariance information = P;
    t.backPropagateInformation(information);
    QVERIFY((information - F.transpose() * P * F).cwiseAbs().maxCoeff() < 1e-12);
    const ErrorVector l = ErrorVector::Random();
    QVERIFY((t.transposeTimes(l) - F.transpose() * l).cwiseAbs().maxCoeff() < 1e-14);
  }
};

QTEST_GUILESS_MAIN(TestMeasurements)
#include "test_measurements.moc"
