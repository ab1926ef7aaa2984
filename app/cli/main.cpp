// imutrace-cli: the headless command line. Thin: options here, work in imutrace_core.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "imutrace/diagnostic.hpp"

int main(int argc, char** argv) {
  CLI::App app{"imutrace-cli: IMU logs to trustworthy trajectories (headless)", "imutrace-cli"};
  app.set_version_flag("--version", std::string("imutrace-cli ") + IMUTRACE_VERSION);
  app.require_subcommand(1);
  const auto run_info = imutrace::cli::addInfoCommand(app);
  const auto run_simulate = imutrace::cli::addSimulateCommand(app);
  const auto run_allan = imutrace::cli::addAllanCommand(app);
  const auto run_calibrate = imutrace::cli::addCalibrateCommand(app);
  const auto run_process = imutrace::cli::addProcessCommand(app);
  const auto run_study = imutrace::cli::addStudyCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return imutrace::cli::kExitBadInput;
  }
  const auto run = [&] {
    if (app.got_subcommand("info")) return run_info();
    if (app.got_subcommand("simulate")) return run_simulate();
    if (app.got_subcommand("allan")) return run_allan();
    if (app.got_subcommand("calibrate")) return run_calibrate();
    if (app.got_subcommand("process")) return run_process();
    if (app.got_subcommand("study")) return run_study();
    return imutrace::cli::kExitBadInput;
  };
  int code = imutrace::cli::kExitBadInput;
  if (const auto thrown = imutrace::failureThrownBy([&] { code = run(); })) {
    std::cerr << "imutrace-cli: " << *thrown << "\n";
    return imutrace::cli::kExitBadInput;
  }
  return code;
}
