// Bad input gets a clear message naming the file, the line and what was expected; nothing
// crashes, whatever the bytes. The corpus is tests/data/bad: every input beside the message
// it must produce (NAME.expected, with {file} and {dir} standing for its path and folder).
#include <QTest>
#include <fstream>
#include <random>

#include "imutrace/io/recordings.hpp"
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

  void missingPathsAreNamed() {
    const auto result = importInputs({"/nonexistent/imutrace/trial"});
    QVERIFY(!result.ok());
    QCOMPARE(QString::fromStdString(result.error().str()),
             QString("/nonexistent/imutrace/trial: no such file or folder"));
  }
};

QTEST_GUILESS_MAIN(TestBadInput)
#include "test_bad_input.moc"
