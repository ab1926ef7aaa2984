// The magnets' field of an uncalibrated magnetometer against a closed form: a reading made of
// the Earth's field turned into the IMU frame, a constant hard-iron offset, one magnet's pass and
// white noise (0.3 µT), on a carriage rolling ±30° about the path, with a stop beside a magnet at
// another attitude, then resting at the start's attitude (4 s, or 54 s: most of the recording).
// The field model of the rest alone shows a share of the offset as a magnets' field at every
// turn; the model fitted over the trial must leave the magnets' field alone. And a pass's time
// against a dipole's field sampled at every phase: its σ is what the samples resolve.
#include <QTest>
#include <cmath>
#include <random>

#include "imutrace/conventions.hpp"
#include "imutrace/nav/magnet_peaks.hpp"

using namespace imutrace;
using namespace imutrace::nav;

namespace {

const Eigen::Vector3d kEarth_global_T(20.5e-6, 0, -46.5e-6);
const Eigen::Vector3d kOffset_imu_T(-60e-6, 45e-6, -70e-6);
constexpr double kMagnetPeak_T = 150e-6, kMagnetPassAt_s = 12.0, kMagnetWidth_s = 0.25;
constexpr double kStopFrom_s = 16.0, kStopTo_s = 18.0, kStopRoll_rad = 20 * kDegree_rad, kBesideMagnet_T = 20e-6;

/// Still until 8 s, then rolling ±30° about x (period 1.3 s) with a 3° pitch nod, a stop at
/// 16–18 s rolled by 20° beside a magnet, rolling again until 26 s.
Quaternion attitudeAt(double t) {
  double roll = 0, pitch = 0;
  if (t >= kStopFrom_s && t <= kStopTo_s) {
    roll = kStopRoll_rad;
  } else if (t > 8 && t < 26) {
    roll = 30 * kDegree_rad * std::sin(2 * kPi * (t - 8) / 1.3);
    pitch = 3 * kDegree_rad * std::sin(2 * kPi * (t - 8) / 2.9);
  }
  return Quaternion(Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

/// The magnets' field the IMU feels at t, IMU frame (along its z: its size is what matters).
Eigen::Vector3d magnetsAt(double t) {
  const double u = (t - kMagnetPassAt_s) / kMagnetWidth_s;
  const double pass = kMagnetPeak_T * std::exp(-0.5 * u * u);
  const double beside = t >= kStopFrom_s - 0.2 && t <= kStopTo_s + 0.2 ? kBesideMagnet_T : 0.0;
  return Eigen::Vector3d(0, 0, pass + beside);
}

struct Recording {
  SensorStream mag;
  Trajectory attitude;
};

constexpr double kNoise_T = 0.3e-6;

Recording rollingCarriage(double duration_s = 30) {
  Recording r;
  r.mag.kind = SensorKind::Magnetometer;
  r.mag.channel_names = {"x", "y", "z"};
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, kNoise_T);
  for (int k = 0; k <= static_cast<int>(duration_s * 25); ++k) {  // at 25 Hz
    const double t = k / 25.0;
    const Quaternion q = attitudeAt(t);
    const Eigen::Vector3d reading = q.conjugate() * kEarth_global_T + kOffset_imu_T + magnetsAt(t) +
                                    Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    r.mag.raw_epoch_s.push_back(t);
    r.mag.time_s.push_back(t);
    r.mag.values.insert(r.mag.values.end(), reading.data(), reading.data() + 3);
  }
  for (int k = 0; k <= static_cast<int>(duration_s * 100);
       ++k) {  // the attitude at 100 Hz, as the base algorithm gives it
    const double t = k / 100.0;
    r.attitude.time_s.push_back(t);
    NavState s;
    s.q_global_imu = attitudeAt(t);
    r.attitude.states.push_back(s);
  }
  return r;
}

/// The largest magnets' field where the closed form has none (away from the pass and the stop).
double largestWhereNoMagnet(const Recording& r, const MagnetsField& f) {
  double worst = 0;
  for (std::size_t i = 0; i < r.mag.size(); ++i) {
    if (magnetsAt(r.mag.time_s[i]).norm() < 0.5e-6) worst = std::max(worst, f.field_T[i]);
  }
  return worst;
}

double fieldAt(const MagnetsField& f, double t) {
  return f.field_T[static_cast<std::size_t>(std::lround(t * 25))];
}

}  // namespace

class TestMagnetField : public QObject {
  Q_OBJECT

 private slots:
  void theRestsModelShowsTheTurningOffsetAsMagnets() {
    // The premise: a ±30° roll turns the offset's 80 µT across the axis into ~40 µT of false
    // field, over the threshold (a tenth of the 60 µT the rest reads) at every swing.
    const Recording r = rollingCarriage();
    const auto f = magnetsField(r.mag, r.attitude, 7.5);
    QVERIFY(f.has_value());
    QVERIFY2(largestWhereNoMagnet(r, *f) > 3 * f->threshold_T,
             qPrintable(QString("largest %1 µT").arg(1e6 * largestWhereNoMagnet(r, *f))));
    QVERIFY(detectMagnetPeaks(r.mag.time_s, f->field_T, f->threshold_T).size() > 5);
  }

  void theFittedOffsetLeavesOnlyTheMagnets_data() {
    QTest::addColumn<double>("duration_s");
    QTest::newRow("a short rest after the motion") << 30.0;
    QTest::newRow("a rest after the motion longer than the rest of it") << 80.0;
  }

