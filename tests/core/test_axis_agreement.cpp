// Whether the gyroscope's axes are the accelerometer's, told from the readings: real recordings
// whose conventions are known, and simulated ones with the axes as made and as mistaken.
#include <QTest>

#include "imutrace/io/generic_csv.hpp"
#include "imutrace/io/metabase.hpp"
#include "imutrace/io/recordings.hpp"
#include "imutrace/nav/axis_agreement.hpp"
#include "simulated_trial.hpp"
#include "sunsided_samples.hpp"
#include "test_support.hpp"

using namespace imutrace;
using namespace imutrace::nav;

namespace {

const Eigen::Vector3d kNoBias = Eigen::Vector3d::Zero();

std::vector<InertialSample> simulatedSamples(const std::string& scenario, unsigned seed) {
  auto run = test::simulatedRun(scenario, seed, {}, "imutrace-test-axes-" + scenario);
  if (!run) qFatal("%s", run.error().str().c_str());
  auto samples = inertialSamples(run->trial);
  if (!samples) qFatal("%s", samples.error().str().c_str());
  return *samples;
}

}  // namespace

class TestAxisAgreement : public QObject {
  Q_OBJECT
 private slots:
  void sunsidedsGyroscopeReadsXAndYTheOtherWay_data() {
    QTest::addColumn<QString>("folder");
    for (const char* f : {"rotate-ccw-around-z-pointing-up", "rotate-ccw-around-x-pointing-forward",
                          "rotate-ccw-around-y-pointing-left", "full-sphere"})
      QTest::newRow(f) << QString(f);
  }
  void sunsidedsGyroscopeReadsXAndYTheOtherWay() {
    // Its README says only x is flipped; integrated, the x and y flips are the ones that keep
    // the gravity the accelerometer reads vertical (0.5 m/s² RMS off it over the z rotation,
    // against 2.5 with x alone flipped).
    QFETCH(QString, folder);
    IMUTRACE_REQUIRE_SHARED("mpu6050-hmc5883l-rotations-sunsided", root);
    // The gyroscope's bias: its mean rate over ten minutes unmoved (4.5 °/s about x).
    Eigen::Vector3d bias = Eigen::Vector3d::Zero();
    const auto unmoved = test::sunsidedSamples(root / "unmoved-with-x-pointing-forward-10min");
    for (const InertialSample& s : unmoved) bias += s.rate_imu_radps / static_cast<double>(unmoved.size());
    const AxisAgreement a =
        gyroscopeAxesAgainstAccelerometer(test::sunsidedSamples(root / folder.toStdString()), 9.81, bias);
    qInfo("%s; misfit %.3f m/s² as read, %.3f so, the change itself %.3f, %zu spans", a.describe().c_str(),
          a.misfit_as_read_mps2, a.misfit_best_mps2, a.unexplained_mps2, a.spans);
    QVERIFY(a.disagrees());
    QCOMPARE(a.describe(), std::string("−x, −y, z"));
  }

  void simulatedAxesAgreeAndAMistakeIsFound_data() {
    QTest::addColumn<QString>("scenario");
    QTest::addColumn<bool>("turns_enough");  // ten spans of 0.5 s turning by 0.1 rad or more
    QTest::newRow("spinning rail") << "rail-spin" << true;
    QTest::newRow("rolling rail") << "rail-roll" << false;
    QTest::newRow("pipe, tumbling in its fall") << "pipe" << false;
  }
  void simulatedAxesAgreeAndAMistakeIsFound() {
    // As made, the axes never disagree; mistaken, they are found where the IMU turns enough, and
    // elsewhere nothing is said: never a wrong order.
    QFETCH(QString, scenario);
    QFETCH(bool, turns_enough);
    Eigen::Matrix3d swapped;  // the gyroscope's x and y columns swapped, one of them negated
    swapped << 0, 1, 0, -1, 0, 0, 0, 0, 1;
    for (unsigned seed = 1; seed <= 3; ++seed) {
      std::vector<InertialSample> samples = simulatedSamples(scenario.toStdString(), seed);
      const AxisAgreement as_made = gyroscopeAxesAgainstAccelerometer(samples, 9.80, kNoBias);
      QVERIFY2(!as_made.disagrees(), as_made.describe().c_str());
      // An uncalibrated gyroscope's bias of 15 °/s, given as the rest's rate: still agreeing.
      std::vector<InertialSample> biased = samples;
      const Eigen::Vector3d bias(0.2, -0.15, 0.1);
      for (InertialSample& s : biased) s.rate_imu_radps += bias;
      QVERIFY(!gyroscopeAxesAgainstAccelerometer(biased, 9.80, bias).disagrees());
      for (InertialSample& s : samples) s.rate_imu_radps = swapped * s.rate_imu_radps;
      const AxisAgreement mistaken = gyroscopeAxesAgainstAccelerometer(samples, 9.80, kNoBias);
      qInfo("seed %u: as made %.3f m/s² (%zu spans, %s best); swapped: %s, misfit %.3f as read, %.3f so", seed,
            as_made.misfit_as_read_mps2, as_made.spans, as_made.describe().c_str(),
            mistaken.disagrees() ? mistaken.describe().c_str() : "agree", mistaken.misfit_as_read_mps2,
            mistaken.misfit_best_mps2);
      QCOMPARE(mistaken.disagrees(), turns_enough);
      if (mistaken.disagrees()) QVERIFY(mistaken.gyroscope_to_accelerometer.isApprox(swapped.transpose()));
    }
  }

