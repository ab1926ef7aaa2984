// MetaBase import on real recordings (../shared/data) and on the project's own small files.
#include <QTest>
#include <fstream>

#include "imutrace/conventions.hpp"
#include "imutrace/io/metabase.hpp"
#include "imutrace/io/recordings.hpp"
#include "imutrace/timing/timing_report.hpp"
#include "test_support.hpp"

using namespace imutrace;
namespace fs = std::filesystem;

namespace {

/// What a file shows, counted independently of the importer: data rows, first and last epoch.
struct FileFacts {
  std::size_t rows = 0;
  double first_epoch_ms = 0, last_epoch_ms = 0;
};

FileFacts factsOf(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header
  FileFacts f;
  while (std::getline(in, line)) {
    if (line.empty() || line == "\r") continue;
    const double epoch = std::stod(line.substr(0, line.find(',')));
    if (f.rows++ == 0) f.first_epoch_ms = epoch;
    f.last_epoch_ms = epoch;
  }
  return f;
}

double rateShownBy(const FileFacts& f) {
  return (static_cast<double>(f.rows) - 1) / ((f.last_epoch_ms - f.first_epoch_ms) * 1e-3);
}

fs::path findOne(const fs::path& folder, const std::string& prefix, const std::string& sensor) {
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with(prefix) && name.find("_" + sensor + "_") != std::string::npos) return entry.path();
  }
  return {};
}

}  // namespace

class TestMetaBaseImport : public QObject {
  Q_OBJECT
 private slots:
  void fileNamesGiveSensorRateDeviceAndSession() {
    const auto n =
        parseMetaBaseFileName("NAME_MetaWear_2019-09-14T13.44.59.441_F1E55E2FE95F_Magnetometer_20.000Hz_1.4.5.csv");
    QVERIFY(n);
    QCOMPARE(n->label, std::string("NAME"));
    QCOMPARE(n->device_name, std::string("MetaWear"));
    QCOMPARE(n->start_local, std::string("2019-09-14T13.44.59.441"));
    QCOMPARE(n->device_address, std::string("F1E55E2FE95F"));
    QCOMPARE(n->kind(), SensorKind::Magnetometer);
    QCOMPARE(n->rate_hz, 20.0);
    QCOMPARE(n->firmware, std::string("1.4.5"));
    const auto spaced = parseMetaBaseFileName(
        "A-bench-half _MetaWear_2019-01-18T18.28.28.218_C42732BE255C_Accelerometer_12.500Hz_1.4.4.csv");
    QVERIFY(spaced);
    QCOMPARE(spaced->label, std::string("A-bench-half"));
    QCOMPARE(spaced->rate_hz, 12.5);
    const auto fusion =
        parseMetaBaseFileName("x_MetaWear_2019-01-18T18.28.28.218_C42732BE255C_LinearAcceleration_100.000Hz_1.4.4.csv");
    QCOMPARE(fusion->streamName(), std::string("linear-acceleration"));
    QVERIFY(!parseMetaBaseFileName("Stat1.csv"));
    QVERIFY(!parseMetaBaseFileName("x_MetaWear_2019-01-18T18.28.28.218_NOTAMAC_Gyroscope_25.000Hz_1.4.4.csv"));
  }

