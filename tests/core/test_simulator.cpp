// The simulator against closed forms and against itself: perfect sensors integrate back to the
// truth, the rigs' geometry is the thesis's, errors have the statistics asked for, and its
// MetaBase export imports back with the clock it was made with.
#include <QTest>
#include <fstream>
#include <sstream>

#include "imutrace/conventions.hpp"
#include "imutrace/io/simulation_files.hpp"
#include "imutrace/io/trial_file.hpp"
#include "imutrace/nav/measurements.hpp"
#include "imutrace/sim/simulator.hpp"
#include "test_support.hpp"

using namespace imutrace;
using namespace imutrace::sim;
namespace fs = std::filesystem;

namespace {

Simulation run(const std::string& scenario, unsigned seed, const Parameters& overrides) {
  auto s = simulate(scenario, seed, overrides);
  if (!s) qFatal("%s", s.error().str().c_str());
  return std::move(*s);
}

/// Strapdown over the perfect outputs: trapezoidal in rate (each sample is the mean over its
/// interval, centred on it) with the exact rotation vector, trapezoidal in specific force.
/// Returns the largest position error against the truth up to trial time `until_s`, metres.
double integrateAndCompare(const Simulation& s, double until_s) {
  const SimulatedStream& acc = s.stream(SensorKind::Accelerometer);
  const SimulatedStream& gyro = s.stream(SensorKind::Gyroscope);
  const Eigen::Vector3d g = gravity_global_mps2(s.parameters.at("gravity_mps2"));
  Quaternion q = s.truth.front().state.q_global_imu;
  Eigen::Vector3d v = s.truth.front().state.v_global_mps, p = s.truth.front().state.p_global_m;
  double worst = 0;
  for (std::size_t k = 0; k + 1 < acc.values.size() && s.truth[k + 1].time_s <= until_s; ++k) {
    const double dt = acc.true_time_s[k + 1] - acc.true_time_s[k];
    const Eigen::Vector3d rotation = 0.5 * (gyro.values[k] + gyro.values[k + 1]) * dt;
    const Quaternion q_next =
        (q * Quaternion(Eigen::AngleAxisd(rotation.norm(),
                                          rotation.norm() > 0 ? rotation.normalized() : Eigen::Vector3d::UnitX())))
            .normalized();
    const Eigen::Vector3d a0 = q * acc.values[k] + g, a1 = q_next * acc.values[k + 1] + g;
    const Eigen::Vector3d v_next = v + 0.5 * (a0 + a1) * dt;
    p += 0.5 * (v + v_next) * dt + (a0 - a1) * dt * dt / 12.0;
    v = v_next;
    q = q_next;
    worst = std::max(worst, (p - s.truth[k + 1].state.p_global_m).norm());
  }
  return worst;
}

std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

class TestSimulator : public QObject {
  Q_OBJECT
 private slots:
  void perfectSensorsIntegrateBackToTheTruth_data() {
    QTest::addColumn<QString>("scenario");
    QTest::addColumn<double>("rate_hz");
    QTest::newRow("rail-straight") << "rail-straight" << 100.0;
    QTest::newRow("rail-roll") << "rail-roll" << 100.0;
    // Spinning at 2 rad/s on a rolling rail, the interval means need coning and sculling
    // corrections at 100 Hz (the trajectory engine's job); at 1 kHz this integrator suffices.
    QTest::newRow("rail-spin at 1 kHz") << "rail-spin" << 1000.0;
    QTest::newRow("pipe at 1 kHz") << "pipe" << 1000.0;
    // Turned while the tremor shakes it about the other axes (6 cm off at 100 Hz), likewise.
    QTest::newRow("hand-turns at 1 kHz") << "hand-turns" << 1000.0;
  }
  void perfectSensorsIntegrateBackToTheTruth() {
    QFETCH(QString, scenario);
    QFETCH(double, rate_hz);
    const Simulation s = run(scenario.toStdString(), 1, {{"perfect", 1}, {"imu_rate_hz", rate_hz}});
    // The pipe's exit and landing are jumps in acceleration: the sample across each carries a
    // velocity error of about jump · T / 10 into the rest, so the comparison ends at rest.
    const double until = scenario == "pipe" ? s.events.back().time_s : s.truth.back().time_s;
    IMUTRACE_COMPARE_NEAR(integrateAndCompare(s, until), 0.0, 0.002, 0);
  }

