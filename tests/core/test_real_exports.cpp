// MetaWear exports as the apps and labs write them (issue: real recordings). Each file is
// written here from a description of what was seen in public exports: its name, header, line
// endings, time grid, losses and packets, then imported as a user would.
#include <QTest>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include "imutrace/conventions.hpp"
#include "imutrace/io/recordings.hpp"
#include "imutrace/timing/timing_report.hpp"
#include "test_support.hpp"

using namespace imutrace;
namespace fs = std::filesystem;

namespace {

/// A fresh folder under the temporary one.
fs::path folder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("imutrace-test-exports-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// Writes a MetaBase-style file: `header`, then one row a sample with the epoch (ms), a local
/// time, the elapsed seconds and `channels` values (a slow sine per channel, so they are numbers
/// of the right size).
void writeExport(const fs::path& file, const std::string& header, const std::vector<long long>& epochs_ms,
                 std::size_t channels, double amplitude = 1.0, const char* newline = "\n") {
  std::ofstream out(file, std::ios::binary);
  out << header << newline;
  char row[256];
  for (std::size_t i = 0; i < epochs_ms.size(); ++i) {
    int n = std::snprintf(row, sizeof row, "%lld,2024-06-18T10.28.22.075,%.3f", epochs_ms[i],
                          static_cast<double>(epochs_ms[i] - epochs_ms[0]) * 1e-3);
    for (std::size_t c = 0; c < channels; ++c)
      n += std::snprintf(row + n, sizeof row - static_cast<std::size_t>(n), ",%.4f",
                         amplitude * (c == 0 ? 1.0 : 0.1 * std::sin(0.01 * static_cast<double>(i + c))));
    out.write(row, n);
    out << newline;
  }
}

/// Epochs on an exact grid of `period_ms` from `start`, every sample kept.
std::vector<long long> grid(long long start, long long period_ms, std::size_t samples) {
  std::vector<long long> e;
  for (std::size_t i = 0; i < samples; ++i) e.push_back(start + static_cast<long long>(i) * period_ms);
  return e;
}

/// Removes `gaps` runs of 1 to `longest` samples at random places (never the first or the last,
/// never touching each other) and returns the samples removed.
std::size_t lose(std::vector<long long>& e, std::size_t gaps, std::size_t longest, unsigned seed) {
  std::mt19937 rng(seed);
  std::set<std::size_t> lost;
  std::size_t placed = 0;
  while (placed < gaps) {
    const std::size_t at = 2 + rng() % (e.size() - 10), length = 1 + rng() % longest;
    bool clear = true;
    for (std::size_t i = at - 1; i <= at + length; ++i) clear = clear && !lost.contains(i);
    if (!clear) continue;
    for (std::size_t i = at; i < at + length; ++i) lost.insert(i);
    ++placed;
  }
  std::vector<long long> kept;
  for (std::size_t i = 0; i < e.size(); ++i)
    if (!lost.contains(i)) kept.push_back(e[i]);
  e = kept;
  return lost.size();
}

const SensorStream& stream(const Trial& t, const std::string& name) {
  for (const auto& s : t.streams)
    if (s.name == name) return s;
  qFatal("no %s stream", name.c_str());
}

}  // namespace

class TestRealExports : public QObject {
  Q_OBJECT
 private slots:
  void androidFusionExportsWithoutARateAreOneRecording() {
    // MetaBase for Android 1.7.x: fusion outputs named without a rate, a space inside the
    // sensor's name, a label ending in a space, and a header with a space before z.
    const fs::path dir = folder("android-fusion");
    const std::string stem = "LABEL _2023-04-18T13.14.58.901_DED8E217A5EE_";
    const auto e = grid(1681816498901, 10, 1000);
    writeExport(dir / (stem + "Quaternion_1.7.2.csv"),
                "epoch (ms),time (03:00),elapsed (s),w (number),x (number),y (number), z (number)", e, 4);
    writeExport(dir / (stem + "Linear Acceleration_1.7.2.csv"),
                "epoch (ms),time (03:00),elapsed (s),x-axis (g),y-axis (g),z-axis (g)", e, 3, 0.01);
    writeExport(dir / (stem + "Euler Angles_1.7.2.csv"),
                "epoch (ms),time (03:00),elapsed (s),pitch (deg),roll (deg),yaw (deg),heading (deg)", e, 4, 10);
    writeExport(dir / (stem + "Corrected Acceleration_1.7.2.csv"),
                "epoch (ms),time (03:00),elapsed (s),x-axis (g),y-axis (g),z-axis (g)", e, 3);
    const auto trials = importInputs({dir.string()});
    QVERIFY2(trials.ok(), trials.ok() ? "" : trials.error().str().c_str());
    QCOMPARE(trials->size(), std::size_t{1});
    const Trial& t = trials->front();
    QCOMPARE(t.name, std::string("LABEL 2023-04-18T13.14.58.901"));
    QCOMPARE(t.streams.size(), std::size_t{4});
    const SensorStream& q = stream(t, "quaternion");
    QCOMPARE(q.kind, SensorKind::OrientationQuaternion);
    QVERIFY((q.channel_names == std::vector<std::string>{"w", "x", "y", "z"}));
    QCOMPARE(stream(t, "linear-acceleration").kind, SensorKind::LinearAcceleration);
    QCOMPARE(stream(t, "euler-angles").kind, SensorKind::EulerAngles);
    IMUTRACE_COMPARE_NEAR(stream(t, "euler-angles").value(0, 0), 10 * kPi / 180, 1e-12, 0);  // degrees to radians
    QCOMPARE(stream(t, "corrected-acceleration").kind, SensorKind::CorrectedAcceleration);
    // No raw accelerometer: the corrected one is the trial's specific force (and its time 0).
    QVERIFY(t.find(SensorKind::Accelerometer) == nullptr);
    QCOMPARE(t.specificForce()->kind, SensorKind::CorrectedAcceleration);
    QVERIFY(t.usesCorrectedStreams());
    IMUTRACE_COMPARE_NEAR(q.clock.rate_hz(), 100.0, 0, 1e-9);  // from the data: no rate in the names
    QCOMPARE(q.provenance.firmware, std::string("1.7.2"));
  }

