// imutrace: the workbench.
//   imutrace [INPUTS...] [--export-all FOLDER] [--screenshot OUT.png [--size WxH] [--time-cursor S] [--time-range
//   FROM:TO]]
// INPUTS are what File > Open takes: a trial file, MetaBase files or folders, CSV files.
// --screenshot opens the inputs, renders the whole window to OUT.png and exits (docs, tests).
#include <QApplication>
#include <QCommandLineParser>
#include <QScreen>
#include <QTimer>
#include <cstdio>
#include <optional>

#include "imutrace/ui/main_window.hpp"
#include "imutrace/ui/signal_charts.hpp"
#include "imutrace/ui/trial_document.hpp"
#include "imutrace/ui/vtk_view.hpp"

int main(int argc, char** argv) {
  imutrace::ui::setVtkSurfaceFormat();
  QApplication::setOrganizationName("imutrace");
  QApplication::setApplicationName("imutrace");
  QApplication::setApplicationVersion(IMUTRACE_VERSION);

  QCommandLineParser parser;
  parser.setApplicationDescription("imutrace: IMU logs to trustworthy 3D trajectories");
  const QCommandLineOption help({"h", "help"}, "Show this help and exit.");
  const QCommandLineOption version({"v", "version"}, "Show the version and exit.");
  parser.addPositionalArgument("inputs", "A trial file, MetaBase files or folders, or CSV files");
  const QCommandLineOption screenshot("screenshot", "Render the window to this PNG and exit.", "png");
  const QCommandLineOption size("size", "Window size for --screenshot, WxH.", "WxH", "1400x900");
  const QCommandLineOption cursor("time-cursor", "Put the time cursor (and the 3D view's IMU) at this time, s.",
                                  "seconds");
  const QCommandLineOption range_option("time-range", "Show this time range on the charts, FROM:TO in s.", "from:to");
  const QCommandLineOption export_all("export-all",
                                      "Write every plot (PNG, SVG, PDF), the 3D view and the CSV files "
                                      "into this folder and exit.",
                                      "folder");
  parser.addOptions({help, version, screenshot, size, cursor, range_option, export_all});
  // --help and --version answer before the application, which needs a display; the rest is
  // parsed by it, which takes Qt's own options (-platform, -style, …) out first.
  QStringList arguments;
  for (int i = 0; i < argc; ++i) arguments << QString::fromLocal8Bit(argv[i]);
  if (const bool parsed = parser.parse(arguments); parsed && parser.isSet(help)) {
    std::fputs(qPrintable(parser.helpText().replace("<executable_name>", "imutrace")), stdout);
    return 0;
  } else if (parsed && parser.isSet(version)) {
    std::printf("imutrace %s\n", IMUTRACE_VERSION);
    return 0;
  }
  QApplication app(argc, argv);
  parser.process(app);

  imutrace::ui::MainWindow window;
  const QStringList inputs = parser.positionalArguments();
  // The command line's inputs failing to open say so on stderr too (its user may not look at
  // the status bar); later opens are the window's business.
  QObject::connect(
      &window, &imutrace::ui::MainWindow::opened, &window,
      [](const QString& error) {
        if (!error.isEmpty()) std::fprintf(stderr, "%s\n", qPrintable(error));
      },
      Qt::SingleShotConnection);
  if (!parser.isSet(screenshot) && !parser.isSet(export_all)) {
    // Shown first: opening may ask (an autosave to recover), and a question over a window not
    // yet shown is not seen under some window managers (openbox): the program looked hung.
    window.show();
    if (!inputs.isEmpty()) window.open(inputs);
    return QApplication::exec();
  }

  // --export-all and --screenshot: once the inputs are open and processed, on the application's
  // own event loop (nothing waits inside another).
  window.setInteractive(false);
  std::optional<QStringList> range;
  if (parser.isSet(range_option)) {
    range = parser.value(range_option).split(':');
    if (range->size() != 2) {
      std::fprintf(stderr, "--time-range: expected FROM:TO in seconds, e.g. 7.5:10\n");
      return 2;
    }
  }
  const QStringList wh = parser.value(size).split('x');
  if (wh.size() != 2 || wh[0].toInt() <= 0 || wh[1].toInt() <= 0) {
    std::fprintf(stderr, "--size: expected WxH, e.g. 1400x900\n");
    return 2;
  }
  // Once the inputs are open (or failed to open) and processed: write, then quit.
  const auto finish = [&](const QString& open_error) {
    if (parser.isSet(export_all)) {
      const QString failed = open_error.isEmpty() ? window.exportAll(parser.value(export_all)) : open_error;
      if (!failed.isEmpty() && open_error.isEmpty()) std::fprintf(stderr, "%s\n", qPrintable(failed));
      QApplication::exit(failed.isEmpty() ? 0 : 2);
      return;
    }
    if (parser.isSet(cursor)) window.charts().setTimeCursor(parser.value(cursor).toDouble());
    if (range) window.charts().setTimeRange((*range)[0].toDouble(), (*range)[1].toDouble());
    QTimer::singleShot(300, &window, [&, open_error] {
      const bool saved = window.grab().save(parser.value(screenshot));
      if (!saved) std::fprintf(stderr, "%s: cannot write the screenshot\n", qPrintable(parser.value(screenshot)));
      QApplication::exit(saved && open_error.isEmpty() ? 0 : 2);
    });
  };
  const auto whenOpenAndProcessed = [&](const QString& open_error) {
    window.document().whenProcessed(&window, [&, open_error] { finish(open_error); });
  };
  if (parser.isSet(export_all)) {
    window.resize(1600, 1000);
  } else {
    window.resize(wh[0].toInt(), wh[1].toInt());
  }
  window.show();
  QObject::connect(&window, &imutrace::ui::MainWindow::opened, &window, whenOpenAndProcessed);
  // Started from within the event loop, so that even an outcome told at once can end it.
  QTimer::singleShot(0, &window, [&] {
    if (inputs.isEmpty()) {
      whenOpenAndProcessed({});
    } else {
      window.open(inputs);
    }
  });
  return QApplication::exec();
}