  void railRollMovesTheImuAsTheThesisSays() {
    // IMU 0.18 m above the roll axis, rail at 30°: 9 cm sideways and 2.41 cm down.
    const Simulation s = run("rail-roll", 1, {{"perfect", 1}});
    double min_y = 0, min_z = 0, max_x = 0;
    for (const auto& t : s.truth) {
      min_y = std::min(min_y, t.state.p_global_m.y());
      min_z = std::min(min_z, t.state.p_global_m.z());
      max_x = std::max(max_x, t.state.p_global_m.x());
    }
    IMUTRACE_COMPARE_NEAR(min_y, -0.09, 2e-4, 0);
    IMUTRACE_COMPARE_NEAR(min_z, -0.0241, 2e-4, 0);
    IMUTRACE_COMPARE_NEAR(max_x, 1.25, 1e-6, 0);
    IMUTRACE_COMPARE_NEAR(s.truth.back().state.p_global_m.norm(), 0.0, 1e-9, 0);  // round trip
  }

  void thePipeRideStaysInThePipeExitsAndFalls() {
    const Simulation s = run("pipe", 1, {{"perfect", 1}});
    const auto event = [&](const char* name) {
      return std::find_if(s.events.begin(), s.events.end(), [&](const auto& e) { return e.name == name; })->time_s;
    };
    const double exit = event("pipe_exit"), landing = event("landing");
    const Eigen::Vector3d d = Eigen::Vector3d::UnitY();  // the thesis's pipe runs along global Y
    const auto& acc = s.stream(SensorKind::Accelerometer);
    double peak_speed = 0;
    for (std::size_t k = 0; k < s.truth.size(); ++k) {
      const auto& t = s.truth[k];
      const Eigen::Vector3d p = t.state.p_global_m;
      if (t.time_s <= exit) {
        QVERIFY2((p - p.dot(d) * d).norm() < 0.01, "outside the 20 mm pipe");
        peak_speed = std::max(peak_speed, t.state.v_global_mps.norm());
      }
      // In free fall the accelerometer feels nothing (0 g), away from the exit's and the landing's edges.
      if (t.time_s > exit + 0.02 && t.time_s < landing - 0.02) IMUTRACE_COMPARE_NEAR(acc.values[k].norm(), 0, 1e-6, 0);
    }
    IMUTRACE_COMPARE_NEAR(peak_speed, 3.4, 0.1, 0);
    const auto at_exit = std::find_if(s.truth.begin(), s.truth.end(), [&](const auto& t) { return t.time_s >= exit; });
    IMUTRACE_COMPARE_NEAR(at_exit->state.p_global_m.dot(d), 3.0, 0.04, 0);
    // The fall: 0.45 m below the exit, then the landing's own travel.
    const Eigen::Vector3d end = s.truth.back().state.p_global_m;
    QVERIFY(end.z() < -0.45 && end.z() > -0.6);
    QVERIFY(end.dot(d) > 3.5);
  }

  void aStaticImuFeelsTheLocalGravity() {
    const Simulation s =
        run("static", 1, {{"perfect", 1}, {"duration_s", 10}, {"mount_roll_deg", 25}, {"gravity_mps2", 9.8017}});
    for (const auto& f : s.stream(SensorKind::Accelerometer).values) IMUTRACE_COMPARE_NEAR(f.norm(), 9.8017, 1e-9, 0);
    // Roll of 25° about x: f_imu = (0, g sin 25°, g cos 25°).
    const Eigen::Vector3d f = s.stream(SensorKind::Accelerometer).values.front();
    IMUTRACE_COMPARE_NEAR(std::atan2(f.y(), f.z()), 25 * kPi / 180, 1e-9, 0);
  }