  void turnsAboutOneAxisCannotTellTheOthersSigns() {
    // Turned about x only, the orders that keep x differ by the rates about y and z alone: here a
    // gyroscope's cross-axis sensitivity of 2 % (it reads 0.02 ωx about y) where the
    // accelerometer's frame turns about x − 0.02 y. Flipping y then fits exactly, but it changes
    // the predicted readings by 3 % of their change: misalignment, not axes.
    const double g = 9.80, rate = 0.8, h = 0.01;
    const Eigen::Vector3d axis_accelerometer = Eigen::Vector3d(1, -0.02, 0).normalized();
    std::vector<InertialSample> samples;
    for (int k = 0; k * h < 16; ++k) {
      InertialSample s;
      s.time_s = k * h;
      const Eigen::AngleAxisd turned(rate * s.time_s, axis_accelerometer);
      s.specific_force_imu_mps2 = turned.inverse() * Eigen::Vector3d(0, 0, g);
      s.rate_imu_radps = rate * Eigen::Vector3d(1, 0.02, 0);
      samples.push_back(s);
    }
    const AxisAgreement a = gyroscopeAxesAgainstAccelerometer(samples, g, kNoBias);
    qInfo("%s best: misfit %.3f m/s² as read, %.3f so, %.3f apart, the change %.3f, %zu spans", a.describe().c_str(),
          a.misfit_as_read_mps2, a.misfit_best_mps2, a.separation_mps2, a.unexplained_mps2, a.spans);
    QCOMPARE(a.describe(), std::string("x, −y, z"));
    QVERIFY(a.misfit_best_mps2 < 0.2 * a.misfit_as_read_mps2);
    QVERIFY(a.separation_mps2 > 0.01 * a.unexplained_mps2 && a.separation_mps2 < 0.1 * a.unexplained_mps2);
    QVERIFY(!a.disagrees());
    // The same turns read with x negated are still found: that order differs by twice the turn.
    for (InertialSample& s : samples) s.rate_imu_radps = Eigen::Vector3d(-rate, 0.02 * rate, 0);
    QVERIFY(gyroscopeAxesAgainstAccelerometer(samples, g, kNoBias).disagrees());
  }

  void realBoardsWhoseAxesAgreeAreLeftAlone() {
    // A MetaMotionC worn on glasses (11 sessions, walking, reading, turning the head) and an x-io
    // board: their gyroscopes' axes are their accelerometers'.
    std::size_t sessions = 0, told = 0;
    const auto check = [&](const Trial& trial, const std::string& name) {
      auto samples = inertialSamples(trial);
      QVERIFY(samples.ok());
      const AxisAgreement a = gyroscopeAxesAgainstAccelerometer(*samples, 9.81, kNoBias);
      qInfo("%s: best %s, misfit %.3f m/s² as read, %.3f so, %zu spans", name.c_str(), a.describe().c_str(),
            a.misfit_as_read_mps2, a.misfit_best_mps2, a.spans);
      QVERIFY2(!a.disagrees(), name.c_str());
      ++sessions;
      told += a.spans >= 10;
    };
    IMUTRACE_REQUIRE_SHARED("metawear-classyglass-1A/Datasets/Dataset_1A/User1", glasses);
    auto scan = scanInputs({glasses.string()});
    QVERIFY(scan.ok());
    for (const auto& session : scan->sessions) {
      auto trial = importMetaBaseSession(session);
      QVERIFY(trial.ok());
      check(*trial, "glasses, session " + session.label);
    }
    IMUTRACE_REQUIRE_SHARED("xio-fusion-sensor-data/sensor_data.csv", xio);
    auto trial = importSingleCsv(xio.string());
    QVERIFY(trial.ok());
    check(*trial, "x-io");
    qInfo("%zu recordings, %zu with turning enough to tell", sessions, told);
    QVERIFY(told >= 8);
  }

  void aStillImuTellsNothing() {
    std::vector<InertialSample> still(2000);
    for (std::size_t k = 0; k < still.size(); ++k) {
      still[k].time_s = 0.01 * static_cast<double>(k);
      still[k].specific_force_imu_mps2 = Eigen::Vector3d(0, 0, 9.81);
    }
    const AxisAgreement a = gyroscopeAxesAgainstAccelerometer(still, 9.81, kNoBias);
    QCOMPARE(a.spans, std::size_t{0});
    QVERIFY(!a.disagrees());
  }
};

QTEST_APPLESS_MAIN(TestAxisAgreement)
#include "test_axis_agreement.moc"
