#pragma once
// Waiting in the workbench's tests: the workbench itself never waits (it opens and processes in
// the background and says when it is done); a test waits for what it checks, within a bound.

#include <QEventLoop>
#include <QSignalSpy>
#include <QString>
#include <QStringList>
#include <QTimer>

#include "imutrace/ui/main_window.hpp"
#include "imutrace/ui/trial_document.hpp"

namespace imutrace::test {

/// Longer than any import or run of the test data, even under the sanitizers.
constexpr int kWorkbenchWait_ms = 180'000;

/// Runs the event loop until the newest run has its result (or failure), and not a moment
/// longer: the workbench benchmark times through it.
inline void waitForProcessing(ui::TrialDocument& document) {
  if (!document.isProcessing()) return;
  QEventLoop loop;
  QTimer::singleShot(kWorkbenchWait_ms, &loop,
                     [] { qFatal("processing did not finish within %d s", kWorkbenchWait_ms / 1000); });
  document.whenProcessed(&loop, [&] { loop.quit(); });
  loop.exec();
}

/// MainWindow::open, then the event loop until it tells its outcome: "" or why it failed.
inline QString openAndWait(ui::MainWindow& window, const QStringList& paths) {
  QSignalSpy opened(&window, &ui::MainWindow::opened);
  window.open(paths);
  if (opened.isEmpty() && !opened.wait(kWorkbenchWait_ms)) return "the open did not finish in time";
  return opened.takeFirst().at(0).toString();
}

}  // namespace imutrace::test
