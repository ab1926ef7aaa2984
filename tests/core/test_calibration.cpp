// Calibration against the simulator's drawn errors (10 recordings), a published Magneto solution,
// and data that must be refused.
#include <QTest>
#include <fstream>

#include "imutrace/calib/calibration.hpp"
#include "imutrace/calib/ellipsoid_fit.hpp"
#include "imutrace/conventions.hpp"
#include "imutrace/io/calibration_file.hpp"
#include "imutrace/io/generic_csv.hpp"
#include "imutrace/io/recordings.hpp"
#include "imutrace/io/simulation_files.hpp"
#include "imutrace/io/trial_file.hpp"
#include "imutrace/sim/simulator.hpp"
#include "simulated_trial.hpp"
#include "test_support.hpp"

using namespace imutrace;
namespace fs = std::filesystem;

namespace {

struct Recording {
  sim::Simulation truth;
  Trial trial;
};

Recording simulatedRecording(unsigned seed, const sim::Parameters& overrides = {}) {
  auto s = sim::simulate("calibration", seed, overrides);
  if (!s) qFatal("%s", s.error().str().c_str());
  auto trial = imutrace::test::throughExport(*s, "imutrace-test-calibration");
  if (!trial) qFatal("%s", trial.error().str().c_str());
  return {std::move(*s), std::move(*trial)};
}

double largestDifference(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

/// The shape of an ellipsoid, A ᵀA scaled to determinant 1.
Eigen::Matrix3d shape(const Eigen::Matrix3d& a) {
  const Eigen::Matrix3d s = a.transpose() * a;
  return s / std::cbrt(s.determinant());
}

std::vector<Eigen::Vector3d> readVectors(const fs::path& file, char delimiter) {
  std::ifstream in(file);
  std::vector<Eigen::Vector3d> out;
  std::string line;
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), delimiter, ' ');
    std::istringstream fields(line);
    Eigen::Vector3d v;
    if (fields >> v.x() >> v.y() >> v.z()) out.push_back(v);
  }
  return out;
}

}  // namespace

class TestCalibration : public QObject {
  Q_OBJECT
 private slots:
  void theGyroscopesAxesAreFoundByItsMatrix() {
    // The gyroscope's x and y columns swapped and x negated, as a generic CSV mapped wrong would
    // give: the turns between the poses find it, M = raw per true rate holds the swap.
    Recording r = simulatedRecording(3);
    for (SensorStream& s : r.trial.streams) {
      if (s.kind != SensorKind::Gyroscope) continue;
      for (std::size_t k = 0; k < s.size(); ++k) {
        const Eigen::Vector3d w = s.vector3(k);
        s.values[3 * k] = -w.y();
        s.values[3 * k + 1] = w.x();
      }
    }
    const auto c = calibrate(r.trial, {r.truth.parameters.at("gravity_mps2")});
    QVERIFY(c.ok() && c->gyroscope.fitted);
    Eigen::Matrix3d swap;
    swap << 0, -1, 0, 1, 0, 0, 0, 0, 1;
    const double off = largestDifference(c->gyroscope.matrix, swap);
    qInfo("%s; matrix %.4f from the swap", c->gyroscope.verdict.c_str(), off);
    QVERIFY(off < 0.01);
  }

