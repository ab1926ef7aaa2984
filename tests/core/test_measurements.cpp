// The filter's Jacobians against finite differences: the transition of the error state (through
// the real strapdown step) and every measurement, at a state far from identity.
#include <QTest>

#include "imutrace/conventions.hpp"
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
  x.gyro_matrix_error << 0.001, 0.0003, -0.0002, -0.0004, -0.002, 0.0001, 0.0002, 0.0005, 0.0005;
  x.accel_matrix_error << -0.002, 0.0004, 0.0003, 0.0001, 0.003, -0.0005, -0.0002, 0.0006, 0.001;
  x.gravity_mps2 = 9.79;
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
    QVERIFY(jacobianError([&](const FilterState& s) { return *magnetPass(s, d, 0.013, 1.0, 0.01, 0.03); }, x) < 1e-7);
    // The wall: only near or beyond the radius (the state is 0.3 m off the axis, σ 1 cm).
    const ErrorCovariance P = 1e-4 * ErrorCovariance::Identity();
    QVERIFY(pipeWall(x, P, d, 1.0) == std::nullopt);
    QVERIFY(jacobianError([&](const FilterState& s) { return *pipeWall(s, P, d, 0.01); }, x) < 1e-7);
  }

  void theWallHoldsAnEstimateFarOutside() {
    // The inverse Mills ratio: the two evaluations agree where they meet, and far out it is
    // a + 1/a − 2/a³ + … (a = −α), where φ and Φ have underflowed.
    const double below = inverseMillsRatio(-5.0 - 1e-9), above = inverseMillsRatio(-5.0 + 1e-9);
    QVERIFY(std::abs(below - above) < 1e-9 * above);
    QVERIFY(std::abs(inverseMillsRatio(0.0) - 2 * 0.3989422804014327) < 1e-15);
    for (const double a : {8.0, 40.0, 1e3}) {
      const double series = a + 1 / a - 2 / std::pow(a, 3);
      QVERIFY(std::abs(inverseMillsRatio(-a) - series) < 11 / std::pow(a, 5) + 4e-16 * a);
    }
    // An estimate 40 σ outside a 1 cm wall: finite, and it ends just inside the wall.
    FilterState x = someState();
    const Eigen::Vector3d d = Eigen::Vector3d::UnitX();
    x.nav.p_global_m = {0.5, 0.05, 0.0};
    const ErrorCovariance P = 1e-6 * ErrorCovariance::Identity();  // σ 1 mm
    const auto o = pipeWall(x, P, d, 0.01);
    QVERIFY(o.has_value());
    QVERIFY(std::isfinite(o->measured[0]) && std::isfinite(o->sigma[0]) && o->sigma[0] > 0);
    const double gain = 1e-6 / (1e-6 + o->sigma[0] * o->sigma[0]);
    const double r_after = 0.05 + gain * (o->measured[0] - 0.05);
    QVERIFY2(r_after < 0.01 && r_after > 0.01 - 1e-3 / 40 * 2, qPrintable(QString::number(r_after, 'g', 10)));
  }

  void cutsRepeatedAtTheWallLeaveTheBoreItsWidth() {
    // An estimate that stays at a 2 mm rail's wall, σ 1 mm across, cut every interval: each cut
    // at the wall would take 64 % of the variance, as if the same bound told something new.
    FilterState x = someState();
    const Eigen::Vector3d d = Eigen::Vector3d::UnitX();
    const double radius = 0.002;
    x.nav.p_global_m = {0.5, radius, 0.0};
    double variance = 1e-6;
    const auto first = pipeWall(x, variance * ErrorCovariance::Identity(), d, radius);
    QVERIFY(first.has_value());
    const double gain = variance / (variance + first->sigma[0] * first->sigma[0]);
    const double mean_shift = gain * (first->measured[0] - radius);
    QVERIFY2(std::abs(mean_shift + 0.798e-3) < 0.01e-3, qPrintable(QString::number(mean_shift)));  // −σ·φ(0)/Φ(0)
    for (int cut = 0; cut < 600; ++cut) {                                                          // a minute of cuts
      const auto o = pipeWall(x, variance * ErrorCovariance::Identity(), d, radius);
      QVERIFY(o.has_value());
      const double noise = o->sigma[0] * o->sigma[0];
      variance -= variance * variance / (variance + noise);
    }
    qInfo("σ across after an hour of cuts at the wall: %.3f mm (radius %.1f mm)", 1e3 * std::sqrt(variance),
          1e3 * radius);
    QVERIFY(std::sqrt(variance) > 0.39 * radius);
    QVERIFY(std::sqrt(variance) < 0.41 * radius);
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

  void magnetPassWidensWithTheMotionAcrossThePath() {
    // Passing beside a magnet's line at offset r, a crossing velocity v⊥ shifts the field's
    // peak along the path by up to r·|v⊥|/|v∥|: σ² = σ₀² + (r·|v⊥|/|v∥|)².
    FilterState x = someState();
    const Eigen::Vector3d d = Eigen::Vector3d::UnitY();
    x.nav.v_global_mps = {0.3, 2.0, -0.4};
    const auto o = magnetPass(x, d, 0.0, 1.0, 0.004, 0.03);
    QVERIFY(o.has_value());
    QCOMPARE(o->sigma[0], std::hypot(0.004, 0.03 * 0.5 / 2.0));
    QCOMPARE(o->predicted[0], x.nav.p_global_m.y());
    x.nav.v_global_mps = {1.5, -1.0, 0.8};  // more across than along: the peak says nothing of s
    QVERIFY(!magnetPass(x, d, 0.0, 1.0, 0.004, 0.03).has_value());
  }

  void aLeaningMagnetsPeakShiftIsBounded() {
    // The dipole's field along a line 1 m from it, its moment leaning by up to θ any way (a grid
    // over the cap of directions): the largest shift of |B|'s peak from abreast, against the bound.
    const auto largestShift = [](double tilt_max_rad) {
      double largest = 0;
      for (int i = 1; i <= 24; ++i) {
        const double lean = tilt_max_rad * i / 24;
        for (int j = 0; j < 24; ++j) {
          const double azimuth = 2 * kPi * j / 24;
          const Eigen::Vector3d m(std::sin(lean) * std::cos(azimuth), std::sin(lean) * std::sin(azimuth),
                                  std::cos(lean));
          double peak_x = 0, peak_b = 0;
          for (int k = -800; k <= 800; ++k) {
            const Eigen::Vector3d r(k / 400.0, 0, 1);  // the magnet 1 m below the line
            const Eigen::Vector3d u = r.normalized();
            const double b = (3 * u * u.dot(m) - m).norm() / std::pow(r.norm(), 3);
            if (b > peak_b) peak_b = b, peak_x = r.x();
          }
          largest = std::max(largest, std::abs(peak_x));
        }
      }
      return largest;
    };
    for (const double tilt_deg : {10.0, 30.0, 60.0, 180.0}) {
      const double tilt = tilt_deg * kDegree_rad, bound = magnetPeakShift_m(tilt, 1.0), found = largestShift(tilt);
      qInfo("leaning up to %.0f°: the peak shifts up to %.3f of the distance, bound %.3f", tilt_deg, found, bound);
      QVERIFY(found <= bound + 0.003);  // the grid's step is 2.5 mm
      QVERIFY(found >= 0.8 * bound);    // and the bound is tight
    }
    QCOMPARE(magnetPeakShift_m(0.0, 0.03), 0.0);
  }

  void transitionMatchesTheStrapdownStep() {
    // δx' ≈ Φ δx: propagate x ⊕ δx and x through the same samples and compare x' ⊕ Φ δx, block
    // by block relative to the block's size, so that no block can be zero (or wrong) and pass.
    const FilterState x = someState();
    const InertialSample a{0.0, {0.3, -0.2, 9.9}, {1.5, -0.4, 2.0}}, b{0.01, {0.8, 0.1, 9.5}, {1.7, -0.2, 1.6}};
    const auto step = [&](const FilterState& s) {
      FilterState out = s;
      out.nav = propagate(s.nav, intervalMotion(a, b, s), gravity_global_mps2(s.gravity_mps2));
      return out;
    };
    const ErrorCovariance F = Transition(x.nav.q_global_imu, intervalMotion(a, b, x)).dense();
    const FilterState next = step(x);
    ErrorCovariance numeric;
    for (int i = 0; i < kErrorStates; ++i) {
      const double size = 1e-6;
      numeric.col(i) =
          (difference(step(inject(x, unit(i, size))), next) - difference(step(inject(x, unit(i, -size))), next)) /
          (2 * size);
    }
    constexpr int kBlockStart[] = {kPos,
                                   kVel,
                                   kAtt,
                                   kAccelBias,
                                   kGyroBias,
                                   kAccelMatrix,
                                   kAccelMatrix + 3,
                                   kAccelMatrix + 6,
                                   kGyroMatrix,
                                   kGyroMatrix + 3,
                                   kGyroMatrix + 6,
                                   kGravity,
                                   kErrorStates};
    constexpr int kBlocks = 12;
    double worst = 0;
    int nonzero_blocks = 0;
    for (int r = 0; r < kBlocks; ++r) {
      for (int c = 0; c < kBlocks; ++c) {
        const int rows = kBlockStart[r + 1] - kBlockStart[r], cols = kBlockStart[c + 1] - kBlockStart[c];
        const auto f = F.block(kBlockStart[r], kBlockStart[c], rows, cols);
        const auto n = numeric.block(kBlockStart[r], kBlockStart[c], rows, cols);
        const double size = std::max(f.cwiseAbs().maxCoeff(), n.cwiseAbs().maxCoeff());
        if (size < 1e-12) continue;
        ++nonzero_blocks;
        worst = std::max(worst, (f - n).cwiseAbs().maxCoeff() / size);
      }
    }
    qInfo("transition: %d non-zero blocks, largest difference to finite differences %.2g of the block", nonzero_blocks,
          worst);
    // p from everything (12 groups); v from all but p (11); θ from θ, b_g and S_g's columns (5);
    // the sensor errors and gravity from themselves (9).
    QCOMPARE(nonzero_blocks, 12 + 11 + 5 + 9);
    // First order in h: the neglected terms are O(h·rate) of each block (2.5 rad/s over 10 ms:
    // about 1 %).
    QVERIFY(worst < 0.02);
  }

  void composedTransitionsEqualTheDenseProduct() {
    const FilterState x = someState();
    const InertialSample a{0.0, {0.3, -0.2, 9.9}, {1.5, -0.4, 2.0}}, b{0.01, {0.8, 0.1, 9.5}, {1.7, -0.2, 1.6}},
        c{0.025, {-0.4, 0.6, 9.1}, {1.1, 0.3, 1.9}};
    const IntervalMotion ab = intervalMotion(a, b, x);
    const Transition first(x.nav.q_global_imu, ab);
    const Quaternion q_b = x.nav.q_global_imu * ab.q_start_end;
    const Transition second(q_b, intervalMotion(b, c, x));
    const Transition both = first.then(second);
    QCOMPARE(both.duration_s(), 0.025);
    const ErrorCovariance product = second.dense() * first.dense();
    QVERIFY((both.dense() - product).cwiseAbs().maxCoeff() < 1e-13 * product.cwiseAbs().maxCoeff());
  }

  void blockPropagationEqualsTheDenseProduct() {
    const FilterState x = someState();
    const InertialSample a{0.0, {0.3, -0.2, 9.9}, {1.5, -0.4, 2.0}}, b{0.01, {0.8, 0.1, 9.5}, {1.7, -0.2, 1.6}};
    const Transition t(x.nav.q_global_imu, intervalMotion(a, b, x));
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