  void iosExportsWithoutRateOrFirmwareKeepTheirKinds() {
    // MetaBase 5 for iOS/macOS: LABEL_START_MAC_Sensor.csv, `epoc (ms),timestamp (+0300)`, CRLF.
    const fs::path dir = folder("ios");
    const std::string stem = "LABEL_2024-06-18T10.28.22.075_E15561CB9161_";
    const auto e = grid(1718695702075, 10, 800);
    const std::string axes = "elapsed (s),x-axis (g),y-axis (g),z-axis (g)";
    writeExport(dir / (stem + "LinearAcceleration.csv"), "epoc (ms),timestamp (+0200)," + axes, e, 3, 0.01, "\r\n");
    writeExport(dir / (stem + "Accelerometer.csv"), "epoc (ms),timestamp (+0200)," + axes, e, 3, 1.0, "\r\n");
    writeExport(dir / (stem + "Gravity.csv"), "epoc (ms),timestamp (+0200)," + axes, e, 3, 1.0, "\r\n");
    writeExport(dir / (stem + "Quaternion.csv"),
                "epoc (ms),timestamp (+0300),elapsed (s),w (number),x (number),y (number),z (number)", e, 4, 1.0,
                "\r\n");
    const auto trials = importInputs({dir.string()});
    QVERIFY2(trials.ok(), trials.ok() ? "" : trials.error().str().c_str());
    QCOMPARE(trials->size(), std::size_t{1});
    const Trial& t = trials->front();
    QCOMPARE(t.streams.size(), std::size_t{4});
    // Linear acceleration and gravity are not the accelerometer (integrating them as specific
    // force would be wrong by a whole g).
    QCOMPARE(stream(t, "linear-acceleration").kind, SensorKind::LinearAcceleration);
    QCOMPARE(stream(t, "gravity").kind, SensorKind::Gravity);
    QCOMPARE(stream(t, "accelerometer").kind, SensorKind::Accelerometer);
    QCOMPARE(stream(t, "quaternion").kind, SensorKind::OrientationQuaternion);
    QCOMPARE(t.specificForce()->name, std::string("accelerometer"));
    QCOMPARE(stream(t, "quaternion").provenance.device_address, std::string("E15561CB9161"));
    QVERIFY(stream(t, "quaternion").provenance.firmware.empty());
  }