  void classyGlassSessionHasFourStreamsInSi() {
    IMUTRACE_REQUIRE_SHARED("metawear-classyglass-1A/Datasets/Dataset_1A/User1", folder);
    auto scan = scanInputs({folder.string()});
    QVERIFY(scan.ok());
    QCOMPARE(scan->sessions.size(), std::size_t{11});
    const auto session =
        std::find_if(scan->sessions.begin(), scan->sessions.end(), [](const auto& s) { return s.label == "1"; });
    QVERIFY(session != scan->sessions.end());
    auto trial = importMetaBaseSession(*session);
    QVERIFY2(trial.ok(), trial.ok() ? "" : trial.error().str().c_str());
    QCOMPARE(trial->streams.size(), std::size_t{4});
    const SensorStream* acc = trial->find(SensorKind::Accelerometer);
    const SensorStream* gyro = trial->find(SensorKind::Gyroscope);
    const SensorStream* mag = trial->find(SensorKind::Magnetometer);
    const SensorStream* pressure = trial->find(SensorKind::Pressure);
    QVERIFY(acc && gyro && mag && pressure);
    // SOURCE.md: 7510 acc / 7508 gyro / 1480 mag / 550 pressure samples; first rows quoted there.
    QCOMPARE(acc->size(), std::size_t{7510});
    QCOMPARE(gyro->size(), std::size_t{7508});
    QCOMPARE(mag->size(), std::size_t{1480});
    QCOMPARE(pressure->size(), std::size_t{550});
    QCOMPARE(acc->unit, std::string("m/s^2"));
    QCOMPARE(gyro->unit, std::string("rad/s"));
    QCOMPARE(mag->unit, std::string("T"));
    IMUTRACE_COMPARE_NEAR(acc->value(0, 0), 0.715 * kStandardGravity_mps2, 1e-12, 0);
    IMUTRACE_COMPARE_NEAR(gyro->value(0, 1), 4.939 * kDegree_rad, 1e-12, 0);
    IMUTRACE_COMPARE_NEAR(mag->value(0, 2), -0.000150000, 1e-15, 0);
    IMUTRACE_COMPARE_NEAR(pressure->value(0, 0), 99326.984, 1e-9, 0);
    QCOMPARE(acc->provenance.device_address, std::string("F1E55E2FE95F"));
    QCOMPARE(acc->provenance.lines.lineOf(0), std::uint32_t{2});
    // Time 0 is the first accelerometer row; the other files start a few ms later.
    QCOMPARE(trial->origin_epoch_s, 1568482903.468);
    IMUTRACE_COMPARE_NEAR(gyro->time_s.front(), 0.006, 1e-6, 0);
    IMUTRACE_COMPARE_NEAR(mag->time_s.front(), 0.003, 1e-6, 0);
  }

  void ratesAreRecoveredWithinATenthOfAPercent_data() {
    QTest::addColumn<QString>("folder");
    QTest::addColumn<QString>("prefix");
    QTest::addColumn<QString>("sensor");
    const QString glass = "metawear-classyglass-1A/Datasets/Dataset_1A/User1";
    QTest::newRow("100 Hz accelerometer") << glass << "9_"
                                          << "Accelerometer";
    QTest::newRow("100 Hz gyroscope") << glass << "10_"
                                      << "Gyroscope";
    QTest::newRow("20 Hz magnetometer") << glass << "11_"
                                        << "Magnetometer";
    QTest::newRow("7.33 Hz pressure") << glass << "3_"
                                      << "Pressure";
    QTest::newRow("12.5 Hz accelerometer") << "metawear-barbell/data"
                                           << "A-rest-standing"
                                           << "Accelerometer";
    QTest::newRow("25 Hz gyroscope") << "metawear-barbell/data"
                                     << "A-rest-standing"
                                     << "Gyroscope";
  }
  void ratesAreRecoveredWithinATenthOfAPercent() {
    QFETCH(QString, folder);
    QFETCH(QString, prefix);
    QFETCH(QString, sensor);
    IMUTRACE_REQUIRE_SHARED(folder.toStdString(), dir);
    const fs::path file = findOne(dir, prefix.toStdString(), sensor.toStdString());
    QVERIFY2(!file.empty(), "file not found");
    auto trial = importSingleCsv(file.string());
    QVERIFY2(trial.ok(), trial.ok() ? "" : trial.error().str().c_str());
    const SensorStream& s = trial->streams.front();
    const FileFacts facts = factsOf(file);
    QCOMPARE(s.size(), facts.rows);
    IMUTRACE_COMPARE_NEAR(s.clock.rate_hz(), rateShownBy(facts), 0, 1e-3);
    QCOMPARE(s.clock.dropped, std::size_t{0});
  }

