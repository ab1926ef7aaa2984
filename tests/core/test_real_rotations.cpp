// sunsided's MPU6050 turned twice by hand about each of its axes and set down where it started
// (SOURCE.md): a real device that is not a BMI160, logged by a host that reads its buffer in
// bursts, with axis conventions of its own. Every trial is processed as a user would: the
// conventions in a calibration file (accelerometer −I, it reports gravity's direction; gyroscope
// x and y negated, as the axes check finds), the gyroscope's bias from the 10-minute static
// recording, the first and last 1.2 s set as rests by hand (of which the filter uses all but the
// detection window next to the motion).
#include <QTest>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>

#include "imutrace/io/trial_file.hpp"
#include "imutrace/nav/device_models.hpp"
#include "imutrace/nav/process.hpp"
#include "test_support.hpp"

using namespace imutrace;

namespace {

const std::filesystem::path kDir = std::filesystem::temp_directory_path() / "imutrace-test-rotations";

/// The conventions' calibration, with the gyroscope's bias `bias_radps` (true = M⁻¹·raw − bias);
/// `y_flipped` false: the upstream README's conventions (the gyroscope's x alone negated);
/// `gyroscope_fitted` false: its bias is then the prior rest's rate.
void writeConventions(const Eigen::Vector3d& bias_radps, bool y_flipped = true, bool gyroscope_fitted = true) {
  const nlohmann::json calibration{
      {"format", "imutrace-calibration"},
      {"version", 1},
      {"accelerometer", {{"bias", {0, 0, 0}}, {"matrix", {-1, 0, 0, 0, -1, 0, 0, 0, -1}}, {"fitted", false}}},
      {"gyroscope",
       {{"bias", {bias_radps.x(), bias_radps.y(), bias_radps.z()}},
        {"matrix", {-1, 0, 0, 0, y_flipped ? -1 : 1, 0, 0, 0, 1}},
        {"fitted", gyroscope_fitted},
        {"matrix_fitted", false}}}};
  std::ofstream(kDir / "conventions.json") << calibration.dump();
}

/// A trial file for the recording in `folder`; rests its first and last 1.2 s when `end_s` > 0.
TrialFile trialFile(const std::filesystem::path& folder, double end_s, const std::string& device) {
  nlohmann::json trial{{"format", "imutrace-trial"},
                       {"version", 1},
                       {"calibration", "conventions.json"},
                       {"sensors",
                        {{"accelerometer", (folder / "mpu6050_accelerometer.csv").string()},
                         {"gyroscope", (folder / "mpu6050_gyroscope.csv").string()}}}};
  if (!device.empty()) trial["device"] = device;
  if (end_s > 0) {
    constexpr double rest_s = 1.2;
    trial["phases"] = {{{"kind", "prior_static"}, {"start_s", 0}, {"end_s", rest_s}},
                       {{"kind", "dynamic"}, {"start_s", rest_s}, {"end_s", end_s - rest_s}},
                       {{"kind", "posterior_static"}, {"start_s", end_s - rest_s}, {"end_s", end_s}}};
  }
  std::ofstream(kDir / "trial.json") << trial.dump();
  auto file = loadTrialFile((kDir / "trial.json").string());
  if (!file) qFatal("%s", file.error().str().c_str());
  return *file;
}

/// Worst over the axes of |end − start| / σ; infinite when the filter finds itself inconsistent
/// (an update far beyond its prediction) and refuses the trial.
double worstSigmas(const std::filesystem::path& folder, const std::string& device) {
  const TrialFile probe = trialFile(folder, 0, device);
  auto probed = importTrial(probe);
  if (!probed) qFatal("%s", probed.error().str().c_str());
  const TrialFile file = trialFile(folder, probed->specificForce()->duration_s(), device);
  auto trial = importTrial(file);
  auto settings = nav::settingsForTrial(file);
  if (!trial || !settings) qFatal("cannot read %s", folder.string().c_str());
  auto result = nav::processTrial(*trial, file, *settings);
  if (!result && result.error().message.find("no longer describes its own error") != std::string::npos) {
    qInfo("refused: %s", result.error().message.c_str());
    return std::numeric_limits<double>::infinity();
  }
  if (!result) qFatal("%s", result.error().str().c_str());
  const nav::Estimate3& end = *result->final_position_m;
  return end.value.cwiseAbs().cwiseQuotient(end.sigma).maxCoeff();
}

}  // namespace

class TestRealRotations : public QObject {
  Q_OBJECT
  std::filesystem::path root_;
  Eigen::Vector3d bias_radps_ = Eigen::Vector3d::Zero();

