// `imutrace-cli simulate`: a trial with known truth, written as a MetaBase export.
#include <iostream>
#include <memory>

#include "assignment.hpp"
#include "commands.hpp"
#include "imutrace/io/simulation_files.hpp"
#include "imutrace/sim/simulator.hpp"

namespace imutrace::cli {
namespace {

struct SimulateOptions {
  std::string scenario;
  unsigned seed = 1;
  std::string out;
  std::vector<std::string> sets;
  bool list = false;
};

int runSimulate(const SimulateOptions& o) {
  if (o.list || o.scenario.empty()) {
    for (const auto& name : o.scenario.empty() ? sim::scenarioNames() : std::vector<std::string>{o.scenario}) {
      const auto parameters = sim::simulationParameters(name);
      if (!parameters) {
        std::cerr << parameters.error().str() << "\n";
        return kExitBadInput;
      }
      std::cout << name << "\n";
      for (const auto& [key, value] : *parameters) std::cout << "  " << key << " = " << value << "\n";
    }
    return kExitOk;
  }
  if (o.out.empty()) {
    std::cerr << "simulate: --out DIR is required\n";
    return kExitBadInput;
  }
  sim::Parameters overrides;
  for (const auto& s : o.sets) {
    const auto set = parseAssignment(s);
    if (!set) {
      std::cerr << "--set " << s << ": expected NAME=NUMBER\n";
      return kExitBadInput;
    }
    overrides[set->first] = set->second;
  }
  const auto simulation = sim::simulate(o.scenario, o.seed, overrides);
  if (!simulation) {
    std::cerr << "simulate: " << simulation.error().message << "\n";
    return kExitBadInput;
  }
  if (const auto error = sim::writeSimulation(*simulation, o.out)) {
    std::cerr << error->str() << "\n";
    return kExitBadInput;
  }
  const auto& final_position = simulation->truth.back().state.p_global_m;
  std::cout << "wrote " << o.scenario << " (seed " << o.seed << ") to " << o.out << ": " << simulation->truth.size()
            << " accelerometer samples, " << simulation->truth.back().time_s << " s; final position ["
            << final_position.x() << ", " << final_position.y() << ", " << final_position.z() << "] m\n";
  return kExitOk;
}

}  // namespace

std::function<int()> addSimulateCommand(CLI::App& app) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Write a simulated trial with its truth (MetaBase export)");
  std::string names;
  for (const std::string& name : sim::scenarioNames()) names += (names.empty() ? "" : ", ") + name;
  cmd->add_option("scenario", options->scenario, names);
  cmd->add_option("--seed", options->seed, "Random seed: the same seed gives the same bytes")->capture_default_str();
  cmd->add_option("--out", options->out, "Folder to write (created)");
  cmd->add_option("--set", options->sets, "Override a parameter, NAME=VALUE (see --list)");
  cmd->add_flag("--list", options->list, "List the scenarios' parameters and their defaults");
  return [options] { return runSimulate(*options); };
}

}  // namespace imutrace::cli