  void theFittedOffsetLeavesOnlyTheMagnets() {
    QFETCH(double, duration_s);
    const Recording r = rollingCarriage(duration_s);
    const auto f = magnetsField(r.mag, r.attitude, 7.5, 50e-6);
    QVERIFY(f.has_value());
    // The offset across the roll axis is told by the turns; along it, with a 3° nod, hardly,
    // and there it does not matter: it does not turn.
    QVERIFY2(
        std::abs(f->offset_T.y() - kOffset_imu_T.y()) < 1e-6 && std::abs(f->offset_T.z() - kOffset_imu_T.z()) < 1e-6,
        qPrintable(QString("offset y, z: %1 %2 µT").arg(1e6 * f->offset_T.y()).arg(1e6 * f->offset_T.z())));
    // What is left where no magnet is: the noise (a 3-D norm of 0.3 µT per axis, under 2 µT).
    QVERIFY2(largestWhereNoMagnet(r, *f) < 2e-6,
             qPrintable(QString("largest %1 µT").arg(1e6 * largestWhereNoMagnet(r, *f))));
    // The pass keeps its size and its time, and the stop beside a magnet its field: samples at
    // one attitude must not pull the fit onto a magnet.
    QVERIFY(std::abs(fieldAt(*f, kMagnetPassAt_s) - kMagnetPeak_T) < 1.5e-6);
    QVERIFY2(std::abs(fieldAt(*f, 0.5 * (kStopFrom_s + kStopTo_s)) - kBesideMagnet_T) < 1.5e-6,
             qPrintable(QString("beside the magnet: %1 µT").arg(1e6 * fieldAt(*f, 17.0))));
    const auto peaks = detectMagnetPeaks(r.mag.time_s, f->field_T, f->threshold_T);
    QCOMPARE(peaks.size(), std::size_t{2});  // the pass and the stop
    QVERIFY(std::abs(peaks[0].time_s - kMagnetPassAt_s) < 0.01);
  }

  void aCalibratedMagnetometerKeepsTheRestsModel() {
    // Without a prior σ the model is the rest's, exactly as before the fit existed.
    const Recording r = rollingCarriage();
    const auto f = magnetsField(r.mag, r.attitude, 7.5);
    QVERIFY(f->offset_T.isZero());
    QVERIFY(fieldAt(*f, 4.0) < 2e-6);
  }

  void aPassIsTimedToWhatItsSamplesResolve_data() {
    QTest::addColumn<double>("speed_mps");
    QTest::newRow("a rail's carriage, 2 cm a sample") << 0.5;
    QTest::newRow("the pipe, 12 cm a sample") << 3.0;
  }
  void aPassIsTimedToWhatItsSamplesResolve() {
    // |B| ∝ (a² + x²)^(−3/2) of a magnet 3 cm from the track, sampled at 25 Hz, its closest
    // approach at 400 phases of the samples: the vertices' RMS error is the σ given.
    QFETCH(double, speed_mps);
    constexpr double kOffset_m = 0.03, kPeriod_s = 0.04, kPeak_T = 50e-6;
    double squared = 0;
    std::vector<double> sigmas;
    constexpr int kPhases = 400;
    for (int i = 0; i < kPhases; ++i) {
      const double closest_s = 1.0 + kPeriod_s * (i + 0.5) / kPhases;  // never a tie of two samples
      std::vector<double> t, field;
      for (int k = 0; k < 50; ++k) {
        t.push_back(k * kPeriod_s);
        const double x = speed_mps * (t.back() - closest_s) / kOffset_m;
        field.push_back(kPeak_T * std::pow(1 + x * x, -1.5));
      }
      const auto peaks = detectMagnetPeaks(t, field, 1e-3 * kPeak_T);
      QCOMPARE(peaks.size(), std::size_t{1});
      QVERIFY(peaks[0].interpolated);
      squared += std::pow(peaks[0].time_s - closest_s, 2);
      sigmas.push_back(passTimingSigma_s(peaks[0], speed_mps, kOffset_m));
    }
    const double rms_s = std::sqrt(squared / kPhases);
    qInfo("at %.1f m/s: the vertex's RMS error %.2f ms, its σ %.2f ms", speed_mps, 1e3 * rms_s, 1e3 * sigmas[0]);
    QVERIFY(std::abs(sigmas[0] - rms_s) < 0.1 * rms_s);
    // As a parabola through the three samples alone would claim (a twentieth of a sample), the
    // pipe's passes were timed 4 times too well.
    if (speed_mps > 1) QVERIFY(rms_s > 4 * 0.05 * kPeriod_s);
  }

  void aPassSeenInTwoSamplesOrFlatIsTimedWithinItsSample() {
    const std::vector<double> t{0, 0.04, 0.08, 0.12, 0.16};
    for (const std::vector<double>& field : {std::vector<double>{0, 2e-6, 3e-6, 0, 0},        // two samples
                                             std::vector<double>{0, 3e-6, 3e-6, 3e-6, 0}}) {  // a flat top
      const auto peaks = detectMagnetPeaks(t, field, 1e-6);
      QCOMPARE(peaks.size(), std::size_t{1});
      QVERIFY(!peaks[0].interpolated);
      QCOMPARE(passTimingSigma_s(peaks[0], 3.0, 0.03), kWithinIntervalSigma * 0.04);
    }
  }
};

QTEST_APPLESS_MAIN(TestMagnetField)
#include "test_magnet_field.moc"
