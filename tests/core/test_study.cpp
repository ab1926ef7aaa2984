// A study's table: closed-form statistics, rows that cannot count, and simulated trials whose
// truth is known (the filter's errors against the base algorithm's).
#include <matio.h>
#include <QTest>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "imutrace/io/file_hash.hpp"
#include "imutrace/io/simulation_files.hpp"
#include "imutrace/io/study_file.hpp"
#include "imutrace/io/study_outputs.hpp"
#include "imutrace/io/trial_file.hpp"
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
    const std::string table = nav::studyTableCsv({summary});
    QVERIFY(
        table.starts_with("group,solution,trials,mean_x_m,mean_y_m,mean_z_m,sd_x_m,sd_y_m,sd_z_m\n,base algorithm,2,"));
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
    const std::vector<std::string> found = studyTrialFiles({dir.string()});
    QCOMPARE(found.size(), std::size_t{4});
    QVERIFY(std::count_if(found.begin(), found.end(),
                          [](const std::string& f) { return f.ends_with("bench-high.trial.json"); }) == 1);
    const auto named = nav::processStudyTrial((dir / "run-1" / "bench-high.trial.json").string(), {});
    QVERIFY2(named.processed(), named.error.c_str());
    QCOMPARE(QString::fromStdString(named.name), QString("bench-high"));
    std::filesystem::remove_all(dir);
  }

  void inputsAreNamedByTheirSha256() {
    // FIPS 180-4's examples, and a file read in blocks as a whole.
    QCOMPARE(sha256OfText("abc"), std::string("ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"));
    QCOMPARE(sha256OfText(""), std::string("e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"));
    const auto file = std::filesystem::temp_directory_path() / "imutrace-test-sha256";
    std::ofstream(file, std::ios::binary) << std::string(200'000, 'a');
    QCOMPARE(*sha256OfFile(file.string()), sha256OfText(std::string(200'000, 'a')));
    std::filesystem::remove(file);
    QVERIFY(!sha256OfFile(file.string()));
  }

  void aTrialsOwnKeysWinOverItsGroupsAndThoseOverTheStudys() {
    // A filter setting in the study, its group and the trial: the trial's wins, then the
    // group's, then the study's; a calibration named in the study is found beside the study file.
    const auto dir = std::filesystem::temp_directory_path() / "imutrace-test-study-shared";
    std::filesystem::remove_all(dir);
    const auto s = sim::simulate("rail-straight", 1, {{"sensor_seed", 7}});
    QVERIFY(s.ok());
    for (const char* run : {"a/run", "b/run"}) QVERIFY(!sim::writeSimulation(*s, (dir / run).string()));
    nlohmann::json own = nlohmann::json::parse(std::ifstream(dir / "b" / "run" / "trial.json"));
    own["filter"] = {{"magnet_timing_sigma_s", 0.003}};
    std::ofstream(dir / "b" / "run" / "trial.json") << own.dump();
    std::ofstream(dir / "study.json") << R"({"format": "imutrace-study", "version": 1, "name": "precedence",
      "shared": {"filter": {"magnet_timing_sigma_s": 0.001, "magnet_sigma_m": 0.004}, "noise": "noise.json"},
      "groups": [{"name": "study's", "trials": ["a"]},
                 {"name": "group's", "trials": ["a", "b"],
                  "shared": {"filter": {"magnet_timing_sigma_s": 0.002}}}]})";
    const auto study = loadStudyFile((dir / "study.json").string());
    QVERIFY2(study.ok(), study.ok() ? "" : study.error().str().c_str());
    QCOMPARE(study->name, std::string("precedence"));
    QCOMPARE(study->groups.size(), std::size_t{2});
    QCOMPARE(study->groups[1].trial_files.size(), std::size_t{2});
    QCOMPARE(study->groups[0].shared["noise"].get<std::string>(), (dir / "noise.json").string());
    const auto timingSigma = [&](std::size_t group, std::size_t trial) {
      const auto file = loadTrialFile(study->groups[group].trial_files[trial], study->groups[group].shared);
      if (!file) qFatal("%s", file.error().str().c_str());
      nlohmann::json filter = file->document["filter"];
      filter.erase("magnet_sigma_m");  // the study's, under every trial
      return filter.value("magnet_timing_sigma_s", 0.0);
    };
    QCOMPARE(timingSigma(0, 0), 0.001);
    QCOMPARE(timingSigma(1, 0), 0.002);
    QCOMPARE(timingSigma(1, 1), 0.003);
    const auto both = loadTrialFile(study->groups[1].trial_files[1], study->groups[1].shared);
    QVERIFY(both.ok());
    QCOMPARE(both->document["filter"]["magnet_sigma_m"].get<double>(), 0.004);  // merged, not replaced
    QCOMPARE(both->noise->string(), (dir / "noise.json").string());
    std::filesystem::remove_all(dir);
  }

  void aStudyFileThatCannotBeReadSaysWhereAndWhy() {
    const auto dir = std::filesystem::temp_directory_path() / "imutrace-test-study-bad";
    std::filesystem::create_directories(dir / "empty");
    // Parsed, then its trials looked for (as loadStudyFile does).
    const auto refused = [&](const std::string& text, const std::string& expected, std::size_t line) {
      auto study = parseStudyFile(text, dir / "study.json");
      const Diagnostic error = study ? findStudyTrials(*study).value_or(Diagnostic{}) : study.error();
      qInfo("%s", error.str().c_str());
      return error.message.find(expected) != std::string::npos && error.line == line;
    };
    QVERIFY(refused(R"({"format": "imutrace-trial", "version": 1})", "format: expected \"imutrace-study\"", 1));
    QVERIFY(refused("{\"format\": \"imutrace-study\", \"version\": 2,\n\"trials\": [\"empty\"]}",
                    "newer than this imutrace reads", 1));
    QVERIFY(
        refused("{\"format\": \"imutrace-study\", \"version\": 1,\n\"trials\": [\"empty\"],\n"
                "\"shared\": {\"sensors\": {}}}",
                "sensors, phases and reference are each trial's own", 3));
    QVERIFY(
        refused("{\"format\": \"imutrace-study\", \"version\": 1,\n\"groups\": [{\"name\": \"Exp. 1\",\n"
                "\"trials\": [\"empty\"]}]}",
                "group \"Exp. 1\": no trial files", 2));
    QVERIFY(
        refused("{\"format\": \"imutrace-study\", \"version\": 1,\n\"groups\": [{\"name\": \"Exp. 1\",\n"
                "\"trials\": [\"nowhere\"]}]}",
                "group \"Exp. 1\": " + (dir / "nowhere").string() + " is neither a trial file nor a folder", 2));
    QVERIFY(
        refused("{\"format\": \"imutrace-study\", \"version\": 1, \"trials\": [\"empty\"],\n"
                "\"shared\": {\"filter\": {\"magnet_sigma_m\": -1}}}",
                "magnet_sigma_m", 2));
    QVERIFY(
        refused("{\"format\": \"imutrace-study\", \"version\": 1, \"groups\": [\n{\"name\": \"a\", \"trials\": []},\n"
                "{\"name\": \"all\", \"trials\": []}]}",
                "group \"all\": expected a name of its own", 3));
    std::filesystem::remove_all(dir);
  }

  void theTablesAreTable72sLayoutPerGroup() {
    nav::StudySummary exp1{.group = "Exp. 1 & 2", .trials = 3, .processed = 3, .with_reference = 2};
    exp1.baseline_error_m = nav::axisStatistics({{0.2, 0.0, 0.5}, {0.1, 0.1, 0.4}});
    exp1.estimate_error_m = nav::axisStatistics({{0.002, 0.01, 0.08}, {0.004, 0.02, 0.09}});
    nav::StudySummary all = exp1;
    all.group = "all";
    const std::string md = nav::studyTableMarkdown({exp1, all});
    QVERIFY(md.starts_with("| | n | X w/ KF | X w/o KF | Y w/ KF | Y w/o KF | Z w/ KF | Z w/o KF |\n|---|"));
    QVERIFY(md.find("| Exp. 1 & 2 | 2 | 0.0030 (0.0014) | 0.1500 (0.0707) | 0.0150 (0.0071) | 0.0500 (0.0707) | "
                    "0.0850 (0.0071) | 0.4500 (0.0707) |\n") != std::string::npos);
    const std::string tex = nav::studyTableLatex({exp1, all});
    QVERIFY(tex.find("\\begin{tabular}{lrllllll}") != std::string::npos);
    QVERIFY(tex.find("Exp. 1 \\& 2 & 2 & 0.0030 (0.0014) & 0.1500 (0.0707)") != std::string::npos);
    QVERIFY(tex.find("\\end{table}") != std::string::npos);
  }

  void aStudyGivesTheSameOutputsWhateverItsJobsAndCarriesOnPastACorruptTrial() {
    // Two groups of simulated rails and a trial whose accelerometer file is cut short: its row
    // says why, the others are what processing each alone gives, and every output file is the
    // same byte for byte with one job and with two.
    const auto dir = std::filesystem::temp_directory_path() / "imutrace-test-study-jobs";
    std::filesystem::remove_all(dir);
    for (unsigned seed = 1; seed <= 4; ++seed) {
      const auto s = sim::simulate("rail-straight", seed, {{"sensor_seed", 7}});
      QVERIFY(s.ok());
      QVERIFY(
          !sim::writeSimulation(*s, (dir / (seed <= 2 ? "exp1" : "exp2") / ("run-" + std::to_string(seed))).string()));
    }
    std::filesystem::copy(dir / "exp2" / "run-4", dir / "exp2" / "run-5");
    for (const auto& entry : std::filesystem::directory_iterator(dir / "exp2" / "run-5")) {
      if (entry.path().filename().string().find("Accelerometer") != std::string::npos)
        std::ofstream(entry.path()) << "epoch (ms),time (-13:00),elapsed (s),x-axis (g)\n1,2,x";
    }
    std::ofstream(dir / "study.json") << R"({"format": "imutrace-study", "version": 1, "name": "jobs",
      "groups": [{"name": "Exp. 1", "trials": ["exp1"]}, {"name": "Exp. 2, σ", "trials": ["exp2"]}]})";
    const auto study = loadStudyFile((dir / "study.json").string());
    QVERIFY(study.ok());
    std::vector<std::vector<nav::StudyTrial>> runs;
    for (const unsigned jobs : {1u, 2u}) {
      const std::string out = (dir / ("out-" + std::to_string(jobs))).string();
      std::size_t told = 0;
      runs.push_back(
          nav::processStudy(*study, {}, jobs, out, [&](std::size_t, const auto&, std::size_t done, std::size_t total) {
            QCOMPARE(total, std::size_t{5});
            told = std::max(told, done);
          }));
      QCOMPARE(told, std::size_t{5});
      QVERIFY(!nav::writeStudyOutputs(runs.back(), {.name = study->name, .study_file = study->location.string()}, out));
    }
    const std::vector<nav::StudyTrial>& rows = runs.front();
    QCOMPARE(rows.size(), std::size_t{5});
    QVERIFY(!rows[4].processed());
    QVERIFY2(rows[4].error.find("Accelerometer") != std::string::npos, rows[4].error.c_str());
    for (std::size_t i = 0; i < 4; ++i) {
      QVERIFY2(rows[i].processed(), rows[i].error.c_str());
      const nav::StudyTrial alone = nav::processStudyTrial(rows[i].trial_file, {});
      QCOMPARE(alone.final_position_m->value, rows[i].final_position_m->value);
      QCOMPARE(rows[i].group, std::string(i < 2 ? "Exp. 1" : "Exp. 2, σ"));
      QVERIFY(rows[i].motion.distance_m > 0.5 && rows[i].motion.peak_speed_mps > rows[i].motion.mean_speed_mps);
    }
    const auto summaries = nav::studySummaries(rows);
    QCOMPARE(summaries.size(), std::size_t{3});  // the two groups and the study
    QCOMPARE(summaries[1].trials, std::size_t{3});
    QCOMPARE(summaries[1].processed, std::size_t{2});
    const auto differing = [&] {
      std::vector<std::string> out;
      for (const auto& entry : std::filesystem::recursive_directory_iterator(dir / "out-1")) {
        if (!entry.is_regular_file()) continue;
        const auto relative = std::filesystem::relative(entry.path(), dir / "out-1");
        std::ifstream a(entry.path(), std::ios::binary), b(dir / "out-2" / relative, std::ios::binary);
        const std::string ta{std::istreambuf_iterator<char>(a), {}}, tb{std::istreambuf_iterator<char>(b), {}};
        if (ta != tb || !b) out.push_back(relative.string());
      }
      return out;
    }();
    QVERIFY2(differing.empty(), differing.empty() ? "" : differing.front().c_str());
    const auto files = [](const std::filesystem::path& out) {
      return std::count_if(std::filesystem::recursive_directory_iterator(out), {},
                           [](const auto& e) { return e.is_regular_file(); });
    };
    QCOMPARE(files(dir / "out-2"), files(dir / "out-1"));
    // Every row of trials.csv has its header's columns (a field's commas quoted).
    std::ifstream trials_csv(dir / "out-1" / "trials.csv");
    const auto columns = [](const std::string& row) {
      std::size_t n = 1;
      bool quoted = false;
      for (const char c : row) {
        if (c == '"') quoted = !quoted;
        if (c == ',' && !quoted) ++n;
      }
      return n;
    };
    std::string row;
    std::getline(trials_csv, row);
    const std::size_t header_columns = columns(row);
    while (std::getline(trials_csv, row)) QCOMPARE(columns(row), header_columns);
    QVERIFY(std::filesystem::exists(dir / "out-2" / "trials" / "004-run-4" / "trajectory.csv"));
    // The rails' forward speed against the distance along them: the group's mean of its two
    // trials in the middle of the rail is the simulated cruise, 0.125 m/s, within 2 % (the
    // uncalibrated device's estimated speed there is 1-2 mm/s off the truth's).
    std::ifstream mean_file(dir / "out-1" / "speed_along_path_mean.csv");
    std::string line;
    std::getline(mean_file, line);
    QCOMPARE(line, std::string("group,along_path_m,trials,mean_speed_mps,sd_speed_mps"));
    std::size_t cruising = 0;
    while (std::getline(mean_file, line)) {
      if (!line.starts_with("Exp. 1,0.6")) continue;  // 0.6 m along the 1.25 m rail
      ++cruising;
      const QStringList cells = QString::fromStdString(line).split(',');
      QCOMPARE(cells[2], QString("2"));
      QVERIFY2(std::abs(cells[3].toDouble() - 0.125) < 0.0025, line.c_str());
    }
    QCOMPARE(cruising, std::size_t{2});  // the bins centred at 0.625 and 0.675 m
    // study.mat as Matlab's load reads it: the table, a row a trial, each processed trial's own
    // struct with its signals and trajectory.
    mat_t* mat = Mat_Open((dir / "out-1" / "study.mat").string().c_str(), MAT_ACC_RDONLY);
    QVERIFY(mat != nullptr);
    matvar_t* table = Mat_VarRead(mat, "study");
    matvar_t* trials_var = Mat_VarRead(mat, "trials");
    matvar_t* first = Mat_VarRead(mat, "trial_001");
    QVERIFY(table && trials_var && first);
    QVERIFY(Mat_VarRead(mat, "trial_005") == nullptr);  // the corrupt one has none
    // MATLAB's chars: UTF-16.
    const auto text = [](matvar_t* v) {
      const auto* units = static_cast<const char16_t*>(v->data);
      return std::u16string(units, units + v->nbytes / 2);
    };
    const auto doubles = [](matvar_t* v) { return static_cast<const double*>(v->data); };
    QVERIFY(text(Mat_VarGetStructFieldByName(table, "name", 0)) == u"jobs");
    QVERIFY(Mat_VarGetNumberOfFields(trials_var) > 10 && trials_var->dims[1] == 5);
    QVERIFY(text(Mat_VarGetStructFieldByName(trials_var, "group", 3)) == u"Exp. 2, σ");
    const double* final_m = doubles(Mat_VarGetStructFieldByName(trials_var, "final_m", 0));
    for (int a = 0; a < 3; ++a) QCOMPARE(final_m[a], rows[0].final_position_m->value[a]);
    matvar_t* position =
        Mat_VarGetStructFieldByName(Mat_VarGetStructFieldByName(first, "estimate", 0), "position_m", 0);
    QCOMPARE(position->dims[1], std::size_t{3});
    const std::size_t n = position->dims[0];
    QVERIFY(n > 1000);
    matvar_t* accel = Mat_VarGetStructFieldByName(
        Mat_VarGetStructFieldByName(Mat_VarGetStructFieldByName(first, "signals", 0), "accelerometer", 0), "values", 0);
    QCOMPARE(accel->dims[0], n);  // the estimate at every accelerometer sample
    for (matvar_t* v : {table, trials_var, first}) Mat_VarFree(v);
    Mat_Close(mat);
    const nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "out-1" / "summary.json"));
    QCOMPARE(summary["trials"][0]["inputs"].size(), std::size_t{4});  // the trial file and its three recordings
    QCOMPARE(summary["trials"][0]["inputs"][0]["sha256"].get<std::string>().size(), std::size_t{64});
    std::filesystem::remove_all(dir);
  }
};

QTEST_GUILESS_MAIN(TestStudy)
#include "test_study.moc"
