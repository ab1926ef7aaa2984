// imutrace-cli as a user runs it: exit codes, messages, the JSON other programs read, and that
// it is headless.
#include <QDir>
#include <QFile>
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

  void processWritesTheDocumentedFiles() {
    const QString out = QDir::temp().filePath("imutrace-test-cli-process");
    QDir(out).removeRecursively();
    const QString trial = QString(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/trial.json";
    const Run r = runCli({"process", trial, "--out", out});
    QCOMPARE(r.exit_code, 0);
    QVERIFY2(r.out.find("estimate error") != std::string::npos, r.out.c_str());
    const auto firstLine = [&](const char* name) {
      QFile f(QDir(out).filePath(name));
      if (!f.open(QIODevice::ReadOnly)) return std::string("(missing)");
      return f.readLine().trimmed().toStdString();
    };
    const std::string columns =
        "time_s,px_m,py_m,pz_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,qw,qx,qy,qz,sigma_px_m,sigma_py_m,sigma_pz_"
        "m,sigma_vx_mps,sigma_vy_mps,sigma_vz_mps,sigma_tilt_x_rad,sigma_tilt_y_rad,sigma_heading_rad";
    QCOMPARE(firstLine("trajectory.csv"), columns);
    QCOMPARE(firstLine("baseline.csv"), columns);
    QVERIFY(firstLine("phases.csv").starts_with("kind,start_s,end_s"));
    QVERIFY(firstLine("landmarks.csv").starts_with("time_s,distance_m,residual_m,status,reason"));
    QVERIFY(firstLine("kinetics.csv").starts_with("time_s,speed_mps,fx_N"));
    QVERIFY(firstLine("collisions.csv").starts_with("time_s,start_s,end_s,duration_s,peak_mps2"));
    QVERIFY(firstLine("trial.mat").starts_with("MATLAB 5.0 MAT-file, written by imutrace"));
    QFile summary_file(QDir(out).filePath("summary.json"));
    QVERIFY(summary_file.open(QIODevice::ReadOnly));
    const auto summary = nlohmann::json::parse(summary_file.readAll().toStdString());
    QCOMPARE(summary["format"].get<std::string>(), std::string("imutrace-summary"));
    // The sample's rest in the bucket, against its truth: within 3 cm (σ about 4 cm, the landing).
    const auto error = summary["reference"]["estimate_error_m"].get<std::vector<double>>();
    for (const double e : error) QVERIFY2(std::abs(e) < 0.03, summary["reference"].dump().c_str());
    QVERIFY(summary["estimate"]["exit_position_sigma_m"].size() == 3);
    QCOMPARE(summary["settings"]["magnet_sigma_m"].get<double>(), 0.002);
  }

  void processSettingsAndBaselineOnly() {
    const QString out = QDir::temp().filePath("imutrace-test-cli-process-baseline");
    QDir(out).removeRecursively();
    const QString trial = QString(IMUTRACE_SAMPLES_DIR) + "/simulated-pipe/trial.json";
    Run r = runCli({"process", trial, "--set", "magnet_sigma=3"});
    QCOMPARE(r.exit_code, 2);
    QVERIFY2(r.err.find("unknown filter setting 'magnet_sigma'") != std::string::npos, r.err.c_str());
    r = runCli({"process", trial, "--set", "magnet_sigma_m"});
    QCOMPARE(r.exit_code, 2);
    QVERIFY2(r.err.find("expected NAME=NUMBER") != std::string::npos, r.err.c_str());
    r = runCli({"process", trial, "--baseline-only", "--out", out});
    QCOMPARE(r.exit_code, 0);
    QVERIFY(QFile::exists(QDir(out).filePath("baseline.csv")));
    QVERIFY(!QFile::exists(QDir(out).filePath("trajectory.csv")));
    // A recording that never moves cannot be processed, and says so.
    const QString still = QDir::temp().filePath("imutrace-test-cli-still");
    QCOMPARE(runCli({"simulate", "static", "--set", "duration_s=20", "--out", still}).exit_code, 0);
    r = runCli({"process", still + "/trial.json"});
    QCOMPARE(r.exit_code, 2);
    QVERIFY2(r.err.find("cannot process: no motion found") != std::string::npos, r.err.c_str());
  }

  void studyWritesItsTable() {
    const QString dir = QDir::temp().filePath("imutrace-test-cli-study");
    QDir(dir).removeRecursively();
    for (const char* seed : {"1", "2"}) {
      QCOMPARE(runCli({"simulate", "rail-straight", "--seed", seed, "--out", dir + "/trials/run" + seed}).exit_code, 0);
    }
    const Run r = runCli({"study", dir + "/trials", "--out", dir + "/out"});
    QCOMPARE(r.exit_code, 0);
    QVERIFY2(r.out.find("2 trials, 2 processed, 2 with a reference position") != std::string::npos, r.out.c_str());
    QFile table(dir + "/out/table.csv");
    QVERIFY(table.open(QIODevice::ReadOnly));
    const QList<QByteArray> lines = table.readAll().split('\n');
    QCOMPARE(lines[0], QByteArray("group,solution,trials,mean_x_m,mean_y_m,mean_z_m,sd_x_m,sd_y_m,sd_z_m"));
    QVERIFY(lines[1].startsWith("all,base algorithm,2,"));
    QVERIFY(lines[2].startsWith("all,filter,2,"));
    const QList<QByteArray> filter = lines[2].split(',');
    for (int a = 3; a < 6; ++a) QVERIFY2(std::abs(filter[a].toDouble()) < 0.005, lines[2].constData());  // mm
    for (const char* name : {"trials.csv", "table.md", "table.tex", "summary.json", "trials/001-run1/trajectory.csv"})
      QVERIFY2(QFile::exists(dir + "/out/" + name), name);
    // A study file's groups, two at a time: a table row per group and one for all.
    QFile study(dir + "/study.json");
    QVERIFY(study.open(QIODevice::WriteOnly));
    study.write(R"({"format": "imutrace-study", "version": 1,
      "groups": [{"name": "first", "trials": ["trials/run1"]}, {"name": "second", "trials": ["trials/run2"]}]})");
    study.close();
    const Run grouped = runCli({"study", dir + "/study.json", "--jobs", "2"});
    QCOMPARE(grouped.exit_code, 0);
    QVERIFY2(grouped.out.find("second: filter (w/ KF)") != std::string::npos, grouped.out.c_str());
    QVERIFY2(grouped.out.find("[first] ") != std::string::npos, grouped.out.c_str());
    QVERIFY(study.open(QIODevice::WriteOnly | QIODevice::Truncate));
    study.write(
        "{\"format\": \"imutrace-study\", \"version\": 1,\n\"groups\": [{\"name\": \"none\", \"trials\": "
        "[\"nowhere\"]}]}");
    study.close();
    const Run empty = runCli({"study", dir + "/study.json"});
    QCOMPARE(empty.exit_code, 2);
    QVERIFY2(empty.err.find("study.json:2: group \"none\": " + dir.toStdString() + "/nowhere is neither") !=
                 std::string::npos,
             empty.err.c_str());
    // A trial that cannot be processed is listed and makes the exit code 2.
    const Run bad =
        runCli({"study", dir + "/trials/run1/trial.json", QString(IMUTRACE_TEST_DATA_DIR) + "/bad/invalid-json.json"});
    QCOMPARE(bad.exit_code, 2);
    QVERIFY2(bad.out.find("invalid-json.json: not processed") != std::string::npos, bad.out.c_str());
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
