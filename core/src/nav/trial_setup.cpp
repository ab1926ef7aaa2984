#include "imutrace/nav/trial_setup.hpp"

#include <algorithm>
#include <sstream>

#include "../statistics.hpp"
#include "imutrace/io/noise_file.hpp"
#include "imutrace/nav/device_models.hpp"
#include "imutrace/nav/process.hpp"

namespace imutrace::nav {

Expected<TrialSetup> trialSetup(const TrialFile& file, const std::function<bool()>& cancelled,
                                const std::vector<double>* reference_landmarks) {
  TrialSetup setup{.source = file.location.string(),
                   .path = file.path,
                   .landmark_distances_m = file.landmark_distances_m,
                   .phases_by_hand = file.phases};
  if (!landmarksFromReferenceRun(file)) return setup;
  if (reference_landmarks) {
    setup.landmark_distances_m = *reference_landmarks;
  } else {
    auto from_run = referenceRunLandmarks(file, cancelled);
    if (!from_run) return from_run.error();
    setup.landmark_distances_m = std::move(*from_run);
  }
  std::ostringstream origin;
  origin << setup.landmark_distances_m.size() << " landmarks from the reference run "
         << file.reference_run->trial.string() << " at " << file.reference_run->speed_mps << " m/s";
  setup.landmarks_origin = origin.str();
  return setup;
}

Expected<std::vector<double>> referenceRunLandmarks(const TrialFile& file, const std::function<bool()>& cancelled) {
  const ReferenceRun& run = *file.reference_run;
  const std::string where = run.trial.string();
  if (!file.path) return Diagnostic{file.location.string(), 0, "a reference run needs the trial's path"};
  auto reference_file = loadTrialFile(where);
  if (!reference_file) return reference_file.error();
  auto reference = importTrial(*reference_file);
  if (!reference) return reference.error();
  reference_file->path = file.path;  // the same rig
  reference_file->landmark_distances_m.clear();
  reference_file->reference_run.reset();
  // The run's own estimate, without landmarks (its rests, the path's wall or tolerance), with its
  // own settings: the magnets' places are the rig's, not a setting of the trial.
  auto settings = settingsForTrial(*reference_file);
  if (!settings) return settings.error();
  ProcessOptions options;
  options.cancelled = cancelled;
  const auto r = processTrial(*reference, *reference_file, *settings, options);
  if (!r && r.error().cancelled) return r.error();
  if (!r) return Diagnostic{where, 0, "the reference run cannot be processed: " + r.error().message};
  // t₀: when a motion at the run's speed from its start would have begun, from its distance one
  // alignment time into the motion (the ramp up to speed over by then).
  const Trajectory& e = *r->estimate;
  const Eigen::Vector3d& d = file.path->direction_global;
  const double t_start = e.time_s[r->motion_start_sample];
  const auto sampleAt = [&](double t) {
    const auto at = std::lower_bound(e.time_s.begin(), e.time_s.end(), t);
    return static_cast<std::size_t>(std::min(at - e.time_s.begin(), static_cast<std::ptrdiff_t>(e.size()) - 1));
  };
  const std::size_t k = sampleAt(t_start + settings->yaw_alignment_s);
  const double t0 = e.time_s[k] - d.dot(e.states[k].p_global_m) / run.speed_mps;
  // Only passes at the run's constant speed, not those of its ramps or its stop: within a
  // tenth of the speed the run's estimate keeps over its passes (its median), which its own
  // errors (a residual bias drifts it by some per cent) do not move as they move the speed itself.
  std::vector<double> speeds;
  for (const LandmarkFix& f : r->landmarks) {
    if (f.peak.time_s > t_start) speeds.push_back(d.dot(e.states[sampleAt(f.peak.time_s)].v_global_mps));
  }
  const double cruise = speeds.empty() ? run.speed_mps : detail::median(std::move(speeds));
  std::vector<double> distances;
  for (const LandmarkFix& f : r->landmarks) {
    const double speed = d.dot(e.states[sampleAt(f.peak.time_s)].v_global_mps);
    if (f.peak.time_s > t_start && std::abs(speed - cruise) < 0.1 * cruise)
      distances.push_back(run.start_m + run.speed_mps * (f.peak.time_s - t0));
  }
  if (distances.empty()) return Diagnostic{where, 0, "the reference run shows no magnet pass at its constant speed"};
  return distances;
}

Expected<FilterSettings> settingsForTrial(const TrialFile& file) {
  FilterSettings settings;
  if (const auto device = file.document.find("device"); device != file.document.end()) {
    const std::string where = file.location.string() + ": \"device\"";
    if (!device->is_string()) return Diagnostic{where, 0, "expected the device's name, e.g. \"mpu6050\""};
    if (auto error = applyDevice(settings, device->get<std::string>(), where)) return *error;
  }
  if (file.noise) {
    if (auto error = applyNoiseFile(settings, file.noise->string())) return *error;
  }
  if (file.document.contains("filter")) {
    if (auto error = applyJson(settings, file.document["filter"], file.location.string() + ": \"filter\""))
      return *error;
  }
  return settings;
}

}  // namespace imutrace::nav