  void noiseHasTheDensityAskedFor() {
    // Static, no bias walk: the sample standard deviation is density · √rate.
    const Simulation s =
        run("static", 4, {{"duration_s", 300}, {"gyro_bias_walk_dps_per_rts", 0}, {"accel_bias_walk_ug_per_rts", 0}});
    for (const SensorKind kind : {SensorKind::Accelerometer, SensorKind::Gyroscope}) {
      const auto& values = s.stream(kind).values;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
      for (const auto& v : values) mean += v;
      mean /= static_cast<double>(values.size());
      for (const auto& v : values) sq += (v - mean).cwiseAbs2();
      const double sigma = std::sqrt(sq.x() / static_cast<double>(values.size()));
      const double expected =
          kind == SensorKind::Accelerometer ? 180e-6 * kStandardGravity_mps2 * 10 : 0.008 * kPi / 180 * 10;
      IMUTRACE_COMPARE_NEAR(sigma, expected, 0, 0.05);
    }
  }

  void sameSeedSameBytesOtherSeedOtherBytes() {
    const fs::path a = fs::temp_directory_path() / "imutrace-sim-a", b = fs::temp_directory_path() / "imutrace-sim-b",
                   c = fs::temp_directory_path() / "imutrace-sim-c";
    for (const auto& d : {a, b, c}) fs::remove_all(d);
    QVERIFY(!writeSimulation(run("rail-spin", 7, {}), a.string()));
    QVERIFY(!writeSimulation(run("rail-spin", 7, {}), b.string()));
    QVERIFY(!writeSimulation(run("rail-spin", 8, {}), c.string()));
    std::size_t files = 0;
    for (const auto& entry : fs::directory_iterator(a)) {
      ++files;
      const std::string name = entry.path().filename().string();
      QVERIFY2(readAll(entry.path()) == readAll(b / name), name.c_str());
      if (name.find("Accelerometer") != std::string::npos) QVERIFY(readAll(entry.path()) != readAll(c / name));
    }
    QCOMPARE(files, std::size_t{6});
    for (const auto& d : {a, b, c}) fs::remove_all(d);
  }

  void theExportImportsBackWithItsClock() {
    const fs::path dir = fs::temp_directory_path() / "imutrace-sim-import";
    fs::remove_all(dir);
    const Simulation s = run("rail-roll", 2, {{"imu_drift_ppm", 180}, {"lost_fraction", 0.004}});
    QVERIFY(!writeSimulation(s, dir.string()));
    auto file = loadTrialFile((dir / "trial.json").string());
    QVERIFY2(file.ok(), file.ok() ? "" : file.error().str().c_str());
    QCOMPARE(file->landmark_distances_m.size(), std::size_t{8});
    QCOMPARE(file->path->length_m, 1.25);
    auto trial = importTrial(*file);
    QVERIFY2(trial.ok(), trial.ok() ? "" : trial.error().str().c_str());
    const SensorStream* acc = trial->find(SensorKind::Accelerometer);
    const SimulatedStream& truth_acc = s.stream(SensorKind::Accelerometer);
    QCOMPARE(acc->size(), truth_acc.values.size());
    // 38 s of stamps late by 2-18 ms in packets of 4: the slope is known to about 7 ppm (1σ).
    IMUTRACE_COMPARE_NEAR(acc->clock.drift_ppm, 180.0, 25.0, 0);
    // Lost packets are found with their length (the truth: gaps in the true sample times).
    std::size_t lost = 0;
    for (std::size_t k = 1; k < truth_acc.true_time_s.size(); ++k) {
      lost += static_cast<std::size_t>(
          std::llround((truth_acc.true_time_s[k] - truth_acc.true_time_s[k - 1]) * 100 * (1 - 180e-6)) - 1);
    }
    QVERIFY(lost > 0);
    QCOMPARE(acc->clock.dropped, lost);
    // Corrected times against the true sample instants: the clock follows the lower envelope, so
    // only the least latency (2 ms) and the rounding remain.
    double worst = 0;
    for (std::size_t k = 0; k < acc->size(); ++k) {
      worst = std::max(worst, std::abs(acc->time_s[k] - (truth_acc.true_time_s[k] - s.sim_time_of_trial_origin_s)));
    }
    IMUTRACE_COMPARE_NEAR(worst, 0.0, 0.004, 0);
    // Values as MetaBase rounds them: 0.001 g.
    IMUTRACE_COMPARE_NEAR(acc->value(100, 2), truth_acc.values[100].z(), 0.0005 * kStandardGravity_mps2, 0);
    fs::remove_all(dir);
  }