  void eachBoardGetsItsLatestCalibrationFromAFolder() {
    // A lab calibrates each board once: a folder of calibrations, the recording's board found by
    // its MAC, the latest made before the trial (not one made after it, not another board's).
    const auto sim = sim::simulate("static", 3, {{"duration_s", 20}, {"sensor_seed", 3}});
    const fs::path dir = fs::temp_directory_path() / "imutrace-test-board-calibrations";
    fs::remove_all(dir);
    fs::create_directories(dir / "calibrations");
    QVERIFY(!sim::writeSimulation(*sim, (dir / "trial").string()));
    const double trial_epoch = 1767225600.0;  // the simulator's start
    Calibration base;
    base.device_address = "D5A1A2B3C4E5";
    const auto save = [&](const char* name, const std::string& board, double days_before, double bias) {
      Calibration c = base;
      c.device_address = board;
      c.recorded_epoch_s = trial_epoch - days_before * 86400;
      c.accelerometer.bias = Eigen::Vector3d::Constant(bias);
      c.accelerometer.fitted = true;
      QVERIFY(!saveCalibration(c, (dir / "calibrations" / name).string()));
    };
    save("old.json", "D5A1A2B3C4E5", 30, 0.1);
    save("latest.json", "D5A1A2B3C4E5", 2, 0.2);
    save("after.json", "D5A1A2B3C4E5", -1, 0.3);
    save("other-board.json", "AAAAAAAAAAAA", 1, 0.4);
    std::ofstream(dir / "calibrations" / "notes.json") << "{\"not\": \"a calibration\"}";
    ImportOptions options;
    options.calibrations_folder = dir / "calibrations";
    const auto trials =
        importInputs({(dir / "trial").string() +
                      "/sim_MetaWear_2026-01-01T00.00.00.000_D5A1A2B3C4E5_Accelerometer_100.000Hz_1.4.5.csv"},
                     {}, options);
    QVERIFY2(trials.ok(), trials.ok() ? "" : trials.error().str().c_str());
    const Trial& t = trials->front();
    QCOMPARE(fs::path(t.calibration).filename().string(), std::string("latest.json"));
    QVERIFY(std::any_of(t.warnings.begin(), t.warnings.end(), [](const Diagnostic& d) {
      return d.message.find("board D5A1A2B3C4E5 applied") != std::string::npos &&
             d.message.find("2.0 days before") != std::string::npos;
    }));
    // The trial file can name the folder too; a calibration it names wins.
    auto file = loadTrialFile((dir / "trial" / "trial.json").string());
    file->calibrations_folder = dir / "calibrations";
    QVERIFY(!saveTrialFile(*file, file->location));
    auto again = loadTrialFile(file->location.string());
    QCOMPARE(again->calibrations_folder->lexically_normal(), dir / "calibrations");
    const auto imported = importTrial(*again);
    QCOMPARE(fs::path(imported->calibration).filename().string(), std::string("latest.json"));
    again->calibration = dir / "calibrations" / "old.json";
    QCOMPARE(fs::path(importTrial(*again)->calibration).filename().string(), std::string("old.json"));
    fs::remove_all(dir);
  }

  void tenSimulatedRecordingsGiveTheDrawnErrors() {
    double worst_accel_bias = 0, worst_accel_shape = 0, worst_gyro_bias = 0, worst_gyro_matrix = 0, worst_hard_iron = 0,
           worst_soft_iron = 0;
    for (unsigned seed = 1; seed <= 10; ++seed) {
      const Recording r = simulatedRecording(seed);
      const auto& p = r.truth.parameters;
      CalibrationOptions options;
      options.gravity_mps2 = p.at("gravity_mps2");
      options.field_T = 1e-6 * Eigen::Vector3d(p.at("field_x_uT"), p.at("field_y_uT"), p.at("field_z_uT")).norm();
      const auto c = calibrate(r.trial, options);
      QVERIFY(c.ok());
      QCOMPARE(c->poses.size(), std::size_t{14});
      QVERIFY2(c->accelerometer.fitted, c->accelerometer.verdict.c_str());
      QVERIFY2(c->magnetometer.fitted, c->magnetometer.verdict.c_str());

      // The data fix M·Mᵀ; the fitted frame may differ from the truth's by a small rotation R,
      // with M⁻¹_fit = R · M⁻¹_true and bias_fit = R · bias_true.
      const sim::DrawnErrors& acc = r.truth.stream(SensorKind::Accelerometer).errors;
      const Eigen::Matrix3d m = c->accelerometer.matrix;
      const Eigen::Matrix3d rotation = m.inverse() * acc.matrix;
      const Eigen::Vector3d mean_bias = 0.5 * (acc.initial_bias + acc.final_bias);  // it walks during the recording
      worst_accel_bias = std::max(worst_accel_bias, (c->accelerometer.bias - rotation * mean_bias).norm());
      worst_accel_shape =
          std::max(worst_accel_shape, largestDifference(m * m.transpose(), acc.matrix * acc.matrix.transpose()));

      // The gyroscope is calibrated into the accelerometer's calibrated frame: M_fit = M_true · Rᵀ.
      const sim::DrawnErrors& gyro = r.truth.stream(SensorKind::Gyroscope).errors;
      QVERIFY2(c->gyroscope.verdict == "ok", c->gyroscope.verdict.c_str());
      const Eigen::Vector3d gyro_truth = rotation * 0.5 * (gyro.initial_bias + gyro.final_bias);
      worst_gyro_bias = std::max(worst_gyro_bias, (c->gyroscope.bias - gyro_truth).cwiseAbs().maxCoeff());
      worst_gyro_matrix =
          std::max(worst_gyro_matrix, largestDifference(c->gyroscope.matrix, gyro.matrix * rotation.transpose()));

      const sim::DrawnErrors& mag = r.truth.stream(SensorKind::Magnetometer).errors;
      const Eigen::Matrix3d mm = c->magnetometer.matrix;
      worst_hard_iron =
          std::max(worst_hard_iron, (mm * c->magnetometer.bias - mag.matrix * mag.initial_bias).cwiseAbs().maxCoeff());
      worst_soft_iron =
          std::max(worst_soft_iron, largestDifference(mm * mm.transpose(), mag.matrix * mag.matrix.transpose()));
    }
    qInfo(
        "worst of 10: accel bias %.5f m/s^2, accel M·Mt %.5f, gyro bias %.4f deg/s, gyro M %.5f, hard iron %.3f uT, "
        "soft iron %.4f",
        worst_accel_bias, worst_accel_shape, worst_gyro_bias * 180 / kPi, worst_gyro_matrix, worst_hard_iron * 1e6,
        worst_soft_iron);
    IMUTRACE_COMPARE_NEAR(worst_accel_bias, 0, 0.005, 0);
    IMUTRACE_COMPARE_NEAR(worst_accel_shape, 0, 2e-3, 0);
    IMUTRACE_COMPARE_NEAR(worst_gyro_bias * 180 / kPi, 0, 0.03, 0);
    IMUTRACE_COMPARE_NEAR(worst_gyro_matrix, 0, 2e-3, 0);
    IMUTRACE_COMPARE_NEAR(worst_hard_iron * 1e6, 0, 0.5, 0);
    IMUTRACE_COMPARE_NEAR(worst_soft_iron, 0, 1e-2, 0);
  }

