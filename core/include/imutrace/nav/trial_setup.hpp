#pragma once
/// \file trial_setup.hpp
/// What processTrial takes of a trial file, built once from it: the rig, the magnets' places (a
/// reference run's found by processing that run) and the phases set by hand. The estimator then
/// reads no file and no JSON; a program or a test can build a setup without a trial file.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "imutrace/diagnostic.hpp"
#include "imutrace/io/trial_file.hpp"
#include "imutrace/nav/filter_settings.hpp"
#include "imutrace/phases/phases.hpp"

namespace imutrace::nav {

struct TrialSetup {
  std::string source;  ///< named in the estimator's messages: the trial file
  std::optional<PathSpec> path;
  std::vector<double> landmark_distances_m;  ///< the magnets, along the path
  /// How the landmarks were found when the trial file does not list them ("5 landmarks from the
  /// reference run … at 0.5 m/s"), else empty: processTrial notes it.
  std::string landmarks_origin;
  std::vector<Phase> phases_by_hand;  ///< they win over detection
};

/// A trial file's setup. A reference run (TrialFile::reference_run) in place of listed landmarks
/// is processed now, unless `reference_landmarks` gives what it gave before (the workbench keeps
/// them across its runs); fails with its reason, marked cancelled when `cancelled` says so.
[[nodiscard]] Expected<TrialSetup> trialSetup(const TrialFile& file, const std::function<bool()>& cancelled = {},
                                              const std::vector<double>* reference_landmarks = nullptr);

/// Defaults, then the trial's device, its noise file, then its "filter" object.
[[nodiscard]] Expected<FilterSettings> settingsForTrial(const TrialFile& file);

/// Whether the trial's landmarks come from its reference run (it names one and lists none).
[[nodiscard]] inline bool landmarksFromReferenceRun(const TrialFile& file) {
  return file.reference_run && file.landmark_distances_m.empty();
}

/// The landmarks a trial's reference run gives: its magnet passes while it moves at its speed
/// (within a tenth), placed at start + speed · (t − t₀), with t₀ from its own estimate (without
/// landmarks) one alignment time into its motion. The run is processed with its own trial file's
/// settings, so its landmarks do not move with the trial's. Fails, marked cancelled, when
/// `cancelled` says so.
[[nodiscard]] Expected<std::vector<double>> referenceRunLandmarks(const TrialFile& file,
                                                                  const std::function<bool()>& cancelled = {});

}  // namespace imutrace::nav
