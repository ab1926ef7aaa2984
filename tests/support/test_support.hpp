#pragma once
// Helpers for the Qt Test suites: where the data are, and comparisons that say what differed.

#include <QString>
#include <QTest>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

namespace imutrace::test {

/// The real recordings beside the clone (../shared/data), or $IMUTRACE_SHARED_DATA.
inline std::filesystem::path sharedDataRoot() {
  if (const char* env = std::getenv("IMUTRACE_SHARED_DATA")) return env;
  return IMUTRACE_SHARED_DATA_DIR;
}

/// The project's own test inputs (tests/data).
inline std::filesystem::path testDataRoot() {
  return IMUTRACE_TEST_DATA_DIR;
}

/// |actual - expected| <= abs_tol + rel_tol·|expected|, with a message giving all three.
inline bool near(double actual, double expected, double abs_tol, double rel_tol, const char* what,
                 std::string& message) {
  const double diff = std::abs(actual - expected);
  if (diff <= abs_tol + rel_tol * std::abs(expected)) return true;
  std::ostringstream out;
  out.precision(12);
  out << what << ": expected " << expected << ", got " << actual << ", difference " << diff << " (tolerance " << abs_tol
      << " + " << rel_tol << "·|expected|)";
  message = out.str();
  return false;
}

}  // namespace imutrace::test

/// Skips the test when a shared recording is absent (a user's fresh clone has no ../shared).
#define IMUTRACE_REQUIRE_SHARED(relative, var)                                     \
  const std::filesystem::path var = imutrace::test::sharedDataRoot() / (relative); \
  if (!std::filesystem::exists(var))                                               \
  QSKIP(qPrintable(QString("shared recording not found: %1").arg(QString::fromStdString(var.string()))))

#define IMUTRACE_COMPARE_NEAR(actual, expected, abs_tol, rel_tol)                                      \
  do {                                                                                                 \
    std::string imutrace_message_;                                                                     \
    if (!imutrace::test::near((actual), (expected), (abs_tol), (rel_tol), #actual, imutrace_message_)) \
      QFAIL(imutrace_message_.c_str());                                                                \
  } while (false)