  void aCalibratedRecordingCalibratesToIdentity() {
    const Recording r = simulatedRecording(21);
    const auto c = calibrate(r.trial, {.gravity_mps2 = r.truth.parameters.at("gravity_mps2"), .field_T = 50.82e-6});
    QVERIFY(c.ok());
    const fs::path file = fs::temp_directory_path() / "imutrace-test-calibration.json";
    QVERIFY(!saveCalibration(*c, file.string()));
    const auto loaded = loadCalibration(file.string());
    QVERIFY(loaded.ok());
    QCOMPARE(largestDifference(loaded->accelerometer.matrix, c->accelerometer.matrix), 0.0);
    Trial calibrated = r.trial;
    applyCalibration(*loaded, calibrated);
    const auto again = calibrate(calibrated, c->inputs);
    IMUTRACE_COMPARE_NEAR(largestDifference(again->accelerometer.matrix, Eigen::Matrix3d::Identity()), 0, 1e-9, 0);
    IMUTRACE_COMPARE_NEAR(again->accelerometer.bias.norm(), 0, 1e-9, 0);
    fs::remove(file);
  }

  void tooFewPosesAreRefusedWithAReason() {
    const Recording r = simulatedRecording(3, {{"poses", 6}});
    const auto c = calibrate(r.trial);
    QVERIFY(c.ok());
    QVERIFY(!c->accelerometer.fitted);
    QCOMPARE(QString::fromStdString(c->accelerometer.verdict),
             QString("6 static poses: at least 9, well spread, are needed for a bias and a 3x3 matrix"));
    QCOMPARE(c->accelerometer.matrix, Eigen::Matrix3d::Identity());
    // Applied, it leaves the accelerometer marked as not calibrated (the filter then starts from
    // an uncalibrated device's σ), the gyroscope's bias as calibrated and its matrix not: without
    // a calibrated accelerometer its turns cannot tell scale and misalignment.
    Trial applied = r.trial;
    applyCalibration(*c, applied);
    QVERIFY(!applied.find(SensorKind::Accelerometer)->calibrated);
    QVERIFY(c->gyroscope.fitted);
    QVERIFY(!c->gyroscope.matrix_fitted);
    QVERIFY(applied.find(SensorKind::Gyroscope)->calibrated);
    QVERIFY(!applied.find(SensorKind::Gyroscope)->matrix_calibrated);
  }