  void boardsRecordedTogetherAreOneTrialEachAndEveryLossIsCounted() {
    // Four boards streamed together: the label and start shared, board and MAC their own; the
    // epochs on an exact 10 ms grid; one board lost 17 % in 901 gaps of 1-5 samples.
    const fs::path dir = folder("boards");
    const std::vector<std::pair<std::string, std::string>> boards{{"MetaWear61", "E15561CB9161"},
                                                                  {"MetaWear62", "E15561CB9162"},
                                                                  {"MetaWear63", "F2A3B4C5D6E7"},
                                                                  {"MetaWear64", "C0FFEE000064"}};
    std::size_t lost = 0, gaps = 0;
    for (std::size_t b = 0; b < boards.size(); ++b) {
      auto e = grid(1706112209677, 10, 18000);
      if (b == 1) lost = lose(e, gaps = 901, 5, 3);
      writeExport(dir / ("LABEL_" + boards[b].first + "_2024-01-24T17.03.29.677_" + boards[b].second +
                         "_Quaternion_100.000Hz_1.7.3.csv"),
                  "epoch (ms),time (03:00),elapsed (s),w (number),x (number),y (number), z (number)", e, 4);
    }
    const auto trials = importInputs({dir.string()});
    QVERIFY2(trials.ok(), trials.ok() ? "" : trials.error().str().c_str());
    QCOMPARE(trials->size(), std::size_t{4});
    std::set<std::string> trial_names;
    for (const auto& t : *trials) trial_names.insert(t.name);
    QVERIFY(trial_names.contains("LABEL MetaWear62 E15561CB9162"));
    QCOMPARE(trial_names.size(), std::size_t{4});
    for (const auto& t : *trials) {
      const ClockFit& c = t.streams.front().clock;
      IMUTRACE_COMPARE_NEAR(c.rate_hz(), 100.0, 0, 1e-9);
      if (t.name.find("MetaWear62") != std::string::npos) {
        QVERIFY(lost > 2500);  // 17 % of 18 000
        QCOMPARE(c.dropped, lost);
        QCOMPARE(c.drops.size(), gaps);
        QCOMPARE(c.ambiguous_gaps, std::size_t{0});
        QCOMPARE(std::string(timestampNoiseName(c.noise)), std::string("grid"));
      } else {
        QCOMPARE(c.dropped, std::size_t{0});
      }
    }
  }

  void aShortPhoneExportWithLossesKeepsItsRate() {
    // 10 s, 24 samples lost in 10 gaps.
    const fs::path dir = folder("phone");
    auto e = grid(1700000000000, 10, 1000);
    const std::size_t lost = lose(e, 10, 4, 8);
    writeExport(dir / "phone_MetaWear_2023-11-14T22.13.20.000_D1D2D3D4D5D6_Accelerometer_100.000Hz_1.7.0.csv",
                "epoch (ms),time (01:00),elapsed (s),x-axis (g),y-axis (g),z-axis (g)", e, 3);
    const auto trials = importInputs({dir.string()});
    QVERIFY(trials.ok());
    const ClockFit& c = trials->front().streams.front().clock;
    IMUTRACE_COMPARE_NEAR(c.rate_hz(), 100.0, 0, 1e-9);
    QCOMPARE(c.dropped, lost);
    QCOMPARE(c.drops.size(), std::size_t{10});
  }

  void lowRateExportsInPacketsOfThreeKeepTheirRate() {
    // MetaBase's 12.5 Hz exports stamp three samples with one epoch (a packet every 240 ms); a
    // later version steps 79-81 ms.
    const fs::path dir = folder("low-rate");
    std::vector<long long> packets, stepped;
    for (std::size_t i = 0; i < 600; ++i) packets.push_back(1547832339908 + static_cast<long long>(i / 3) * 240);
    std::mt19937 rng(5);
    for (std::size_t i = 0; i < 600; ++i)
      stepped.push_back(1547832339908 + static_cast<long long>(i) * 80 + static_cast<long long>(rng() % 3) - 1);
    writeExport(dir / "A_MetaWear_2019-01-18T18.25.39.908_C42732BE255C_Accelerometer_12.500Hz_1.4.4.csv",
                "epoch (ms),time (01:00),elapsed (s),x-axis (g),y-axis (g),z-axis (g)", packets, 3);
    writeExport(dir / "B_MetaWear_2019-01-18T18.35.39.908_C42732BE255C_Accelerometer_12.500Hz_1.5.0.csv",
                "epoch (ms),time (01:00),elapsed (s),x-axis (g),y-axis (g),z-axis (g)", stepped, 3);
    const auto trials = importInputs({dir.string()});
    QVERIFY(trials.ok());
    QCOMPARE(trials->size(), std::size_t{2});
    for (const auto& t : *trials) {
      const ClockFit& c = t.streams.front().clock;
      IMUTRACE_COMPARE_NEAR(c.rate_hz(), 12.5, 0, 1e-6);
      QCOMPARE(c.dropped, std::size_t{0});
    }
  }

