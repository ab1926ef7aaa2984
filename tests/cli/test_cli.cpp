// imutrace-cli as a user runs it: exit codes, messages, the JSON other programs read, and that
// it is headless.
#include <QProcess>
#include <QTest>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace {

struct Run {
  int exit_code = -1;
  std::string out, err;
};

Run runCli(const QStringList& arguments) {
  QProcess process;
  QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
  env.remove("DISPLAY");
  env.remove("WAYLAND_DISPLAY");
  env.remove("QT_QPA_PLATFORM");
  process.setProcessEnvironment(env);
  process.start(IMUTRACE_CLI, arguments);
  process.waitForFinished(60000);
  return {process.exitStatus() == QProcess::NormalExit ? process.exitCode() : -1,
          process.readAllStandardOutput().toStdString(), process.readAllStandardError().toStdString()};
}

QString sampleTrial() {
  return QString(IMUTRACE_SAMPLES_DIR) + "/classyglass-sit-to-stand/trial.json";
}

}  // namespace

class TestCli : public QObject {
  Q_OBJECT
 private slots:
  void infoPrintsTheTimingHealthOfTheSample() {
    const Run r = runCli({"info", sampleTrial()});
    QCOMPARE(r.exit_code, 0);
    QVERIFY2(r.out.find("accelerometer     12958") != std::string::npos, r.out.c_str());
    QVERIFY(r.out.find("warning: pressure: measured rate 7.370 Hz differs") != std::string::npos);
  }

  void infoJsonHasTheDocumentedKeys() {
    const Run r = runCli({"info", "--json", sampleTrial()});
    QCOMPARE(r.exit_code, 0);
    const auto doc = nlohmann::json::parse(r.out);
    QCOMPARE(doc["streams"].size(), std::size_t{4});
    for (const char* key : {"sensor", "file", "samples", "duration_s", "nominal_rate_hz", "rate_hz", "drift_ppm",
                            "jitter_ms", "dropped", "max_gap_s", "duplicate_epochs", "skipped_rows", "saturated"}) {
      QVERIFY2(doc["streams"][0].contains(key), key);
    }
    const auto& acc = doc["streams"][0];
    QCOMPARE(acc["sensor"].get<std::string>(), std::string("accelerometer"));
    QCOMPARE(acc["samples"].get<int>(), 12958);
    QCOMPARE(acc["nominal_rate_hz"].get<double>(), 100.0);
    QCOMPARE(doc["streams"][3]["sensor"].get<std::string>(), std::string("pressure"));
    IMUTRACE_COMPARE_NEAR(acc["duration_s"].get<double>(), 129.57, 1e-9, 0);
  }

  void theDefaultSampleShowsItsPhases() {
    const Run r = runCli({"info", "--json", QString(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/trial.json"});
    QCOMPARE(r.exit_code, 0);
    const auto phases = nlohmann::json::parse(r.out)["trials"][0]["phases"];
    std::vector<std::string> kinds;
    for (const auto& p : phases) kinds.push_back(p["kind"].get<std::string>());
    QCOMPARE(kinds, (std::vector<std::string>{"prior_static", "dynamic", "free_fall", "impact", "posterior_static",
                                              "handling"}));
  }

  void badInputExitsTwoWithFileLineMessage() {
    const QString bad = QString(IMUTRACE_TEST_DATA_DIR) +
                        "/bad/unknown-unit_MetaWear_2019-09-14T13.41.43.335_F1E55E2FE95F_Gyroscope_100.000Hz_1.4.5.csv";
    const Run r = runCli({"info", bad});
    QCOMPARE(r.exit_code, 2);
    QVERIFY2(r.err.starts_with(bad.toStdString() + ":1: unknown unit 'furlong/s'"), r.err.c_str());
    QVERIFY(r.out.empty());
  }

  void usageErrorsExitTwo() {
    QCOMPARE(runCli({"info"}).exit_code, 2);
    QCOMPARE(runCli({"no-such-command"}).exit_code, 2);
    QCOMPARE(runCli({"--help"}).exit_code, 0);
  }

  void genericCsvMappingFromTheCommandLine() {
    const QString file = QString(IMUTRACE_TEST_DATA_DIR) + "/good/tab_no_header.csv";
    const Run r = runCli({"info", "--json", "--no-header", "--time-column", "1", "--time-unit", "ms", "--accel-columns",
                          "2,3,4", "--accel-unit", "m/s^2", file});
    QCOMPARE(r.exit_code, 0);
    const auto doc = nlohmann::json::parse(r.out);
    QCOMPARE(doc["streams"][0]["samples"].get<int>(), 5);
    IMUTRACE_COMPARE_NEAR(doc["streams"][0]["rate_hz"].get<double>(), 100.0, 1e-6, 0);
  }

  void linksNeitherQtNorVtk() {
    QProcess ldd;
    ldd.start("ldd", {IMUTRACE_CLI});
    QVERIFY(ldd.waitForFinished(10000));
    const QString libraries = ldd.readAllStandardOutput();
    QVERIFY2(!libraries.contains("libQt"), qPrintable(libraries));
    QVERIFY2(!libraries.contains("libvtk"), qPrintable(libraries));
  }
};

QTEST_GUILESS_MAIN(TestCli)
#include "test_cli.moc"
