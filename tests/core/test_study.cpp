// A study's table: closed-form statistics, rows that cannot count, and simulated trials whose
// truth is known (the filter's errors against the base algorithm's).
#include <QTest>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "imutrace/io/simulation_files.hpp"
#include "imutrace/io/study_outputs.hpp"
#include "imutrace/nav/study.hpp"
#include "imutrace/sim/simulator.hpp"

using namespace imutrace;

namespace {

nav::StudyTrial row(const Eigen::Vector3d& estimate, std::optional<Eigen::Vector3d> reference,
                    const Eigen::Vector3d& baseline = Eigen::Vector3d::Zero()) {
  nav::StudyTrial t;
  t.reference_m = reference;
  t.baseline_final_m = baseline;
  t.final_position_m = nav::Estimate3{estimate};
  return t;
}

}  // namespace

class TestStudy : public QObject {
  Q_OBJECT
 private slots:
  void theTableIsTheSampleMeanAndDeviation() {
    const auto s = nav::axisStatistics({{1, 2, 3}, {3, 2, 1}, {2, 2, 5}});
    QCOMPARE(s.count, std::size_t{3});
    QCOMPARE(s.mean, Eigen::Vector3d(2, 2, 3));
    QCOMPARE(s.sd.x(), 1.0);  // n − 1
    QCOMPARE(s.sd.y(), 0.0);
    QCOMPARE(s.sd.z(), 2.0);
    const auto one = nav::axisStatistics({{1, 1, 1}});
    QVERIFY(std::isnan(one.sd.x()));  // one trial has no spread
  }

  void onlyProcessedTrialsWithAReferenceCount() {
    const Eigen::Vector3d ref(1, 0, 0);
    std::vector<nav::StudyTrial> trials{row({1.1, 0, 0}, ref, {2, 0, 0}), row({0.9, 0.2, 0}, ref, {0, 0, 0}),
                                        row({5, 5, 5}, std::nullopt)};
    trials.push_back(row({9, 9, 9}, ref));
    trials.back().error = "no prior static phase";
    const auto summary = nav::summarizeStudy(trials);
    QCOMPARE(summary.trials, std::size_t{4});
    QCOMPARE(summary.processed, std::size_t{3});
    QCOMPARE(summary.with_reference, std::size_t{2});
    QCOMPARE(summary.estimate_error_m.count, std::size_t{2});
    QVERIFY((summary.estimate_error_m.mean - Eigen::Vector3d(0, 0.1, 0)).norm() < 1e-12);
    QVERIFY(std::abs(summary.estimate_error_m.sd.x() - std::sqrt(0.02)) < 1e-12);
    QVERIFY((summary.baseline_error_m.mean - Eigen::Vector3d(0, 0, 0)).norm() < 1e-12);
    const std::string table = nav::studyTableCsv(summary);
    QVERIFY(table.starts_with("solution,trials,mean_x_m,mean_y_m,mean_z_m,sd_x_m,sd_y_m,sd_z_m\nbase algorithm,2,"));
    const std::string rows = nav::studyTrialsCsv(trials);
    QCOMPARE(std::count(rows.begin(), rows.end(), '\n'), 5);
    QVERIFY(rows.find(",no prior static phase,") != std::string::npos);
  }

  void simulatedRailTrialsGiveTheFiltersMillimetres() {
    // Exp. 1 of the thesis, three runs of one uncalibrated device: the base algorithm drifts by
    // metres, the filter and smoother stay within millimetres of the start (a round trip).
    const auto dir = std::filesystem::temp_directory_path() / "imutrace-test-study";
    std::filesystem::remove_all(dir);
    std::vector<nav::StudyTrial> trials;
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const auto s = sim::simulate("rail-straight", seed, {{"sensor_seed", 7}});
      QVERIFY(s.ok());
      const std::string folder = (dir / ("run-" + std::to_string(seed))).string();
      QVERIFY(!sim::writeSimulation(*s, folder));
      trials.push_back(nav::processStudyTrial(folder + "/trial.json", {}));
      QVERIFY2(trials.back().processed(), trials.back().error.c_str());
    }
    trials.push_back(nav::processStudyTrial((dir / "missing.json").string(), {}));
    QVERIFY(!trials.back().processed());
    const auto summary = nav::summarizeStudy(trials);
    QCOMPARE(summary.estimate_error_m.count, std::size_t{3});
    qInfo("filter mean error %.4f %.4f %.4f m, sd %.4f %.4f %.4f m; base algorithm sd x %.3f m",
          summary.estimate_error_m.mean.x(), summary.estimate_error_m.mean.y(), summary.estimate_error_m.mean.z(),
          summary.estimate_error_m.sd.x(), summary.estimate_error_m.sd.y(), summary.estimate_error_m.sd.z(),
          summary.baseline_error_m.sd.x());
    QVERIFY(summary.estimate_error_m.mean.norm() < 0.005);
    QVERIFY(summary.estimate_error_m.sd.maxCoeff() < 0.005);
    QVERIFY(summary.baseline_error_m.mean.cwiseAbs().maxCoeff() > 10 * summary.estimate_error_m.mean.norm());
    // A recording of a folder of several saved by the workbench as NAME.trial.json is found, and
    // named NAME; other JSON files are not trials.
    std::filesystem::copy_file(dir / "run-1" / "trial.json", dir / "run-1" / "bench-high.trial.json");
    std::ofstream(dir / "run-1" / "notes.json") << "{}";
    const std::vector<std::string> found = nav::studyTrialFiles({dir.string()});
    QCOMPARE(found.size(), std::size_t{4});
    QVERIFY(std::count_if(found.begin(), found.end(),
                          [](const std::string& f) { return f.ends_with("bench-high.trial.json"); }) == 1);
    const auto named = nav::processStudyTrial((dir / "run-1" / "bench-high.trial.json").string(), {});
    QVERIFY2(named.processed(), named.error.c_str());
    QCOMPARE(QString::fromStdString(named.name), QString("bench-high"));
    std::filesystem::remove_all(dir);
  }
};

QTEST_GUILESS_MAIN(TestStudy)
#include "test_study.moc"