  void aBiasOnlyGyroscopeStaysSoThroughItsFile() {
    const Recording r = simulatedRecording(3, {{"poses", 6}});
    const auto c = calibrate(r.trial);
    QVERIFY(c.ok() && c->gyroscope.fitted && !c->gyroscope.matrix_fitted);
    const fs::path file = fs::temp_directory_path() / "imutrace-test-calibration-bias-only.json";
    QVERIFY(!saveCalibration(*c, file.string()));
    auto loaded = loadCalibration(file.string());
    QVERIFY(loaded.ok() && loaded->gyroscope.fitted && !loaded->gyroscope.matrix_fitted);
    // A file written before "matrix_fitted" says so in its verdict alone; one without a verdict
    // (written by hand) claims M when it is not the axes alone (a signed permutation).
    nlohmann::json old = nlohmann::json::parse(std::ifstream(file));
    old["gyroscope"].erase("matrix_fitted");
    std::ofstream(file) << old.dump();
    loaded = loadCalibration(file.string());
    QVERIFY(loaded.ok() && loaded->gyroscope.fitted && !loaded->gyroscope.matrix_fitted);
    old["gyroscope"].erase("verdict");
    for (const auto& axes : {std::vector<double>{1, 0, 0, 0, 1, 0, 0, 0, 1},
                             {-1, 0, 0, 0, -1, 0, 0, 0, 1},
                             {0, 1, 0, -1, 0, 0, 0, 0, 1}}) {
      old["gyroscope"]["matrix"] = axes;
      std::ofstream(file) << old.dump();
      loaded = loadCalibration(file.string());
      QVERIFY(loaded.ok() && loaded->gyroscope.fitted && !loaded->gyroscope.matrix_fitted);
    }
    old["gyroscope"]["matrix"] = {1.004, 0.002, 0, -0.001, 0.997, 0.003, 0, 0, 1.001};
    std::ofstream(file) << old.dump();
    loaded = loadCalibration(file.string());
    QVERIFY(loaded.ok() && loaded->gyroscope.matrix_fitted);
    old["gyroscope"]["matrix_fitted"] = "no";
    std::ofstream(file) << old.dump();
    loaded = loadCalibration(file.string());
    QVERIFY(!loaded.ok());
    QVERIFY2(loaded.error().message.find("gyroscope.matrix_fitted: expected true or false") != std::string::npos,
             loaded.error().message.c_str());
    fs::remove(file);
  }

  void xsensRecordingAgreesWithItsDatasheet() {
    // SOURCE.md: raw counts; datasheet offsets (33123, 33276, 32360) counts, scales 415/413/415
    // counts per m/s² and 4778/4758/4766 counts per rad/s; gravity there 9.81744 m/s².
    IMUTRACE_REQUIRE_SHARED("imutk-xsens-calib/xsens_acc.mat", acc_file);
    const fs::path gyro_file = acc_file.parent_path() / "xsens_gyro.mat";
    Trial trial;
    trial.name = "xsens";
    for (const auto& [kind, file] :
         {std::pair{SensorKind::Accelerometer, acc_file}, std::pair{SensorKind::Gyroscope, gyro_file}}) {
      std::ifstream in(file);
      SensorStream s;
      s.kind = kind;
      s.name = std::string(sensorKindName(kind));
      s.channel_names = {"x", "y", "z"};
      double t, x, y, z;
      while (in >> t >> x >> y >> z) s.raw_epoch_s.push_back(t), s.values.insert(s.values.end(), {x, y, z});
      trial.streams.push_back(std::move(s));
    }
    auto assembled = assembleTrial("xsens", std::move(trial.streams));
    QVERIFY(assembled.ok());
    const auto c = calibrate(*assembled, {.gravity_mps2 = 9.81744});
    QVERIFY(c.ok());
    qInfo(
        "xsens: %zu poses; accel centre %.1f %.1f %.1f counts, scale %.2f %.2f %.2f counts/(m/s^2); gyro %.0f %.0f "
        "%.0f "
        "counts/(rad/s); verdicts: %s / %s",
        c->poses.size(), (c->accelerometer.matrix * c->accelerometer.bias).x(),
        (c->accelerometer.matrix * c->accelerometer.bias).y(), (c->accelerometer.matrix * c->accelerometer.bias).z(),
        c->accelerometer.matrix(0, 0), c->accelerometer.matrix(1, 1), c->accelerometer.matrix(2, 2),
        c->gyroscope.matrix(0, 0), c->gyroscope.matrix(1, 1), c->gyroscope.matrix(2, 2),
        c->accelerometer.verdict.c_str(), c->gyroscope.verdict.c_str());
    QVERIFY(c->accelerometer.fitted);
    const Eigen::Vector3d centre = c->accelerometer.matrix * c->accelerometer.bias;
    IMUTRACE_COMPARE_NEAR(centre.x(), 33123, 10, 0);
    IMUTRACE_COMPARE_NEAR(centre.y(), 33276, 10, 0);
    IMUTRACE_COMPARE_NEAR(centre.z(), 32360, 10, 0);
    IMUTRACE_COMPARE_NEAR(c->accelerometer.matrix(0, 0), 415, 0, 0.005);
    IMUTRACE_COMPARE_NEAR(c->accelerometer.matrix(1, 1), 413, 0, 0.005);
    IMUTRACE_COMPARE_NEAR(c->accelerometer.matrix(2, 2), 415, 0, 0.005);
    QVERIFY2(c->gyroscope.verdict == "ok", c->gyroscope.verdict.c_str());
    IMUTRACE_COMPARE_NEAR(c->gyroscope.matrix(0, 0), 4778, 0, 0.005);
    IMUTRACE_COMPARE_NEAR(c->gyroscope.matrix(1, 1), 4758, 0, 0.005);
    IMUTRACE_COMPARE_NEAR(c->gyroscope.matrix(2, 2), 4766, 0, 0.005);
  }