  void magnetsShowAsPeaksWhereTheyAre() {
    const Simulation s = run("rail-straight", 3, {{"perfect", 1}, {"round_trip", 0}});
    const SimulatedStream& mag = s.stream(SensorKind::Magnetometer);
    const Eigen::Vector3d earth(20.5e-6, 0, -46.5e-6);
    std::size_t found = 0;
    for (std::size_t k = 1; k + 1 < mag.values.size(); ++k) {
      const double b = mag.values[k].norm();
      if (b > mag.values[k - 1].norm() && b >= mag.values[k + 1].norm() && b > earth.norm() + 50e-6) {
        // Where was the IMU then? The nearest magnet must be within a centimetre.
        const double t = mag.true_time_s[k];
        const auto at = std::min_element(s.truth.begin(), s.truth.end(), [&](const auto& x, const auto& y) {
          return std::abs(x.time_s + s.sim_time_of_trial_origin_s - t) <
                 std::abs(y.time_s + s.sim_time_of_trial_origin_s - t);
        });
        const Eigen::Vector3d p = at->state.p_global_m;
        double nearest = 1;
        for (const double d : s.magnet_distances_m) nearest = std::min(nearest, std::abs(p.x() - d));
        QVERIFY2(nearest < 0.01, qPrintable(QString("peak at x = %1").arg(p.x())));
        ++found;
      }
    }
    QCOMPARE(found, s.magnet_distances_m.size());
  }

  void aTiltedMagnetsPeakLiesOffIt() {
    // Magnets 8 cm below the rail: pointing up, each pass peaks over its magnet; with the moments
    // tilted by up to 60°, any way, the dipole's field peaks off it along the path, by up to
    // 0.21 of the depth (17 mm; the RMS over such tilts is 0.105 of it, from the dipole's field).
    const auto shifts = [&](double tilt_deg) {
      const Simulation s =
          run("rail-straight", 3,
              {{"perfect", 1}, {"round_trip", 0}, {"magnet_depth_m", 0.08}, {"magnet_tilt_max_deg", tilt_deg}});
      const SimulatedStream& mag = s.stream(SensorKind::Magnetometer);
      const Eigen::Vector3d earth(20.5e-6, 0, -46.5e-6);  // the IMU level, along x: its frame is the rail's
      std::vector<double> out;
      for (std::size_t k = 1; k + 1 < mag.values.size(); ++k) {
        const double b = (mag.values[k] - earth).norm();
        if (b > (mag.values[k - 1] - earth).norm() && b >= (mag.values[k + 1] - earth).norm() && b > 3e-6) {
          const double t = mag.true_time_s[k] - s.sim_time_of_trial_origin_s;
          const auto at = std::min_element(s.truth.begin(), s.truth.end(), [&](const auto& x, const auto& y) {
            return std::abs(x.time_s - t) < std::abs(y.time_s - t);
          });
          double nearest = 1;
          for (const double d : s.magnet_distances_m) {
            if (std::abs(at->state.p_global_m.x() - d) < std::abs(nearest)) nearest = at->state.p_global_m.x() - d;
          }
          out.push_back(std::abs(nearest));
        }
      }
      if (out.size() != s.magnet_distances_m.size())
        qFatal("%zu peaks for %zu magnets", out.size(), s.magnet_distances_m.size());
      return out;
    };
    // Within its sample (5 mm at the rail's 0.125 m/s; measured 1.2-3.8 mm pointing up, up to 11
    // mm tilted).
    const std::vector<double> up = shifts(0), tilted = shifts(60);
    QVERIFY(*std::max_element(up.begin(), up.end()) <= 0.004);
    QVERIFY(*std::max_element(tilted.begin(), tilted.end()) <= nav::magnetPeakShift_m(60 * kDegree_rad, 0.08) + 0.004);
    QVERIFY(*std::max_element(tilted.begin(), tilted.end()) > 0.008);
  }