 private slots:
  void initTestCase() {
    const std::filesystem::path root =
        std::filesystem::path(IMUTRACE_SHARED_DATA_DIR) / "mpu6050-hmc5883l-rotations-sunsided";
    if (!std::filesystem::exists(root)) QSKIP("../shared/data/mpu6050-hmc5883l-rotations-sunsided is absent");
    root_ = root;
    std::filesystem::create_directories(kDir);
    // The gyroscope's bias: its mean rate, with the conventions' matrix and no bias, over ten
    // minutes unmoved.
    writeConventions(Eigen::Vector3d::Zero());
    auto trial = importTrial(trialFile(root_ / "unmoved-with-x-pointing-forward-10min", 0, ""));
    QVERIFY(trial.ok());
    auto samples = nav::inertialSamples(*trial);
    QVERIFY(samples.ok());
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const auto& s : *samples) mean += s.rate_imu_radps / static_cast<double>(samples->size());
    bias_radps_ = mean;
    writeConventions(mean);
  }
  void cleanupTestCase() { std::filesystem::remove_all(kDir); }

  void theMpu6050sOwnFiguresCoverItsTurns_data() {
    QTest::addColumn<QString>("folder");
    // Why the end is not within 3σ with the MPU6050's figures (an expected failure), or empty.
    QTest::addColumn<QString>("not_covered");
    QTest::newRow("about z, z up") << "rotate-ccw-around-z-pointing-up"
                                   << "";
    QTest::newRow("about y, y left") << "rotate-ccw-around-y-pointing-left"
                                     << "";
    QTest::newRow("about x, x forward")
        << "rotate-ccw-around-x-pointing-forward"
        << "its height, 4.59 m off at σ 1.36 m, once run again at the learnt sensor errors";
    QTest::newRow("about x, x up") << "rotate-ccw-around-x-pointing-up"
                                   << "";
  }
  void theMpu6050sOwnFiguresCoverItsTurns() {
    // The calibration gives the gyroscope's axes and its bias from the static recording, not its
    // scale and misalignment (matrix_fitted false): the filter takes the device's σ for them. The
    // rests are held by hand, and the first turns by up to 6° in the 1.2 s taken for it: the
    // start is levelled on its readings turned into its first sample's frame, and that sample
    // moves (FirstFrameRest, RestStillness). With both, and one run, the ends were 1.6-2.6 σ from
    // the start with the MPU6050's figures; levelled on the plain mean, 2.6-20.5 σ (x forward the
    // worst); with the first sample taken as still, 2.0-3.7 σ; with neither, 5.2-27 σ. Run again
    // at the sensor errors the smoothed estimate learnt, as every uncalibrated trial now is (the
    // simulator's hand-turns families ask it), 1.4-2.4 σ but x forward 3.4 σ; levelled on the
    // readings of the whole rest, not its first second, 1.4-2.9 σ but z up 3.9 σ. With a
    // BMI160's figures 2.1-6.4 σ: its gyroscope's scale σ (0.5 %) is less than this one's error
    // (1.4-2.1 %).
    QFETCH(QString, folder);
    QFETCH(QString, not_covered);
    const double as_bmi160 = worstSigmas(root_ / folder.toStdString(), "");
    const double as_mpu6050 = worstSigmas(root_ / folder.toStdString(), "mpu6050");
    qInfo("end from the start: %.1f σ with a BMI160's figures, %.1f σ with the MPU6050's", as_bmi160, as_mpu6050);
    if (!not_covered.isEmpty()) QEXPECT_FAIL("", qPrintable(not_covered), Continue);
    QVERIFY(as_mpu6050 <= 3.0);
  }

  void axesAsTheUpstreamReadmeGivesThemAreRefused() {
    // Its README negates the gyroscope's x only: the trial is refused naming the y as well. Asked
    // to process it as read, the filter finds its own prediction far from the rests it meets and
    // gives nothing (before that check: 136 m from the start at a σ of 6.7 m).
    writeConventions(bias_radps_, false);
    const std::filesystem::path folder = root_ / "rotate-ccw-around-z-pointing-up";
    const TrialFile file = trialFile(folder, 23.99, "mpu6050");
    auto trial = importTrial(file);
    QVERIFY(trial.ok());
    nav::FilterSettings settings = *nav::settingsForTrial(file);
    const auto refused = nav::processTrial(*trial, file, settings);
    writeConventions(bias_radps_);
    QVERIFY(!refused.ok());
    qInfo("%s", refused.error().message.c_str());
    QVERIFY(refused.error().message.find("were its x, −y, z") != std::string::npos);
    settings.check_axes = false;
    const auto as_read = nav::processTrial(*trial, file, settings);
    QVERIFY(!as_read.ok());
    qInfo("as read: %s", as_read.error().message.c_str());
    QVERIFY(as_read.error().message.find("no longer describes its own error") != std::string::npos);
  }

  void anUnknownGyroscopeBiasOverAHandHeldRestIsADivergence() {
    // Without the static recording's bias the prior rest, held by hand, cannot tell it: σ of
    // 5.5 °/s, and turned about x the tilt's σ passes what a linearised filter follows (0.3 rad,
    // at 7.6 s), and the run fails there. At a limit of 0.5 rad it passed, and ended 27.6 m from
    // its start at a σ of 4.3 m (6.4 σ); before the start was levelled at the rest's first
    // sample, the zero-velocity updates at its end lay 39 σ from the prediction.
    writeConventions(Eigen::Vector3d::Zero(), true, false);
    const TrialFile file = trialFile(root_ / "rotate-ccw-around-x-pointing-forward", 23.9, "mpu6050");
    auto trial = importTrial(file);
    QVERIFY(trial.ok());
    const auto result = nav::processTrial(*trial, file, *nav::settingsForTrial(file));
    writeConventions(bias_radps_);
    QVERIFY(!result.ok());
    qInfo("%s", result.error().message.c_str());
    QVERIFY(result.error().message.find("the tilt's σ reached") != std::string::npos);
  }

  void anUnknownDeviceIsRefusedNamingTheKnownOnes() {
    nav::FilterSettings settings;
    const auto error = nav::applyDevice(settings, "mpu9250", "trial.json: \"device\"");
    QVERIFY(error.has_value());
    QCOMPARE(error->message, std::string("unknown device 'mpu9250': expected one of bmi160, mpu6050"));
    QVERIFY(!nav::applyDevice(settings, "mpu6050", "").has_value());
    QCOMPARE(settings.uncalibrated_gyro_matrix_sigma, 0.03);
  }
};

QTEST_APPLESS_MAIN(TestRealRotations)
#include "test_real_rotations.moc"