  void magnetoSolutionIsReproduced() {
    // SOURCE.md: Magneto's h_calib = A (h_meas − b), b = [28.557458, −39.981060, −27.428035] µT.
    IMUTRACE_REQUIRE_SHARED("mag-magneto-fxos8700/mag-readings.txt", file);
    const auto points = readVectors(file, '\t');
    QCOMPARE(points.size(), std::size_t{324});
    const EllipsoidFit fit = fitEllipsoid(points, 53.29);
    QVERIFY(fit.converged);
    const Eigen::Vector3d magneto_b(28.557458, -39.981060, -27.428035);
    Eigen::Matrix3d magneto_a;
    magneto_a << 0.989575, -0.022220, 0.005152, -0.022220, 0.989327, 0.022216, 0.005152, 0.022216, 1.045404;
    qInfo("hard iron %.3f %.3f %.3f uT, shape difference %.4f", fit.centre_raw.x(), fit.centre_raw.y(),
          fit.centre_raw.z(), largestDifference(shape(fit.matrix.inverse()), shape(magneto_a)));
    IMUTRACE_COMPARE_NEAR((fit.centre_raw - magneto_b).cwiseAbs().maxCoeff(), 0, 0.5, 0);
    IMUTRACE_COMPARE_NEAR(largestDifference(shape(fit.matrix.inverse()), shape(magneto_a)), 0, 1e-2, 0);
  }

  void aPlanarRotationShowsPoorCoverage() {
    // SOURCE.md: mostly a rotation about z; its golden file gives a coverage ratio of 0.19.
    IMUTRACE_REQUIRE_SHARED("mag-nliaudat-hmc5883l-planar/mag_out.txt", file);
    const auto points = readVectors(file, ',');
    const EllipsoidFit fit = fitEllipsoid(points, 515.0);
    std::vector<Eigen::Vector3d> calibrated;
    for (const auto& p : points) calibrated.push_back(fit.matrix.inverse() * p - fit.bias);
    const double coverage = sphereCoverage(calibrated);
    qInfo("planar: coverage %.2f, condition %.3g, rms %.2f %%", coverage, fit.condition,
          100 * fit.rms_residual / 515.0);
    QVERIFY(coverage < 0.5);
  }

  void aFullSphereRecordingFitsWell() {
    IMUTRACE_REQUIRE_SHARED("mpu6050-hmc5883l-rotations-sunsided/full-sphere/hmc5883l_compass.csv", file);
    GenericCsvFormat format;
    format.sensors = {{SensorKind::Magnetometer, {"x", "y", "z"}, ""}};
    auto streams = readGenericCsv(file.string(), format);
    QVERIFY2(streams.ok(), streams.ok() ? "" : streams.error().str().c_str());
    std::vector<Eigen::Vector3d> points;
    for (std::size_t i = 0; i < streams->front().size(); ++i) points.push_back(streams->front().vector3(i));
    const EllipsoidFit fit = fitEllipsoid(points, 50e-6);
    std::vector<Eigen::Vector3d> calibrated;
    for (const auto& p : points) calibrated.push_back(fit.matrix.inverse() * p - fit.bias);
    qInfo("full sphere: coverage %.2f, rms %.2f %%, condition %.3g", sphereCoverage(calibrated),
          100 * fit.rms_residual / 50e-6, fit.condition);
    QVERIFY(fit.converged);
    QVERIFY(sphereCoverage(calibrated) > 0.7);
    QVERIFY(fit.rms_residual < 0.03 * 50e-6);
  }
};

QTEST_GUILESS_MAIN(TestCalibration)
#include "test_calibration.moc"
