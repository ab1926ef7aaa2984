// The trial file: the minimal form other tools write, round trips that keep unknown keys,
// relative paths, atomic saves (a writer killed mid-save too), and the sensors it names.
#include <sys/wait.h>
#include <unistd.h>
#include <QTest>
#include <chrono>
#include <csignal>
#include <fstream>
#include <random>

#include "imutrace/conventions.hpp"
#include "imutrace/io/atomic_file.hpp"
#include "imutrace/io/trial_file.hpp"
#include "test_support.hpp"

using namespace imutrace;
namespace fs = std::filesystem;

namespace {

const char* kMinimal = R"({
  "format": "imutrace-trial", "version": 1,
  "sensors": {"accelerometer": "a.csv", "gyroscope": "g.csv", "magnetometer": "m.csv"},
  "calibration": "calibration.json",
  "path": {"direction": [1, 0, 0], "length_m": 1.25, "inner_diameter_m": 0.02,
           "exit_at_end": false},
  "landmarks": {"distances_m": [0.08, 0.24, 0.40]},
  "reference": {"final_position_m": [1.25, 0, 0]}
})";

std::string contentOf(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path freshDir(const char* name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace

class TestTrialFile : public QObject {
  Q_OBJECT
 private slots:
  void theMinimalFormIsRead() {
    auto t = parseTrialFile(kMinimal, "/data/run7/trial.json");
    QVERIFY2(t.ok(), t.ok() ? "" : t.error().str().c_str());
    QCOMPARE(t->sensors.size(), std::size_t{3});
    QCOMPARE(t->sensors[0].name, std::string("accelerometer"));
    QCOMPARE(t->sensors[0].file, fs::path("/data/run7/a.csv"));
    QVERIFY(!t->sensors[0].csv);
    QCOMPARE(*t->calibration, fs::path("/data/run7/calibration.json"));
    QCOMPARE(t->path->length_m, 1.25);
    QCOMPARE(t->path->inner_diameter_m, 0.02);
    QCOMPARE(t->path->exit_at_end, false);
    QCOMPARE(t->path->direction_global, Eigen::Vector3d(1, 0, 0));
    QCOMPARE(t->landmark_distances_m, (std::vector<double>{0.08, 0.24, 0.40}));
    QCOMPARE(*t->reference_final_position_m, Eigen::Vector3d(1.25, 0, 0));
  }

  void directionIsNormalised() {
    auto t = parseTrialFile(R"({"format": "imutrace-trial", "version": 1, "sensors": {"accelerometer": "a.csv"},
                                "path": {"direction": [0, 3, 4]}})",
                            "/x/t.json");
    QVERIFY(t.ok());
    IMUTRACE_COMPARE_NEAR((t->path->direction_global - Eigen::Vector3d(0, 0.6, 0.8)).norm(), 0, 1e-15, 0);
  }

  void unknownKeysSurviveARoundTrip() {
    auto t = parseTrialFile(R"({"format": "imutrace-trial", "version": 1, "sensors": {"accelerometer": "a.csv"},
                                "lab_notebook": {"page": 17}, "path": {"length_m": 3, "wall": "acrylic"}})",
                            "/x/t.json");
    QVERIFY(t.ok());
    t->path->exit_at_end = true;
    const std::string text = serializeTrialFile(*t, "/x/t.json");
    const auto again = parseTrialFile(text, "/x/t.json");
    QVERIFY(again.ok());
    QCOMPARE(again->document["lab_notebook"]["page"].get<int>(), 17);
    QCOMPARE(again->document["path"]["wall"].get<std::string>(), std::string("acrylic"));
    QCOMPARE(again->path->exit_at_end, true);
    QCOMPARE(again->path->length_m, 3.0);
  }

  void landmarksTakenAwayLeaveTheFile() {
    auto t = parseTrialFile(kMinimal, "/data/run7/trial.json");
    QVERIFY(t.ok());
    t->document["landmarks"]["surveyed_by"] = "J. D.";  // a key of the lab's own stays
    t->landmark_distances_m.clear();
    t->reference_run = ReferenceRun{"/data/ref/trial.json", 0.125, 0.0};
    auto again = parseTrialFile(serializeTrialFile(*t, "/data/run7/trial.json"), "/data/run7/trial.json");
    QVERIFY(again.ok());
    QVERIFY(again->landmark_distances_m.empty());
    QCOMPARE(again->reference_run->trial, fs::path("/data/run7/../ref/trial.json"));
    QCOMPARE(again->document["landmarks"]["surveyed_by"].get<std::string>(), std::string("J. D."));
    again->reference_run.reset();
    again->document["landmarks"].erase("surveyed_by");
    const nlohmann::json none = nlohmann::json::parse(serializeTrialFile(*again, "/data/run7/trial.json"));
    QVERIFY(!none.contains("landmarks"));
  }

  void pathsStayRelativeToTheFile() {
    auto t = parseTrialFile(R"({"format": "imutrace-trial", "version": 1, "sensors": {"accelerometer": "data/a.csv"}})",
                            "/study/t.json");
    QVERIFY(t.ok());
    const nlohmann::json moved = nlohmann::json::parse(serializeTrialFile(*t, "/study/analysis/t.json"));
    QCOMPARE(moved["sensors"]["accelerometer"].get<std::string>(), std::string("../data/a.csv"));
  }

  void savesAreAtomicKeepTheLastVersionAndLeaveNoTemporaryFiles() {
    const fs::path dir = freshDir("imutrace-test-trial-save");
    auto t = parseTrialFile(kMinimal, dir / "trial.json");
    QVERIFY(t.ok());
    QVERIFY(!saveTrialFile(*t, dir / "trial.json"));
    QVERIFY(!fs::exists(dir / "trial.json~"));  // nothing replaced, nothing kept
    t->path->length_m = 2.5;
    QVERIFY(!saveTrialFile(*t, dir / "trial.json"));  // replacing an existing file
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
    QCOMPARE(files, std::size_t{2});  // the file and its backup
    QCOMPARE(loadTrialFile((dir / "trial.json").string())->path->length_m, 2.5);
    // The backup is the version replaced.
    const auto backup = loadTrialFile((dir / "trial.json~").string());
    QVERIFY(backup.ok());
    QCOMPARE(backup->path->length_m, 1.25);
    const auto failed = saveTrialFile(*t, dir / "no-such-folder" / "trial.json");
    QVERIFY(failed);
    QVERIFY(failed->message.starts_with("cannot write beside it"));
    fs::remove_all(dir);
  }

  void aWriterKilledMidwayLeavesTheOldVersionOrTheNewWhole() {
    const fs::path dir = freshDir("imutrace-test-killed-writer");
    const fs::path target = dir / "trial.json";
    // Versions of 8 MB: a write takes milliseconds, and a kill at a random moment lands inside one.
    const std::string a(8 << 20, 'a'), b(8 << 20, 'b');
    QVERIFY(!writeFileKeepingBackup(target.string(), a));
    // Kills spread over a few saves' time, however fast this machine's disk is.
    const auto start = std::chrono::steady_clock::now();
    QVERIFY(!writeFileKeepingBackup(target.string(), a));
    const auto save_us =
        std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - start);
    std::mt19937 rng(7);
    std::uniform_int_distribution<long> delay_us(save_us.count() / 2, 4 * save_us.count() + 1000);
    // Until five kills have landed inside a write: a fixed 25 rounds landed 8–14 alone, and a
    // busy machine (the suite's other tests beside this one) may land fewer.
    int rounds_killed_inside_a_write = 0, rounds = 0;
    for (; rounds < 400 && rounds_killed_inside_a_write < 5; ++rounds) {
      const pid_t writer = fork();
      QVERIFY(writer >= 0);
      if (writer == 0) {
        for (int i = 0;; ++i) (void)writeFileKeepingBackup(target.string(), i % 2 == 0 ? b : a);
      }
      usleep(static_cast<useconds_t>(delay_us(rng)));
      kill(writer, SIGKILL);
      waitpid(writer, nullptr, 0);
      for (const fs::path& f : {target, fs::path(target.string() + "~")}) {
        const std::string now = contentOf(f);
        QVERIFY2(now == a || now == b, qPrintable(QString("%1 holds %2 bytes").arg(f.c_str()).arg(now.size())));
      }
      // What the kill interrupted is left as a hidden temporary file; it says the kill landed
      // inside a write, and is cleared for the next round.
      bool interrupted = false;
      for (const auto& e : fs::directory_iterator(dir)) {
        if (e.path().filename().string().starts_with(".")) {
          interrupted = true;
          fs::remove(e.path());
        }
      }
      rounds_killed_inside_a_write += interrupted ? 1 : 0;
    }
    qInfo("%d of %d kills landed inside a write", rounds_killed_inside_a_write, rounds);
    QVERIFY(rounds_killed_inside_a_write >= 5);
    fs::remove_all(dir);
  }

  void genericCsvColumnsAreMappedInTheFile() {
    const fs::path dir = freshDir("imutrace-test-trial-csv");
    fs::copy_file(imutrace::test::testDataRoot() / "good/semicolon_decimal_comma.csv", dir / "log.csv");
    const std::string text = R"({"format": "imutrace-trial", "version": 1, "sensors": {
        "accelerometer": {"file": "log.csv", "format": "csv", "columns": ["ax", "ay", "az"], "unit": "g"},
        "gyroscope": {"file": "log.csv", "format": "csv", "columns": [5, 6, 7], "unit": "deg/s", "delimiter": ";"}}})";
    auto t = parseTrialFile(text, dir / "trial.json");
    QVERIFY2(t.ok(), t.ok() ? "" : t.error().str().c_str());
    auto trial = importTrial(*t);
    QVERIFY2(trial.ok(), trial.ok() ? "" : trial.error().str().c_str());
    QCOMPARE(trial->name, std::string("imutrace-test-trial-csv"));
    QCOMPARE(trial->find(SensorKind::Gyroscope)->size(), std::size_t{4});
    IMUTRACE_COMPARE_NEAR(trial->find(SensorKind::Gyroscope)->value(0, 0), 0.5 * kPi / 180, 1e-15, 0);
    // The mapping survives a save.
    const nlohmann::json saved = nlohmann::json::parse(serializeTrialFile(*t, dir / "trial.json"));
    QCOMPARE(saved["sensors"]["gyroscope"]["columns"][0].get<std::string>(), std::string("5"));
    QCOMPARE(saved["sensors"]["gyroscope"]["delimiter"].get<std::string>(), std::string(";"));
    fs::remove_all(dir);
  }

  void aFileOfAnotherSensorIsRefused() {
    const fs::path gyro = imutrace::test::testDataRoot() /
                          "good/skips_MetaWear_2019-09-14T13.41.43.335_F1E55E2FE95F_Gyroscope_100.000Hz_1.4.5.csv";
    nlohmann::json doc{{"format", "imutrace-trial"}, {"version", 1}, {"sensors", {{"accelerometer", gyro.string()}}}};
    auto t = parseTrialFile(doc.dump(), "/x/t.json");
    QVERIFY(t.ok());
    const auto trial = importTrial(*t);
    QVERIFY(!trial.ok());
    QCOMPARE(trial.error().str(), "/x/t.json: sensors.accelerometer: " + gyro.string() + " holds a gyroscope stream");
  }
};

QTEST_GUILESS_MAIN(TestTrialFile)
#include "test_trial_file.moc"