  void barbellGyroscopeStartsBeforeTheAccelerometer() {
    // SOURCE.md: in A-rest-standing the gyroscope file starts 330 ms before the accelerometer.
    IMUTRACE_REQUIRE_SHARED("metawear-barbell/data", dir);
    const fs::path acc = findOne(dir, "A-rest-standing", "Accelerometer");
    const fs::path gyro = findOne(dir, "A-rest-standing", "Gyroscope");
    auto trials = importInputs({acc.string(), gyro.string()});
    QVERIFY(trials.ok());
    QCOMPARE(trials->size(), std::size_t{1});
    const Trial& t = trials->front();
    const double expected_s = (factsOf(gyro).first_epoch_ms - factsOf(acc).first_epoch_ms) * 1e-3;
    QVERIFY(expected_s < -0.3);
    IMUTRACE_COMPARE_NEAR(t.find(SensorKind::Gyroscope)->time_s.front(), expected_s, 0.001, 0);
    // Accelerometer and gyroscope share one oscillator: their periods keep the 2:1 ratio.
    IMUTRACE_COMPARE_NEAR(
        t.find(SensorKind::Accelerometer)->clock.period_s / t.find(SensorKind::Gyroscope)->clock.period_s, 2.0, 0,
        1e-12);
  }

  void iosVariantWithEpocAndDottedTimeReproducesThePublishedOffsets() {
    // SOURCE.md: the README's stationary offsets are means of x and y over the first 100 s.
    IMUTRACE_REQUIRE_SHARED("metawear-metamotionr-accel-asu/April 1 2019 Data/Stat1.csv", file);
    auto trial = importSingleCsv(file.string());
    QVERIFY2(trial.ok(), trial.ok() ? "" : trial.error().str().c_str());
    const SensorStream& s = trial->streams.front();
    QCOMPARE(s.kind, SensorKind::Accelerometer);
    QCOMPARE(s.size(), factsOf(file).rows);
    double sx = 0, sy = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.size() && s.raw_epoch_s[i] - s.raw_epoch_s[0] < 100.0; ++i, ++n) {
      sx += s.value(i, 0), sy += s.value(i, 1);
    }
    IMUTRACE_COMPARE_NEAR(sx / static_cast<double>(n) / kStandardGravity_mps2, 0.01642661141804789, 2e-4, 0);
    IMUTRACE_COMPARE_NEAR(sy / static_cast<double>(n) / kStandardGravity_mps2, 0.1268228360957643, 2e-4, 0);
  }

  void aFolderOfRenamedExportsIsReadFileByFile() {
    // The ASU files lost their MetaBase names; their headers still say what they are.
    IMUTRACE_REQUIRE_SHARED("metawear-metamotionr-accel-asu/April 1 2019 Data", dir);
    auto trials = importInputs({dir.string()});
    QVERIFY2(trials.ok(), trials.ok() ? "" : trials.error().str().c_str());
    QCOMPARE(trials->size(), std::size_t{14});  // Stat1-10, Square1-3, Palmwalksouth1
    for (const auto& t : *trials) QCOMPARE(t.streams.front().kind, SensorKind::Accelerometer);
  }

  void anEightHundredHertzStreamStampedToTheMillisecondLosesNothing() {
    // SOURCE.md: a cart test at 800 Hz. Its epochs step by 0, 1 and 2 ms (a mean of 1.2532 ms):
    // their median step, 1 ms, is the stamps' tick, and read as the period it made the stream
    // 1000 Hz with 2849 samples dropped in 1681 gaps.
    IMUTRACE_REQUIRE_SHARED(
        "metawear-metamotionr-accel-asu/Jan 29 2019 Data/Semester 2 -X Test1 800Hz +- 4Gs Jan 29 2019.csv", file);
    auto trial = importSingleCsv(file.string());
    QVERIFY(trial.ok());
    const StreamHealth h = streamHealth(trial->streams.front());
    qInfo("%.3f Hz, %zu dropped", h.rate_hz, h.dropped);
    IMUTRACE_COMPARE_NEAR(h.rate_hz, 1 / 1.2532e-3, 1.0, 0);
    QCOMPARE(h.dropped, std::size_t{0});
  }

  void aNinetySecondLoggingGapIsReportedAsDroppedSamples() {
    IMUTRACE_REQUIRE_SHARED("metawear-metamotionr-accel-asu/April 8 2019 Data/Bigfieldsquare.csv", file);
    auto trial = importSingleCsv(file.string());
    QVERIFY(trial.ok());
    const StreamHealth h = streamHealth(trial->streams.front());
    QCOMPARE(h.samples, std::size_t{52968});
    QCOMPARE(h.gaps, std::size_t{1});
    // SOURCE.md: one epoch step of 91 991 ms. The phone's clock wanders against the board's by
    // ±40 ms over the recording (followed by the clock model), and over a minute and a half
    // without samples by some 20 ms: a sample or two.
    IMUTRACE_COMPARE_NEAR(h.max_gap_s, 91.991, 0.02, 0);
    IMUTRACE_COMPARE_NEAR(static_cast<double>(h.dropped), 91.991 * h.rate_hz, 3, 0);
    const ClockFit& clock = trial->streams.front().clock;
    QVERIFY(!clock.wander_s.empty());
    QVERIFY(h.jitter_ms < 2.0);  // about a straight line: 13 ms
  }

  void bothTimeStylesBomCrlfAndOneDecimalElapsedAreRead() {
    // A MetaBase file as pandas rewrites it: space in the time, elapsed with one decimal, CRLF,
    // a byte-order mark and trailing empty lines.
    const fs::path file = imutrace::test::testDataRoot() /
                          "good/E-rest_MetaWear_2019-01-19T18.25.39.908_C42732BE255C_Accelerometer_12.500Hz_1.4.41.csv";
    auto stream = readMetaBaseCsv(file.string());
    QVERIFY2(stream.ok(), stream.ok() ? "" : stream.error().str().c_str());
    QCOMPARE(stream->size(), std::size_t{6});
    QCOMPARE(stream->provenance.skipped_rows, std::size_t{0});
    IMUTRACE_COMPARE_NEAR(stream->value(5, 2), 0.198 * kStandardGravity_mps2, 1e-12, 0);
    QCOMPARE(stream->raw_epoch_s.front(), 1547918739.908);
  }

  void numbersInEveryFormAreRead() {
    // The fast path takes plain decimals; a sign, an exponent or many digits go the general way.
    const fs::path file =
        imutrace::test::testDataRoot() /
        "good/number-forms_MetaWear_2019-09-14T13.41.43.335_F1E55E2FE95F_Accelerometer_100.000Hz_1.4.5.csv";
    auto stream = readMetaBaseCsv(file.string());
    QVERIFY2(stream.ok(), stream.ok() ? "" : stream.error().str().c_str());
    QCOMPARE(stream->size(), std::size_t{3});
    const double g = kStandardGravity_mps2;
    QCOMPARE(stream->value(0, 0), 0.5 * g);
    QCOMPARE(stream->value(0, 1), 1e-3 * g);
    QCOMPARE(stream->value(0, 2), 0.5 * g);
    QCOMPARE(stream->value(1, 0), 5.0 * g);
    QCOMPARE(stream->value(1, 2), -12.25 * g);
    QCOMPARE(stream->value(2, 0), 0.1234567890123456789 * g);
    QCOMPARE(stream->raw_epoch_s[2], 1568482903.494);
  }

  void badRowsAreSkippedWithTheirLineNumbers() {
    const fs::path file = imutrace::test::testDataRoot() /
                          "good/skips_MetaWear_2019-09-14T13.41.43.335_F1E55E2FE95F_Gyroscope_100.000Hz_1.4.5.csv";
    auto stream = readMetaBaseCsv(file.string());
    QVERIFY(stream.ok());
    QCOMPARE(stream->size(), std::size_t{5});
    QCOMPARE(stream->provenance.skipped_rows, std::size_t{4});
    const auto& e = stream->provenance.skipped_examples;
    QCOMPARE(e.at(0).line, std::size_t{3});
    QCOMPARE(e.at(0).message, std::string("column 'y-axis (deg/s)' is not a finite number: 'abc'"));
    QCOMPARE(e.at(1).line, std::size_t{5});
    QCOMPARE(e.at(1).message, std::string("expected 6 fields, found 5"));
    QCOMPARE(e.at(2).line, std::size_t{7});
    QCOMPARE(e.at(2).message, std::string("column 'x-axis (deg/s)' is not a finite number: 'nan'"));
    QCOMPARE(e.at(3).line, std::size_t{9});
    QCOMPARE(e.at(3).message, std::string("epoch (ms) is not a number: ''"));
    QCOMPARE(stream->provenance.lines.lineOf(stream->size() - 1), std::uint32_t{10});
  }
};

QTEST_GUILESS_MAIN(TestMetaBaseImport)
#include "test_metabase_import.moc"