  void aKilohertzLogWithNanosecondStampsHasOnlyItsRealGaps() {
    // An industrial IMU's CSV: nanosecond stamps with steps of up to 1.017 ms, no loss; another
    // with three real gaps of 40, 7 and 14 ms (58 samples).
    const fs::path dir = folder("khz");
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> jitter(-0.017e-3, 0.017e-3);
    for (const bool with_gaps : {false, true}) {
      std::ofstream out(dir / (with_gaps ? "gaps.csv" : "clean.csv"));
      out << "timestamp_ns,acc_x,acc_y,acc_z,gyro_x,gyro_y,gyro_z\n";
      for (long long i = 0; i < 20000; ++i) {
        if (with_gaps && ((i > 5000 && i < 5040) || (i > 9000 && i < 9007) || (i > 15000 && i < 15014))) continue;
        const double t = 1.6e9 + static_cast<double>(i) * 1e-3 + jitter(rng);
        out << std::llround(t * 1e9) << ",0.01,0.02,0.98,0.001,-0.002,0.003\n";
      }
    }
    for (const bool with_gaps : {false, true}) {
      GenericCsvFormat f;
      f.sensors = {{SensorKind::Accelerometer, {"acc_x", "acc_y", "acc_z"}, "g"},
                   {SensorKind::Gyroscope, {"gyro_x", "gyro_y", "gyro_z"}, "rad/s"}};
      const auto trial = importSingleCsv((dir / (with_gaps ? "gaps.csv" : "clean.csv")).string(), f);
      QVERIFY2(trial.ok(), trial.ok() ? "" : trial.error().str().c_str());
      const ClockFit& c = trial->streams.front().clock;
      IMUTRACE_COMPARE_NEAR(c.rate_hz(), 1000.0, 0, 1e-6);
      QCOMPARE(c.dropped, std::size_t{with_gaps ? 58u : 0u});
      QCOMPARE(c.drops.size(), std::size_t{with_gaps ? 3u : 0u});
    }
  }

  void labScriptsFilesAreReadAsTheirColumnsSay() {
    const fs::path dir = folder("scripts");
    // A headerless epoch_ms,elapsed_ms,x,y,z mapped as a gyroscope: the epoch is milliseconds.
    {
      std::ofstream out(dir / "sdk.csv");
      for (long long i = 0; i < 500; ++i) out << 1700000000000 + 10 * i << "," << 10 * i << ",1.5,-0.5,0.25\n";
    }
    GenericCsvFormat f{
        .header = false, .time_column = "1", .sensors = {{SensorKind::Gyroscope, {"3", "4", "5"}, "deg/s"}}};
    const auto sdk = importSingleCsv((dir / "sdk.csv").string(), f);
    QVERIFY2(sdk.ok(), sdk.ok() ? "" : sdk.error().str().c_str());
    IMUTRACE_COMPARE_NEAR(sdk->streams.front().clock.rate_hz(), 100.0, 0, 1e-9);
    // Relative milliseconds without a unit are refused, not read as seconds.
    f.time_column = "2";
    const auto elapsed = importSingleCsv((dir / "sdk.csv").string(), f);
    QVERIFY(!elapsed.ok());
    QVERIFY2(elapsed.error().message.find("--time-unit ms") != std::string::npos, elapsed.error().message.c_str());

    // A long format: rows of acc, gyro and mag interleaved, mag in µT.
    {
      std::ofstream out(dir / "long.csv");
      out << "utc_iso,epoch_ms,sensor,x,y,z,activity\n";
      for (long long i = 0; i < 300; ++i) {
        const long long t = 1700000000000 + 20 * i;
        out << "2023-11-14T22:13:20Z," << t << ",acc,0.01,0.02,0.99,rest\n";
        out << "2023-11-14T22:13:20Z," << t + 1 << ",gyro,0.5,-0.2,0.1,rest\n";
        if (i % 2 == 0) out << "2023-11-14T22:13:20Z," << t + 2 << ",mag,20.5,1.0,-46.5,rest\n";
      }
    }
    GenericCsvFormat long_format;
    long_format.sensor_column = "sensor";
    const auto needs_units = importSingleCsv((dir / "long.csv").string(), long_format);
    QVERIFY(!needs_units.ok());  // the gyroscope's unit is not in the file
    QVERIFY2(needs_units.error().message.find("gyro-unit") != std::string::npos, needs_units.error().message.c_str());
    QVERIFY2(needs_units.error().message.find("3 'sensor'") != std::string::npos, needs_units.error().message.c_str());
    long_format.sensors = {{SensorKind::Gyroscope, {}, "deg/s"}, {SensorKind::Magnetometer, {}, "uT"}};
    const auto long_trial = importSingleCsv((dir / "long.csv").string(), long_format);
    QVERIFY2(long_trial.ok(), long_trial.ok() ? "" : long_trial.error().str().c_str());
    QCOMPARE(long_trial->streams.size(), std::size_t{3});
    QCOMPARE(long_trial->find(SensorKind::Accelerometer)->size(), std::size_t{300});
    QCOMPARE(long_trial->find(SensorKind::Magnetometer)->size(), std::size_t{150});
    IMUTRACE_COMPARE_NEAR(long_trial->find(SensorKind::Magnetometer)->value(0, 2), -46.5e-6, 1e-12, 0);
    IMUTRACE_COMPARE_NEAR(long_trial->find(SensorKind::Gyroscope)->value(0, 0), 0.5 * kPi / 180, 1e-12, 0);
    // The accelerometer's unit, not stated, from its magnitude (and said so).
    const SensorStream& acc = *long_trial->find(SensorKind::Accelerometer);
    IMUTRACE_COMPARE_NEAR(acc.value(0, 2), 0.99 * kStandardGravity_mps2, 1e-9, 0);
    QVERIFY(!acc.provenance.notes.empty());
    IMUTRACE_COMPARE_NEAR(acc.clock.rate_hz(), 50.0, 0, 1e-9);

    // Columns named by their full header, unit included; an old app's axis-first names.
    {
      std::ofstream out(dir / "old-app.csv");
      out << "time,x-acceleration,y-acceleration,z-acceleration\n";
      for (int i = 0; i < 400; ++i) out << 0.01 * i << ",0.02,-0.01,1.01\n";
    }
    const auto old_app = importSingleCsv((dir / "old-app.csv").string());
    QVERIFY2(old_app.ok(), old_app.ok() ? "" : old_app.error().str().c_str());
    IMUTRACE_COMPARE_NEAR(old_app->specificForce()->value(0, 2), 1.01 * kStandardGravity_mps2, 1e-9, 0);
    writeExport(dir / "renamed.csv", "epoch (ms),time (01:00),elapsed (s),x-axis (g),y-axis (g),z-axis (g)",
                grid(1568482903468, 10, 200), 3);
    GenericCsvFormat by_label{.time_column = "epoch (ms)",
                              .sensors = {{SensorKind::Accelerometer, {"x-axis (g)", "y-axis (g)", "z-axis (g)"}, ""}}};
    const auto labelled = importSingleCsv((dir / "renamed.csv").string(), by_label);
    QVERIFY2(labelled.ok(), labelled.ok() ? "" : labelled.error().str().c_str());
    IMUTRACE_COMPARE_NEAR(labelled->streams.front().clock.rate_hz(), 100.0, 0, 1e-7);  // 2 s of epochs in doubles
    // A column that is not there: the message lists those that are.
    by_label.sensors.front().columns[2] = "z (g)";
    const auto missing = importSingleCsv((dir / "renamed.csv").string(), by_label);
    QVERIFY(!missing.ok());
    QVERIFY2(missing.error().message.find("4 'x-axis (g)'") != std::string::npos, missing.error().message.c_str());
  }

