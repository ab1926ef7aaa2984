#pragma once
// A simulation as a user meets it: written as a MetaBase export, then imported from its trial
// file (so the rounding, the stamps and the clock model are all in the way).

#include <filesystem>
#include <string>

#include "imutrace/sim/simulator.hpp"
#include "imutrace/trial_file.hpp"

namespace imutrace::test {

/// Writes `simulation` into a fresh temporary folder named `name`, imports it, removes the folder.
inline Expected<Trial> throughExport(const sim::Simulation& simulation, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  if (auto error = sim::writeSimulation(simulation, dir.string())) return *error;
  auto file = loadTrialFile((dir / "trial.json").string());
  auto trial = file ? importTrial(*file) : Expected<Trial>(file.error());
  std::filesystem::remove_all(dir);
  return trial;
}

}  // namespace imutrace::test
