#pragma once
/// \file simulation_files.hpp
/// A simulation on disk, as a lab would meet it: the MetaBase export, its trial file and the
/// truth beside them (truth.csv and truth.json, documented in the README).

#include <optional>
#include <string>

#include "imutrace/diagnostic.hpp"
#include "imutrace/sim/simulator.hpp"

namespace imutrace::sim {

/// Writes the simulation as a MetaBase export (one CSV per sensor, real names and headers, values
/// rounded as MetaBase writes them), trial.json, truth.csv (100 Hz on the trial's time base) and
/// truth.json (events, drawn errors, parameters) into `folder`, which is created.
[[nodiscard]] std::optional<Diagnostic> writeSimulation(const Simulation& simulation, const std::string& folder);

}  // namespace imutrace::sim