  void foldersSayWhatTheyLeftOutAndWhereExportsAre() {
    const fs::path dir = folder("folders");
    fs::create_directories(dir / "session-1");
    writeExport(dir / "session-1" / "a_MetaWear_2019-09-14T13.41.43.335_F1E55E2FE95F_Accelerometer_100.000Hz_1.4.5.csv",
                "epoch (ms),time (-04:00),elapsed (s),x-axis (g),y-axis (g),z-axis (g)", grid(1568482903468, 10, 300),
                3);
    std::ofstream(dir / "session-1" / "a_MetaWear_2019-09-14T13.41.43.335_F1E55E2FE95F_Gyroscope_100.000Hz_1.4.5.csv");
    // Only a subfolder: said so, and found with recursion.
    const auto flat = importInputs({dir.string()});
    QVERIFY(!flat.ok());
    QVERIFY2(flat.error().message.find("session-1") != std::string::npos, flat.error().message.c_str());
    QVERIFY2(flat.error().message.find("--recursive") != std::string::npos, flat.error().message.c_str());
    const auto deep = importInputs({dir.string()}, {}, {}, {.recursive = true});
    QVERIFY2(deep.ok(), deep.ok() ? "" : deep.error().str().c_str());
    QCOMPARE(deep->front().streams.size(), std::size_t{1});
    // The empty gyroscope file is named in the warnings, not skipped in silence.
    QVERIFY(std::any_of(deep->front().warnings.begin(), deep->front().warnings.end(), [](const Diagnostic& d) {
      return d.file.find("Gyroscope") != std::string::npos && d.message.find("empty") != std::string::npos;
    }));
  }
};

QTEST_GUILESS_MAIN(TestRealExports)
#include "test_real_exports.moc"
