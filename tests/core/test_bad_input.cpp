// Bad input gets a clear message naming the file, the line and what was expected; nothing
// crashes, whatever the bytes. The corpus is tests/data/bad: every input beside the message
// it must produce (NAME.expected, with {file} and {dir} standing for its path and folder).
#include <QTemporaryDir>
#include <QTest>
#include <fstream>
#include <functional>
#include <random>
#include <set>
#include <stdexcept>

#include "imutrace/io/atomic_file.hpp"
#include "imutrace/io/calibration_file.hpp"
#include "imutrace/io/noise_file.hpp"
#include "imutrace/io/recordings.hpp"
#include "imutrace/io/trial_file.hpp"
#include "imutrace/nav/process.hpp"
#include "test_support.hpp"

using namespace imutrace;
namespace fs = std::filesystem;

namespace {

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

void replaceAll(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
}

/// Every member (leaves and the objects and lists holding them) of `doc`, as JSON pointers.
std::set<std::string> memberPointers(const nlohmann::json& doc) {
  std::set<std::string> out;
  const nlohmann::json flat = doc.flatten();  // kept: items() of a temporary would dangle
  for (const auto& [leaf, value] : flat.items()) {
    // "/a/b/0", then "/a/b", then "/a".
    for (std::string p = leaf; !p.empty(); p = p.substr(0, p.find_last_of('/'))) out.insert(p);
  }
  return out;
}

/// `doc` with each member in turn replaced by a value of each other JSON type, handed to `read`
/// (which returns whether it refused it); counts what was tried and refused. An exception
/// escaping `read` fails the test.
std::pair<int, int> everyWrongType(const nlohmann::json& doc, const std::function<bool(const nlohmann::json&)>& read) {
  const std::vector<nlohmann::json> others{42,
                                           -1.5,
                                           "text",
                                           true,
                                           nullptr,
                                           nlohmann::json::array(),
                                           nlohmann::json::object(),
                                           nlohmann::json::array({1, "x"})};
  int tried = 0, refused = 0;
  for (const std::string& pointer : memberPointers(doc)) {
    for (const nlohmann::json& other : others) {
      nlohmann::json changed = doc;
      changed[nlohmann::json::json_pointer(pointer)] = other;
      try {
        refused += read(changed) ? 1 : 0;
      } catch (const std::exception& e) {
        qFatal("%s set to %s: the reader threw '%s'", pointer.c_str(), other.dump().c_str(), e.what());
      }
      ++tried;
    }
  }
  return {tried, refused};
}

}  // namespace