  void leaningMagnetsChangeOnlyTheMagnetometerAndTheTrialSaysSo() {
    // The magnets' draws have a stream of their own: the inertial sensors' bytes stay.
    const Simulation plain = run("rail-straight", 3, {}),
                     leaning = run("rail-straight", 3, {{"magnet_depth_max_m", 0.1}, {"magnet_tilt_max_deg", 60}});
    QVERIFY(plain.stream(SensorKind::Accelerometer).values == leaning.stream(SensorKind::Accelerometer).values);
    QVERIFY(plain.stream(SensorKind::Gyroscope).values == leaning.stream(SensorKind::Gyroscope).values);
    QVERIFY(plain.stream(SensorKind::Magnetometer).values != leaning.stream(SensorKind::Magnetometer).values);
    // The trial file states them as a lab would: the deepest, and the lean; a pipe without them
    // states nothing.
    const auto dir = fs::temp_directory_path() / "imutrace-test-simulator-magnets";
    QVERIFY(!writeSimulation(leaning, (dir / "leaning").string()));
    QVERIFY(!writeSimulation(run("pipe", 3, {}), (dir / "pipe").string()));
    const auto leaning_file = loadTrialFile((dir / "leaning" / "trial.json").string());
    const auto pipe_file = loadTrialFile((dir / "pipe" / "trial.json").string());
    QVERIFY(leaning_file.ok() && pipe_file.ok());
    QCOMPARE(leaning_file->document["filter"]["magnet_offset_m"].get<double>(), 0.1);
    QCOMPARE(leaning_file->document["filter"]["magnet_tilt_max_deg"].get<double>(), 60.0);
    QVERIFY(!pipe_file->document.contains("filter"));
    fs::remove_all(dir);
  }

  void calibrationHoldsEveryPoseStill() {
    const Simulation s = run("calibration", 5, {{"perfect", 1}});
    const auto& acc = s.stream(SensorKind::Accelerometer);
    std::size_t still = 0;
    for (std::size_t k = 0; k < acc.values.size(); ++k) {
      if (s.stream(SensorKind::Gyroscope).values[k].norm() < 1e-9) {
        IMUTRACE_COMPARE_NEAR(acc.values[k].norm(), 9.8017, 1e-6, 0);
        ++still;
      }
    }
    QVERIFY(still > acc.values.size() / 2);
    QCOMPARE(s.events.size(), std::size_t{14});
  }

  void unknownScenarioOrParameterIsRefused() {
    QCOMPARE(
        QString::fromStdString(simulate("pipe-organ", 1).error().message),
        QString(
            "unknown scenario 'pipe-organ' (known: calibration, hand-turns, pipe, rail-roll, rail-spin, rail-straight, "
            "static)"));
    QCOMPARE(QString::fromStdString(simulate("static", 1, {{"length_m", 2}}).error().message),
             QString("scenario 'static' has no parameter 'length_m'"));
  }
};

QTEST_GUILESS_MAIN(TestSimulator)
#include "test_simulator.moc"
