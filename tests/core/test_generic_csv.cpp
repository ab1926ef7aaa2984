// Generic CSV import: format detection, mapping, a real x-io recording.
#include <QTest>

#include "imutrace/conventions.hpp"
#include "imutrace/io/generic_csv.hpp"
#include "imutrace/io/recordings.hpp"
#include "test_support.hpp"

using namespace imutrace;
namespace fs = std::filesystem;

namespace {
std::string good(const char* name) {
  return (imutrace::test::testDataRoot() / "good" / name).string();
}
}  // namespace

class TestGenericCsv : public QObject {
  Q_OBJECT
 private slots:
  void DetectDelimiter_SemicolonWithDecimalComma() {
    GenericCsvFormat f;
    f.sensors = {{SensorKind::Accelerometer, {"ax", "ay", "az"}, "g"},
                 {SensorKind::Gyroscope, {"gx", "gy", "gz"}, "deg/s"}};
    auto streams = readGenericCsv(good("semicolon_decimal_comma.csv"), f);
    QVERIFY2(streams.ok(), streams.ok() ? "" : streams.error().str().c_str());
    QCOMPARE(streams->size(), std::size_t{2});
    const SensorStream& acc = streams->at(0);
    QCOMPARE(acc.size(), std::size_t{4});
    IMUTRACE_COMPARE_NEAR(acc.value(1, 2), 1.01 * kStandardGravity_mps2, 1e-12, 0);
    IMUTRACE_COMPARE_NEAR(acc.raw_epoch_s[3], 0.03, 1e-15, 0);
    IMUTRACE_COMPARE_NEAR(streams->at(1).value(2, 2), -0.6 * kPi / 180, 1e-15, 0);
  }

  void DetectDelimiter_TabWithoutHeaderByColumnNumber() {
    const GenericCsvFormat f{
        .time_column = "1", .time_unit = "ms", .sensors = {{SensorKind::Accelerometer, {"2", "3", "4"}, "m/s^2"}}};
    auto streams = readGenericCsv(good("tab_no_header.csv"), f);
    QVERIFY2(streams.ok(), streams.ok() ? "" : streams.error().str().c_str());
    const SensorStream& acc = streams->front();
    QCOMPARE(acc.size(), std::size_t{5});
    QCOMPARE(acc.value(3, 2), 9.9);
    IMUTRACE_COMPARE_NEAR(acc.raw_epoch_s[1], 1.010, 1e-15, 0);
  }

  void MappingDetectedFromHeaderNamesAndUnits() {
    auto streams = readGenericCsv(good("xio_style_header.csv"));
    QVERIFY2(streams.ok(), streams.ok() ? "" : streams.error().str().c_str());
    QCOMPARE(streams->size(), std::size_t{2});
    QCOMPARE(streams->at(0).kind, SensorKind::Accelerometer);
    IMUTRACE_COMPARE_NEAR(streams->at(0).value(0, 2), 0.9 * kStandardGravity_mps2, 1e-12, 0);
    QCOMPARE(streams->at(1).kind, SensorKind::Gyroscope);
    IMUTRACE_COMPARE_NEAR(streams->at(1).value(0, 0), kPi / 180, 1e-15, 0);
  }

  void WithoutMappingOrNamesTheMessageSaysWhatToGive() {
    auto streams = readGenericCsv(good("tab_no_header.csv"));
    QVERIFY(!streams.ok());
    QCOMPARE(streams.error().message,
             std::string("no sensor columns: name them in the header (e.g. 'Accelerometer X (g)') or map them, e.g. "
                         "--accel-columns 2,3,4 --accel-unit g (4 columns, no header row)"));
  }

  void plainAxisColumnsTakeTheirKindFromTheUnit() {
    // sunsided's files: `time (s),x (g),y (g),z (g)` and `time (s),x (Gauss),y (Gauss),z (Gauss)`.
    IMUTRACE_REQUIRE_SHARED("mpu6050-hmc5883l-rotations-sunsided/full-sphere", dir);
    auto acc = readGenericCsv((dir / "mpu6050_accelerometer.csv").string());
    auto mag = readGenericCsv((dir / "hmc5883l_compass.csv").string());
    QVERIFY(acc.ok() && mag.ok());
    QCOMPARE(acc->front().kind, SensorKind::Accelerometer);
    QCOMPARE(acc->front().size(), std::size_t{10528});  // SOURCE.md
    QCOMPARE(mag->front().kind, SensorKind::Magnetometer);
    QCOMPARE(mag->front().size(), std::size_t{8190});
    QCOMPARE(mag->front().provenance.raw_unit, std::string("Gauss"));
  }

  void aLoggerReadingAFifoGivesTheSensorsRateNotItsReads() {
    // sunsided's logger stamped each sample as it read it from the MPU6050's buffer: steps of
    // 2.2 ms between reads ~55 ms apart. Taken as lost samples at the median step, the rate was
    // 450 Hz with 8396 of 10789 samples missing; the sensor's own rate is its mean, 98.7 to 99.4
    // Hz in these recordings (SOURCE.md: "measured at 100Hz", ~99 Hz): one oscillator, within
    // the ±1 % of an MPU6050's.
    IMUTRACE_REQUIRE_SHARED("mpu6050-hmc5883l-rotations-sunsided", root);
    for (const char* folder : {"rotate-ccw-around-z-pointing-up", "full-sphere", "unmoved-with-x-pointing-forward"}) {
      auto acc = readGenericCsv((root / folder / "mpu6050_accelerometer.csv").string());
      QVERIFY(acc.ok());
      const ClockFit clock = fitClock(acc->front().raw_epoch_s, ClockOptions{});
      qInfo("%s: %.3f Hz, %zu dropped", folder, clock.rate_hz(), clock.dropped);
      QVERIFY(clock.read_in_bursts);
      QCOMPARE(clock.dropped, std::size_t{0});
      QVERIFY(clock.rate_hz() > 98.5 && clock.rate_hz() < 99.5);
    }
  }

  void xioRecordingHasNineChannelsAndTimesInSeconds() {
    IMUTRACE_REQUIRE_SHARED("xio-fusion-sensor-data/sensor_data.csv", file);
    auto trial = importSingleCsv(file.string());
    QVERIFY2(trial.ok(), trial.ok() ? "" : trial.error().str().c_str());
    QCOMPARE(trial->streams.size(), std::size_t{3});
    const SensorStream* acc = trial->find(SensorKind::Accelerometer);
    const SensorStream* mag = trial->find(SensorKind::Magnetometer);
    QCOMPARE(acc->size(), std::size_t{13514});  // SOURCE.md
    IMUTRACE_COMPARE_NEAR(acc->value(0, 2), 0.9970807 * kStandardGravity_mps2, 1e-12, 0);
    IMUTRACE_COMPARE_NEAR(mag->value(0, 2), -41.06483e-6, 1e-15, 0);
    IMUTRACE_COMPARE_NEAR(acc->raw_epoch_s[1], 0.010078907, 1e-15, 0);
    // SOURCE.md: 135.3 s at about 100 Hz.
    IMUTRACE_COMPARE_NEAR(acc->duration_s(), 135.3, 0.05, 0);
    IMUTRACE_COMPARE_NEAR(acc->clock.rate_hz(), 100.0, 0.1, 0);
  }
};

QTEST_GUILESS_MAIN(TestGenericCsv)
#include "test_generic_csv.moc"