class TestBadInput : public QObject {
  Q_OBJECT
 private slots:
  void corpusFilesGiveTheirMessages_data() {
    QTest::addColumn<QString>("input");
    QTest::addColumn<QString>("expected");
    const fs::path dir = imutrace::test::testDataRoot() / "bad";
    std::vector<fs::path> inputs;
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().extension() != ".expected") inputs.push_back(entry.path());
    std::sort(inputs.begin(), inputs.end());
    for (const auto& input : inputs) {
      fs::path expected = input;
      expected.replace_extension(".expected");
      QTest::newRow(input.filename().string().c_str())
          << QString::fromStdString(input.string()) << QString::fromStdString(expected.string());
    }
    QVERIFY(inputs.size() >= 15);
  }
  void corpusFilesGiveTheirMessages() {
    QFETCH(QString, input);
    QFETCH(QString, expected);
    QVERIFY2(fs::exists(expected.toStdString()), "every corpus file needs its .expected message");
    std::string message = readText(expected.toStdString());
    replaceAll(message, "{file}", input.toStdString());
    replaceAll(message, "{dir}", fs::absolute(fs::path(input.toStdString())).parent_path().lexically_normal().string());
    const auto result = importInputs({input.toStdString()});
    QVERIFY2(!result.ok(), "bad input was accepted");
    QCOMPARE(QString::fromStdString(result.error().str()), QString::fromStdString(message));
  }

  void randomBytesNeverCrashAndNameTheFile() {
    const fs::path dir = fs::temp_directory_path() / "imutrace-test-bad-input";
    fs::create_directories(dir);
    for (unsigned seed = 1; seed <= 40; ++seed) {
      std::mt19937 rng(seed);
      const fs::path file = dir / ("garbage" + std::to_string(seed) + ".csv");
      {
        std::ofstream out(file, std::ios::binary);
        const std::size_t size = rng() % 200000;
        for (std::size_t i = 0; i < size; ++i) {
          // Mostly digits, commas and newlines now and then, so that some garbage looks like rows.
          const unsigned r = rng() % 16;
          out.put(r < 6 ? static_cast<char>('0' + rng() % 10) : r < 8 ? ',' : r == 8 ? '\n' : static_cast<char>(rng()));
        }
      }
      const auto result = importInputs({file.string()});
      if (!result.ok()) QVERIFY2(result.error().file == file.string(), result.error().str().c_str());
    }
    fs::remove_all(dir);
  }

  void aHundredMegabyteLineIsSkippedNotBuffered() {
    const fs::path file =
        fs::temp_directory_path() /
        "imutrace-long_MetaWear_2019-09-14T13.41.43.335_F1E55E2FE95F_Accelerometer_100.000Hz_1.4.5.csv";
    {
      std::ofstream out(file, std::ios::binary);
      out << "epoch (ms),time (-05:00),elapsed (s),x-axis (g),y-axis (g),z-axis (g)\n";
      const std::string chunk(1 << 20, '7');
      for (int i = 0; i < 100; ++i) out << chunk;
      out << "\n1568482903474,t,0.000,0.1,0.2,0.9\n1568482903484,t,0.010,0.1,0.2,0.9\n";
    }
    const auto trials = importInputs({file.string()});
    fs::remove(file);
    QVERIFY2(trials.ok(), trials.ok() ? "" : trials.error().str().c_str());
    const SensorStream& s = trials->front().streams.front();
    QCOMPARE(s.size(), std::size_t{2});
    QCOMPARE(s.provenance.skipped_rows, std::size_t{1});
    QCOMPARE(s.provenance.skipped_examples.front().str(), file.string() + ":2: line longer than 1048576 bytes");
    QCOMPARE(s.provenance.lines.lineOf(0), std::uint32_t{3});
  }

  void aMemberOfTheWrongTypeIsAMessageNeverAnException() {
    // The sample's trial file with filter settings and phases set, its calibration, a noise file:
    // every member in turn of every other type is read (or refused with a message), never thrown.
    const fs::path sample = fs::path(IMUTRACE_SAMPLES_DIR) / "simulated-pipe";
    nlohmann::json trial = nlohmann::json::parse(readText(sample / "trial.json"));
    trial["filter"] = {{"magnet_sigma_m", 0.004}, {"use_pipe", true}};
    trial["phases"] = {{{"kind", "prior_static"}, {"start_s", 0.0}, {"end_s", 7.9}},
                       {{"kind", "dynamic"}, {"start_s", 7.9}, {"end_s", 9.0}}};
    const auto [trial_tried, trial_refused] = everyWrongType(trial, [&](const nlohmann::json& changed) {
      const auto parsed = parseTrialFile(changed.dump(), sample / "trial.json");
      if (!parsed) return true;
      return !nav::settingsForTrial(*parsed).ok();
    });
    QTemporaryDir dir;
    const std::string written = dir.filePath("file.json").toStdString();
    const auto viaFile = [&](auto&& load) {
      return [&, load](const nlohmann::json& changed) {
        if (writeFileAtomically(written, changed.dump())) qFatal("cannot write %s", written.c_str());
        return load();
      };
    };
    const nlohmann::json calibration = nlohmann::json::parse(readText(sample / "calibration.json"));
    const auto [calibration_tried, calibration_refused] =
        everyWrongType(calibration, viaFile([&] { return !loadCalibration(written).ok(); }));
    const nlohmann::json noise{{"format", "imutrace-noise"},
                               {"version", 1},
                               {"filter_settings", {{"accel_noise_density_mps2_per_rthz", 0.002}}}};
    const auto [noise_tried, noise_refused] = everyWrongType(noise, viaFile([&] {
                                                               nav::FilterSettings s;
                                                               return nav::applyNoiseFile(s, written).has_value();
                                                             }));
    qInfo("wrong types refused with a message: trial file %d of %d, calibration %d of %d, noise file %d of %d",
          trial_refused, trial_tried, calibration_refused, calibration_tried, noise_refused, noise_tried);
    // Most are refused: a reader that took anything would pass the loops above too.
    QVERIFY(trial_refused > trial_tried / 2);
    QVERIFY(calibration_refused > calibration_tried / 2);
    QVERIFY(noise_refused > noise_tried / 2);
  }

  void whatSlipsPastTheDiagnosticsIsAFailureNotTheEnd() {
    // The program's boundaries (each command, the workbench's workers, each trial of a study)
    // run their work through failureThrownBy.
    QVERIFY(!failureThrownBy([] {}));
    QCOMPARE(*failureThrownBy([] { throw std::runtime_error("a reader's slip"); }),
             std::string("internal error: a reader's slip"));
    QCOMPARE(*failureThrownBy([] { throw std::bad_alloc(); }), std::string("out of memory"));
    QCOMPARE(*failureThrownBy([] { throw 3; }), std::string("internal error: an exception of unknown type"));
    const auto wrong_type = failureThrownBy([] { (void)nlohmann::json("text").get<int>(); });
    QVERIFY(wrong_type && wrong_type->find("type_error") != std::string::npos);
  }

  void missingPathsAreNamed() {
    const auto result = importInputs({"/nonexistent/imutrace/trial"});
    QVERIFY(!result.ok());
    QCOMPARE(QString::fromStdString(result.error().str()),
             QString("/nonexistent/imutrace/trial: no such file or folder"));
  }
};

QTEST_GUILESS_MAIN(TestBadInput)
#include "test_bad_input.moc"
