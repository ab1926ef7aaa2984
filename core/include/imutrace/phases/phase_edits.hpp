#pragma once
/// \file phase_edits.hpp
/// Edits of a trial's phases by hand (the workbench's phase editor). Each takes the phases as
/// they are and returns the new list, every phase marked manual and measured again, in time
/// order and without overlap, or the reason the edit cannot be made. No phase becomes shorter
/// than kShortestPhase_s.

#include <cstddef>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/phases/phases.hpp"
#include "imutrace/trial.hpp"

namespace imutrace {

inline constexpr double kShortestPhase_s = 0.02;

/// Moves every phase edge at `from_s` (a boundary shared by two phases, or a lone start or end)
/// to `to_s`, clamped so that neither side becomes shorter than kShortestPhase_s and the trial's
/// time span is kept.
[[nodiscard]] Expected<std::vector<Phase>> moveBoundary(const Trial& trial, std::vector<Phase> phases, double from_s,
                                                        double to_s);

/// Splits the phase that holds `at_s` into two of its kind. A trial without phases (none
/// detected) is split as one dynamic phase over its time span: the start of setting them by hand.
[[nodiscard]] Expected<std::vector<Phase>> splitPhase(const Trial& trial, std::vector<Phase> phases, double at_s);

/// Removes phase `index`; the phase before it (or else the one after) grows over its time when
/// they touch.
[[nodiscard]] Expected<std::vector<Phase>> removePhase(const Trial& trial, std::vector<Phase> phases,
                                                       std::size_t index);

[[nodiscard]] Expected<std::vector<Phase>> setPhaseKind(const Trial& trial, std::vector<Phase> phases,
                                                        std::size_t index, PhaseKind kind);

/// The trial's time span [first sample, last sample] over its streams.
[[nodiscard]] std::pair<double, double> trialTimeSpan(const Trial& trial);

}  // namespace imutrace
