// The trajectory engine end to end on simulated trials recorded as a lab would (calibrated
// device, MetaBase export): accuracy against the truth, the smoother against the filter, the
// association of magnet passes, and the errors a user meets.
#include <QTest>
#include <algorithm>
#include <functional>

#include "imutrace/conventions.hpp"
#include "imutrace/io/calibration_file.hpp"
#include "imutrace/io/trial_file.hpp"
#include "imutrace/nav/device_fusion.hpp"
#include "imutrace/nav/process.hpp"
#include "imutrace/phases/phase_edits.hpp"
#include "simulated_trial.hpp"
#include "test_support.hpp"

using namespace imutrace;

namespace {

struct Processed {
  test::SimulatedRun run;
  nav::ProcessResult result;
};

Processed processed(const std::string& scenario, unsigned seed, const sim::Parameters& overrides = {},
                    const std::vector<std::pair<std::string, double>>& settings = {}) {
  auto run = test::calibratedRun(scenario, seed, overrides, "imutrace-test-filter");
  if (!run) qFatal("%s", run.error().str().c_str());
  auto s = nav::settingsForTrial(run->file);
  for (const auto& [name, value] : settings) {
    if (auto error = nav::setSetting(*s, name, value)) qFatal("%s", error->message.c_str());
  }
  auto r = nav::processTrial(run->trial, run->file, *s);
  if (!r) qFatal("%s", r.error().str().c_str());
  return {std::move(*run), std::move(*r)};
}

double eventTime(const sim::Simulation& s, const char* name) {
  for (const auto& e : s.events) {
    if (e.name == name) return e.time_s;
  }
  qFatal("no event %s", name);
}

/// The truth's sample nearest to trial time t.
const sim::MotionState& truthAt(const sim::Simulation& s, double t) {
  const auto it = std::min_element(s.truth.begin(), s.truth.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.time_s - t) < std::abs(b.time_s - t);
  });
  return it->state;
}

/// `run` processed once, then again with its accelerometer edited by `corrupt` (given the first
/// result's motion start) and the first result's phases kept, as a user would set them:
/// detection may see no rest in corrupt readings.
Expected<nav::ProcessResult> processedCorrupted(test::SimulatedRun& run,
                                                const std::function<void(SensorStream&, std::size_t)>& corrupt) {
  const nav::ProcessResult good = *nav::processTrial(run.trial, run.file, *nav::settingsForTrial(run.file));
  SensorStream& accel = *std::find_if(run.trial.streams.begin(), run.trial.streams.end(),
                                      [](const SensorStream& s) { return s.kind == SensorKind::Accelerometer; });
  corrupt(accel, good.motion_start_sample);
  run.file.phases = good.phases;
  return nav::processTrial(run.trial, run.file, *nav::settingsForTrial(run.file));
}

/// The share of the motion's samples (from its start to the event `to`) whose position is within
/// 3σ on every axis, over the seeds of a scenario simulated with an uncalibrated device.
const Phase& phaseNamed(const std::vector<Phase>& phases, PhaseKind kind) {
  const auto it = std::find_if(phases.begin(), phases.end(), [&](const Phase& p) { return p.kind == kind; });
  if (it == phases.end()) qFatal("no such phase");
  return *it;
}

/// The share of motion samples (from the motion's start to the event `to`) whose position is
/// within 3σ on every axis, over `seeds`, with `device` uncalibrated unless said otherwise.
double shareWithin3Sigma(const std::string& scenario, const std::vector<unsigned>& seeds,
                         const sim::Parameters& overrides, const char* to,
                         test::Device device = test::Device::Uncalibrated) {
  std::size_t samples = 0, within = 0;
  for (const unsigned seed : seeds) {
    auto run = test::simulatedRun(scenario, seed, overrides, "imutrace-test-filter-coverage", device);
    if (!run) qFatal("%s", run.error().str().c_str());
    const auto r = nav::processTrial(run->trial, run->file, *nav::settingsForTrial(run->file));
    if (!r) qFatal("%s", r.error().str().c_str());
    const double from = eventTime(run->truth, "motion_start"), until = eventTime(run->truth, to);
    const nav::Trajectory& e = *r->estimate;
    for (std::size_t k = 0; k < e.size(); ++k) {
      if (e.time_s[k] < from || e.time_s[k] > until) continue;
      const Eigen::Vector3d error = e.states[k].p_global_m - truthAt(run->truth, e.time_s[k]).p_global_m;
      ++samples;
      within += (error.cwiseAbs().array() <= 3 * e.sigma_position_m[k].array()).all() ? 1 : 0;
    }
  }
  const double share = static_cast<double>(within) / static_cast<double>(samples);
  qInfo("%s, %s device: position within 3σ on every axis at %.2f %% of %zu motion samples", scenario.c_str(),
        test::deviceName(device), 100 * share, samples);
  return share;
}

}  // namespace

class TestFilter : public QObject {
  Q_OBJECT
 private slots:
  void aCancelledRunSaysSoAsItsOwnResult() {
    auto run = test::calibratedRun("rail-straight", 4, {{"round_trip", 0}}, "imutrace-test-filter-cancel");
    QVERIFY(run.ok());
    const nav::FilterSettings settings = *nav::settingsForTrial(run->file);
    nav::ProcessOptions options;
    options.cancelled = [] { return true; };
    const auto stopped = nav::processTrial(run->trial, run->file, settings, options);
    QVERIFY(!stopped.ok() && stopped.error().cancelled);
    // A failure of the input is not a cancellation: phases set by hand without a rest to start from.
    TrialFile no_rest = run->file;
    no_rest.phases = {Phase{PhaseKind::Dynamic, 0.0, run->trial.specificForce()->duration_s(), true}};
    const auto refused = nav::processTrial(run->trial, no_rest, settings);
    QVERIFY(!refused.ok() && !refused.error().cancelled);
    qInfo("%s", refused.error().message.c_str());
  }

  void aHeadingNotKnownAtAllIsNoDivergence() {
    // The divergence check bounds the tilt's σ, not the heading's: without a heading aid that
    // may be anything, and its error turns the trajectory rather than putting gravity into it.
    const Processed p = processed("rail-spin", 3, {}, {{"initial_yaw_sigma_rad", 3.0}});
    QVERIFY(p.result.final_position_m.has_value());
  }

  void railTrialEndsWhereTheTruthDoes() {
    // Thesis Exp. 1, A to B, 8 magnets: Table 7.2 has 2–86 mm with its filter.
    const Processed p = processed("rail-straight", 2, {{"round_trip", 0}});
    const Eigen::Vector3d error = p.result.final_position_m->value - *p.run.file.reference_final_position_m;
    const Eigen::Vector3d sigma = p.result.final_position_m->sigma;
    qInfo("final error [%.4f %.4f %.4f] m, σ [%.4f %.4f %.4f] m", error.x(), error.y(), error.z(), sigma.x(), sigma.y(),
          sigma.z());
    QVERIFY(error.cwiseAbs().maxCoeff() < 0.005);
    QVERIFY((error.cwiseAbs().array() < 4 * sigma.array()).all());
    QVERIFY(sigma.maxCoeff() < 0.02);
    std::size_t used = 0;
    for (const auto& f : p.result.landmarks) used += f.used ? 1 : 0;
    QCOMPARE(used, std::size_t{8});
    // The base algorithm, for comparison, is decimetres off.
    const Eigen::Vector3d base = p.result.baseline.states[p.result.final_sample].p_global_m;
    QVERIFY((base - *p.run.file.reference_final_position_m).norm() > 0.05);
  }

  void alongThePathWithinMillimetresWhereMagnetsAre() {
    const Processed p = processed("rail-straight", 3, {{"round_trip", 0}});
    const Eigen::Vector3d& d = p.run.file.path->direction_global;
    double first = INFINITY, last = -INFINITY, worst = 0;
    for (const auto& f : p.result.landmarks) {
      if (f.used) first = std::min(first, f.peak.time_s), last = std::max(last, f.peak.time_s);
    }
    for (std::size_t k = 0; k < p.result.estimate->size(); ++k) {
      const double t = p.result.estimate->time_s[k];
      if (t < first || t > last) continue;
      worst = std::max(worst,
                       std::abs(d.dot(p.result.estimate->states[k].p_global_m - truthAt(p.run.truth, t).p_global_m)));
    }
    qInfo("along the path between the first and last magnet: worst %.4f m", worst);
    QVERIFY(worst < 0.005);
  }

  void roundTripWithAStopNearAMagnet() {
    // A-B-A with a 2 s dwell at B: the stop looks like a cruise to the IMU, the magnetometer tells
    // them apart; the way back is placed by the passes again.
    const Processed p = processed("rail-roll", 1);
    bool stop_found = false;
    for (const auto& note : p.result.notes)
      stop_found |= note.find("the magnetometer confirms it") != std::string::npos;
    QVERIFY(stop_found);
    std::size_t used = 0, back = 0;
    for (const auto& f : p.result.landmarks) {
      used += f.used ? 1 : 0;
      back += f.used && f.peak.time_s > eventTime(p.run.truth, "departure_b") ? 1 : 0;
    }
    QVERIFY(back >= 3);
    const Eigen::Vector3d error = p.result.final_position_m->value - *p.run.file.reference_final_position_m;
    qInfo("%zu passes used, %zu on the way back; final error [%.4f %.4f %.4f] m", used, back, error.x(), error.y(),
          error.z());
    QVERIFY(error.cwiseAbs().maxCoeff() < 0.01);
  }

  void aStopBesideAMagnetIsNoPass() {
    // Stopped at B, 5 cm past the last magnet, an uncalibrated IMU's magnets' field stands on a
    // plateau that its drifting attitude breaks into maxima: eleven in the 2 s dwell, one of which
    // was fixed to the magnet, and the way back ended 0.15 m off.
    auto run =
        test::simulatedRun("rail-straight", 30, {}, "imutrace-test-filter-stop-beside", test::Device::Uncalibrated);
    QVERIFY2(run, run ? "" : run.error().str().c_str());
    const auto r = nav::processTrial(run->trial, run->file, *nav::settingsForTrial(run->file));
    QVERIFY2(r, r ? "" : r.error().message.c_str());
    const double stopped = eventTime(run->truth, "arrival_b") + 0.2, moving = eventTime(run->truth, "departure_b");
    int at_the_stop = 0;
    for (const auto& f : r->landmarks) {
      if (f.peak.time_s < stopped || f.peak.time_s > moving) continue;
      ++at_the_stop;
      QVERIFY(!f.used);
      QVERIFY2(f.reason.find("stands still") != std::string::npos, f.reason.c_str());
    }
    QVERIFY(r->final_position_m && run->file.reference_final_position_m);
    const Eigen::Vector3d error = r->final_position_m->value - *run->file.reference_final_position_m;
    qInfo("%d maxima while stopped beside the magnet, none used; final error [%.4f %.4f %.4f] m", at_the_stop,
          error.x(), error.y(), error.z());
    QVERIFY(at_the_stop >= 3);
    QVERIFY(error.cwiseAbs().maxCoeff() < 0.01);
  }

  void pipeExitWithinCentimetres() {
    const Processed p = processed("pipe", 3, {{"magnet_count", 19}});
    QVERIFY(p.result.exit_position_m.has_value());
    const Eigen::Vector3d truth = truthAt(p.run.truth, eventTime(p.run.truth, "pipe_exit")).p_global_m;
    const Eigen::Vector3d error = p.result.exit_position_m->value - truth;
    qInfo("exit error [%.4f %.4f %.4f] m, σ [%.4f %.4f %.4f] m", error.x(), error.y(), error.z(),
          p.result.exit_position_m->sigma.x(), p.result.exit_position_m->sigma.y(),
          p.result.exit_position_m->sigma.z());
    QVERIFY(error.cwiseAbs().maxCoeff() < 0.03);
    // Inside the pipe all the way: within its radius of the axis up to the exit.
    const Eigen::Vector3d& d = p.run.file.path->direction_global;
    for (std::size_t k = p.result.motion_start_sample; k < *p.result.exit_sample; ++k) {
      const Eigen::Vector3d& x = p.result.estimate->states[k].p_global_m;
      QVERIFY((x - d * d.dot(x)).norm() < 0.5 * p.run.file.path->inner_diameter_m + 0.003);
    }
  }

  void anUncalibratedPipeTrialIsCoveredOverItsWholeMotion() {
    // A device as it comes (no calibration) in the pipe: its σ are wide, and they must hold at
    // every sample of the motion, not only at the end. Linearised at each sample of its prior
    // rest, the filter learnt the heading and the bias across gravity there, and 22 % of these
    // samples were outside 3σ on some axis (FilterProblem::initial_rest).
    const double share = shareWithin3Sigma("pipe", {1, 2, 3, 4}, {{"magnet_count", 19}}, "rest");
    QVERIFY(share > 0.99);
  }

  void aGyroscopeCalibratedForItsBiasAloneIsCoveredInThePipe() {
    // A calibration whose poses' turns do not determine the gyroscope's matrix measures its bias
    // alone; the filter gives its scale and misalignment the device's σ (0.5 %), not a
    // calibration's (0.1 %: 4 wrong magnet fixes in 30 seeds, attitude within 3σ on 75-83 %). In
    // the pipe at 3 m/s the 25 Hz magnetometer samples every 12 cm: a pass's peak, timed as if a
    // parabola resolved it (a twentieth of a sample), then pulled that wider attitude along with
    // it (2 of 5 fixes wrong in each seed, along the pipe within 3σ on 32 %). Timed to what the
    // samples resolve (passTimingSigma_s), the passes are held.
    const double share =
        shareWithin3Sigma("pipe", {1, 2, 3, 4}, {{"magnet_count", 19}}, "rest", test::Device::GyroscopeBiasOnly);
    QVERIFY(share > 0.99);
  }

  void aGyroscopeCalibratedForItsBiasAloneSaysSoAndKeepsTheDevicesSigma() {
    const auto processed = [](test::Device device) {
      auto run = test::simulatedRun("rail-straight", 2, {{"round_trip", 0}}, "imutrace-test-filter-bias-only", device);
      if (!run) qFatal("%s", run.error().str().c_str());
      auto r = nav::processTrial(run->trial, run->file, *nav::settingsForTrial(run->file));
      if (!r) qFatal("%s", r.error().str().c_str());
      return std::move(*r);
    };
    const nav::ProcessResult calibrated = processed(test::Device::Calibrated);
    const nav::ProcessResult bias_only = processed(test::Device::GyroscopeBiasOnly);
    const auto says = [](const nav::ProcessResult& r, const std::string& what) {
      return std::any_of(r.notes.begin(), r.notes.end(),
                         [&](const std::string& n) { return n.find(what) != std::string::npos; });
    };
    QVERIFY(!says(calibrated, "no calibration measured"));
    QVERIFY(says(bias_only,
                 "no calibration measured the gyroscope's scale and misalignment (σ 0.5 %); the "
                 "gyroscope's calibration measured its bias only"));
    // The rail tells the scale about its vertical axis little: what is left of the prior shows.
    qInfo("gyroscope scale σ at the end: %.5f calibrated, %.5f its bias alone", calibrated.gyro_scale->sigma.z(),
          bias_only.gyro_scale->sigma.z());
    QVERIFY(bias_only.gyro_scale->sigma.minCoeff() > 2 * calibrated.gyro_scale->sigma.maxCoeff());
  }

  void aFreeFallStartSetByHandMovesTheExit() {
    // It snapped back to the half-g crossing up to 0.4 s away, whatever the user set.
    auto run = test::calibratedRun("pipe", 3, {}, "imutrace-test-filter-exit-by-hand");
    QVERIFY(run.ok());
    const auto settings = nav::settingsForTrial(run->file);
    const auto detected = nav::processTrial(run->trial, run->file, *settings);
    QVERIFY(detected.ok() && detected->exit_time_s);
    const double crossing_s = *detected->exit_time_s;
    const auto phases = detectPhases(run->trial);
    QVERIFY(phases.ok());
    const auto by_hand = [&](double start_s) {
      TrialFile file = run->file;
      auto moved = moveBoundary(run->trial, *phases, phaseNamed(*phases, PhaseKind::FreeFall).start_s, start_s);
      if (!moved) qFatal("%s", moved.error().message.c_str());
      file.phases = *moved;
      auto r = nav::processTrial(run->trial, file, *settings);
      if (!r || !r->exit_time_s) qFatal("no exit");
      return *r;
    };
    const auto says = [](const nav::ProcessResult& r) {
      return std::any_of(r.notes.begin(), r.notes.end(), [](const std::string& n) {
        return n.find("the free fall's start set by hand") != std::string::npos;
      });
    };
    const nav::ProcessResult later = by_hand(crossing_s + 0.05);
    IMUTRACE_COMPARE_NEAR(*later.exit_time_s, crossing_s + 0.05, 0, 1e-9);  // no crossing there: as set
    QVERIFY(says(later));
    const nav::ProcessResult near = by_hand(crossing_s + 0.01);
    IMUTRACE_COMPARE_NEAR(*near.exit_time_s, crossing_s, 0, 1e-9);  // the crossing next to it
    QVERIFY(!says(near));
    // Another boundary moved marks every phase manual: the exit stays the crossing, unannounced.
    TrialFile other = run->file;
    const Phase& prior = phaseNamed(*phases, PhaseKind::PriorStatic);
    auto moved = moveBoundary(run->trial, *phases, prior.end_s, prior.end_s - 0.2);
    QVERIFY(moved.ok() && phaseNamed(*moved, PhaseKind::FreeFall).manual);
    other.phases = *moved;
    const auto untouched = nav::processTrial(run->trial, other, *settings);
    QVERIFY(untouched.ok() && untouched->exit_time_s);
    IMUTRACE_COMPARE_NEAR(*untouched->exit_time_s, crossing_s, 1e-6, 0);  // half of a gravity from a shorter rest
    QVERIFY(!says(*untouched));
  }

  void anUncalibratedSpinningRailIsCoveredOverItsWholeMotion() {
    // The IMU spins at 2 rad/s on a rolling rail: its uncalibrated accelerometer's bias (0.3 m/s²)
    // turns with it and the forward run ends metres off. Its first run, linearised at no sensor
    // errors, had the height within 3σ on 79 % of the motion (30 seeds, 18 σ at worst); later
    // runs linearised where the smoothed estimate put the sensor errors hold it (seeds 1, 2 and
    // 4: 89 % within 3σ on every axis before). Seed 3's first run broke at the stop at B (28 σ)
    // and was refused; run again as a seed for the next linearisation, it is answered.
    const double share = shareWithin3Sigma("rail-spin", {1, 2, 3, 4}, {}, "motion_end");
    QVERIFY(share > 0.99);
  }

  void aHandHeldTurnIsCoveredFromItsFirstSample() {
    // Turned twice by hand about the vertical, without a path, its rests held (the hand-turns
    // scenario): at its first sample the hand's tremor moves the IMU at mm/s and tilts it from
    // where the rest's plain mean reading levels it (2 mrad). With the first sample taken as
    // still, 78 % of these samples were within 3σ on every axis; levelled on the plain mean as
    // well, 32 % (on a perfect device the estimate left the prior rest at 4 cm/s and ended
    // 0.93 m off at a σ of 0.59 m). (Levelled on the plain mean alone: 100 % here, 20.5 σ on
    // sunsided's turns about x, test_real_rotations.)
    const double share = shareWithin3Sigma("hand-turns", {1, 2}, {{"turn_axis_x", 0}, {"turn_axis_z", 1}}, "motion_end",
                                           test::Device::Calibrated);
    QVERIFY(share > 0.99);
  }

  void aHandHeldRestThatSwaysIsLevelledAtItsFirstSample() {
    // The hand sways slowly (20 mrad at 0.5 Hz): the first sample is tilted by up to 20 mrad from
    // where the rest's plain mean reading levels it. Levelled on the readings turned into the
    // first sample's frame, every sample of these runs is within 3σ; levelled on the plain mean,
    // x was within 3σ on none of the motion, over 10 seeds (y on 31 %, z on none), and one of
    // these two refused.
    const double share = shareWithin3Sigma(
        "hand-turns", {1, 2}, {{"turn_axis_x", 0}, {"turn_axis_z", 1}, {"tremor_hz", 0.5}, {"tremor_rad", 0.02}},
        "motion_end", test::Device::Calibrated);
    QVERIFY(share > 0.99);
  }

  void aSeedRunIsNeverTheResult() {
    // Seed 3's first run breaks at the stop at B; without the smoother there is no later run to
    // linearise at the seed, so the trial is refused rather than given the seed's estimate.
    auto run = test::simulatedRun("rail-spin", 3, {}, "imutrace-test-filter-uncalibrated", test::Device::Uncalibrated);
    QVERIFY(run.ok());
    auto settings = nav::settingsForTrial(run->file);
    QVERIFY(!nav::setSetting(*settings, "smoother", 0));
    const auto filtered = nav::processTrial(run->trial, run->file, *settings);
    QVERIFY(!filtered);
    QVERIFY2(filtered.error().message.find("from the filter's prediction") != std::string::npos,
             filtered.error().message.c_str());
    QVERIFY(nav::processTrial(run->trial, run->file, *nav::settingsForTrial(run->file)).ok());  // smoothed: answered
  }

  void aReferenceRunAtConstantSpeedGivesTheLandmarks() {
    // Thesis ch. 7: the magnets' positions from a run at a known constant speed (the same device,
    // calibrated), instead of measured distances.
    const auto dir = std::filesystem::temp_directory_path() / "imutrace-test-filter-reference";
    std::filesystem::remove_all(dir);
    const auto calibration = test::deviceCalibration(5, "imutrace-test-filter-reference");
    const auto run = sim::simulate("rail-straight", 51, {{"round_trip", 0}, {"sensor_seed", 5}});
    QVERIFY(calibration && run && !sim::writeSimulation(*run, dir.string()));
    QVERIFY(!saveCalibration(*calibration, (dir / "calibration.json").string()));
    auto reference = loadTrialFile((dir / "trial.json").string());
    reference->calibration = dir / "calibration.json";
    QVERIFY(!saveTrialFile(*reference, reference->location));

    auto p = test::calibratedRun("rail-straight", 5, {{"round_trip", 0}}, "imutrace-test-filter-with-reference");
    QVERIFY(p.ok());
    p->file.landmark_distances_m.clear();
    p->file.reference_run = ReferenceRun{reference->location, run->parameters.at("speed_mps"), 0.0};
    const auto landmarks = nav::referenceRunLandmarks(p->file);
    QVERIFY2(landmarks.ok(), landmarks.ok() ? "" : landmarks.error().str().c_str());
    QCOMPARE(landmarks->size(), run->magnet_distances_m.size());
    double worst = 0;
    for (std::size_t i = 0; i < landmarks->size(); ++i)
      worst = std::max(worst, std::abs((*landmarks)[i] - run->magnet_distances_m[i]));
    qInfo("landmarks from the reference run: worst %.4f m from the magnets' positions", worst);
    // The method's own limit: t₀ rests on one second of inertial integration (the accelerometer's
    // velocity random walk is 1.8 mm/s after a second).
    QVERIFY(worst < 0.008);
    const auto r = nav::processTrial(p->trial, p->file, *nav::settingsForTrial(p->file));
    QVERIFY(r.ok());
    const Eigen::Vector3d error = r->final_position_m->value - *p->file.reference_final_position_m;
    QVERIFY(error.cwiseAbs().maxCoeff() < 0.01);
    // Landmarks found before (the workbench keeps them across its runs) give the same result.
    const auto kept = nav::trialSetup(p->file, {}, &*landmarks);
    QVERIFY(kept.ok());
    QCOMPARE(kept->landmark_distances_m, *landmarks);
    const auto again = nav::processTrial(p->trial, *kept, *nav::settingsForTrial(p->file));
    QVERIFY(again.ok());
    QCOMPARE(again->final_position_m->value, r->final_position_m->value);
    QVERIFY(std::count_if(again->notes.begin(), again->notes.end(), [](const std::string& n) {
              return n.find("landmarks from the reference run") != n.npos;
            }) == 1);
  }

  void aFusionRecordingGivesTheBoardsSolutionBesideTheEstimate() {
    // The board's fusion streams only (no raw sensors): processed from its corrected streams,
    // with its own solution beside, compared at every sample.
    const auto simulation = sim::simulate("rail-straight", 12, {{"fusion", 1}, {"round_trip", 0}});
    QVERIFY(simulation.ok());
    const auto trial = test::throughExport(*simulation, "imutrace-test-filter-fusion");
    QVERIFY2(trial.ok(), trial.ok() ? "" : trial.error().str().c_str());
    QVERIFY(trial->usesCorrectedStreams());
    TrialFile file = trialFileOf(*trial);
    file.path = PathSpec{};
    file.path->length_m = 1.25;
    const auto r = nav::processTrial(*trial, file, nav::FilterSettings{});
    QVERIFY2(r.ok(), r.ok() ? "" : r.error().str().c_str());
    QVERIFY(r->device_fusion.has_value());
    const nav::DeviceFusion& fusion = *r->device_fusion;
    QCOMPARE(fusion.trajectory.size(), r->estimate->size());
    QVERIFY(std::any_of(r->notes.begin(), r->notes.end(),
                        [](const std::string& n) { return n.find("corrected") != std::string::npos; }));
    // Aligned where the motion starts: no tilt or heading between them there. The emulated board
    // takes the specific force for gravity while it is near g, so the rail's ramps (0.04 g) tilt
    // it by a degree, as a complementary filter does: within 2° of the estimate.
    const std::size_t start = r->motion_start_sample;
    IMUTRACE_COMPARE_NEAR(fusion.tilt_difference_rad[start], 0.0, 1e-9, 0);
    const double worst_tilt = *std::max_element(fusion.tilt_difference_rad.begin() + static_cast<std::ptrdiff_t>(start),
                                                fusion.tilt_difference_rad.end());
    QVERIFY2(worst_tilt > 0.2 * kPi / 180 && worst_tilt < 2.0 * kPi / 180, std::to_string(worst_tilt).c_str());
    // Its trajectory drifts (a tenth of a degree of tilt is 17 mm/s² of false acceleration): the
    // filter's end is the one within a few centimetres.
    const Eigen::Vector3d truth = simulation->truth.back().state.p_global_m;
    QVERIFY((fusion.trajectory.states[r->final_sample].p_global_m - truth).norm() > 0.1);
    QVERIFY((r->final_position_m->value - truth).norm() < 0.05);
  }

  void theDeviceFusionOfATrueAttitudeAndAccelerationIsTheTruth() {
    // Closed case: a board whose quaternion and linear acceleration are the truth's (its frame
    // turned by 40° about Z) integrates to the true trajectory, with no tilt or heading between.
    const auto simulation = sim::simulate("rail-roll", 3, {{"perfect", 1}, {"round_trip", 0}});
    QVERIFY(simulation.ok());
    const Quaternion q_board_global(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
    Trial trial;
    SensorStream q, a;
    q.kind = SensorKind::OrientationQuaternion, q.name = "quaternion", q.channel_names = {"w", "x", "y", "z"};
    a.kind = SensorKind::LinearAcceleration, a.name = "linear-acceleration", a.channel_names = {"x", "y", "z"};
    nav::Trajectory truth;
    for (const auto& t : simulation->truth) {
      const Eigen::Vector4d wxyz = toWxyz(q_board_global * t.state.q_global_imu);
      q.time_s.push_back(t.time_s), a.time_s.push_back(t.time_s);
      q.values.insert(q.values.end(), {wxyz[0], wxyz[1], wxyz[2], wxyz[3]});
      const Eigen::Vector3d a_imu = t.state.q_global_imu.conjugate() * t.state.a_global_mps2;
      a.values.insert(a.values.end(), {a_imu.x(), a_imu.y(), a_imu.z()});
      truth.time_s.push_back(t.time_s);
      truth.states.push_back({t.state.q_global_imu, t.state.p_global_m, t.state.v_global_mps});
    }
    q.raw_epoch_s = q.time_s, a.raw_epoch_s = a.time_s;
    trial.streams = {q, a};
    const auto start = static_cast<std::size_t>(
        std::lower_bound(truth.time_s.begin(), truth.time_s.end(), eventTime(*simulation, "motion_start")) -
        truth.time_s.begin());
    const auto fusion = nav::deviceFusion(trial, truth, start);
    QVERIFY(fusion.has_value());
    double worst_position = 0, worst_tilt = 0, worst_heading = 0;
    for (std::size_t k = 0; k < truth.size(); ++k) {
      worst_position =
          std::max(worst_position, (fusion->trajectory.states[k].p_global_m - truth.states[k].p_global_m).norm());
      worst_tilt = std::max(worst_tilt, fusion->tilt_difference_rad[k]);
      worst_heading = std::max(worst_heading, std::abs(fusion->heading_difference_rad[k]));
    }
    QVERIFY2(worst_position < 0.002, std::to_string(worst_position).c_str());  // the trapezoid at 100 Hz
    QVERIFY(worst_tilt < 1e-6 && worst_heading < 1e-6);
  }

  void smootherIsNeverLessCertainThanTheFilter() {
    const Processed smoothed = processed("rail-straight", 4, {{"round_trip", 0}});
    const Processed filtered = processed("rail-straight", 4, {{"round_trip", 0}}, {{"smoother", 0}});
    for (const auto member : {&nav::Trajectory::sigma_position_m, &nav::Trajectory::sigma_velocity_mps}) {
      const auto& a = *smoothed.result.estimate.*member;
      const auto& b = *filtered.result.estimate.*member;
      QCOMPARE(a.size(), b.size());
      for (std::size_t k = 0; k < a.size(); ++k) QVERIFY((a[k].array() <= b[k].array() * (1 + 1e-3) + 1e-6).all());
      // At the last sample both have seen everything.
      QVERIFY((a.back() - b.back()).cwiseAbs().maxCoeff() < 1e-4);
    }
    // The velocity's σ is honest: the smoothed error against the truth is within 3σ at nearly
    // every sample, and the σ is small at rest (zero velocity) and larger in motion.
    const nav::Trajectory& e = *smoothed.result.estimate;
    std::size_t within = 0;
    for (std::size_t k = 0; k < e.size(); ++k) {
      const Eigen::Vector3d error = e.states[k].v_global_mps - truthAt(smoothed.run.truth, e.time_s[k]).v_global_mps;
      within += (error.cwiseAbs().array() <= 3 * e.sigma_velocity_mps[k].array()).all() ? 1 : 0;
    }
    const double share = static_cast<double>(within) / static_cast<double>(e.size());
    const double rest_sigma = e.sigma_velocity_mps.front().maxCoeff();
    const double moving_sigma = e.sigma_velocity_mps[smoothed.result.motion_start_sample + 200].maxCoeff();
    qInfo("velocity within 3σ at %.1f %% of samples; σ %.5f m/s at rest, %.5f m/s in motion", 100 * share, rest_sigma,
          moving_sigma);
    // 99.7 % for a Gaussian; 99 % leaves room for 4400 correlated samples of one trial.
    QVERIFY(share > 0.99);
    QVERIFY(moving_sigma > rest_sigma);
  }

  void trialsThatCannotBeProcessedSayWhy() {
    // Motionless: no dynamic phase.
    auto run = test::calibratedRun("static", 1, {{"duration_s", 30}}, "imutrace-test-filter-static");
    QVERIFY(run.ok());
    auto r = nav::processTrial(run->trial, run->file, nav::FilterSettings{});
    QVERIFY(!r.ok());
    QVERIFY2(r.error().message.find("no motion") != std::string::npos, r.error().message.c_str());
    // Phases given by hand without a prior static phase.
    TrialFile file = run->file;
    file.phases = {{PhaseKind::Dynamic, 0.0, 30.0, true}};
    r = nav::processTrial(run->trial, file, nav::FilterSettings{});
    QVERIFY(!r.ok());
    QVERIFY2(r.error().message.find("no prior static phase") != std::string::npos, r.error().message.c_str());
  }

  void aDivergedRunFailsNamingItsTimeAndCause() {
    // One accelerometer sample of 1e300 m/s² in the motion (a corrupt row): the covariance
    // overflows; the run fails there rather than give an estimate of NaN.
    auto run = test::calibratedRun("rail-straight", 2, {{"round_trip", 0}}, "imutrace-test-filter-diverges");
    QVERIFY(run.ok());
    double corrupt_s = 0;
    const auto r = processedCorrupted(*run, [&](SensorStream& accel, std::size_t motion_start) {
      const std::size_t k = motion_start + 150;
      accel.values[3 * k] = 1e300;
      corrupt_s = accel.time_s[k];
    });
    QVERIFY(!r.ok());
    const std::string& message = r.error().message;
    qInfo("%s", message.c_str());
    QVERIFY2(message.find("the filter diverged at ") != std::string::npos, message.c_str());
    QVERIFY2(message.find("not finite") != std::string::npos, message.c_str());
    // At the first stretch after the corrupt sample (stretches are at most 0.1 s).
    const double at = std::stod(message.substr(message.find("diverged at ") + 12));
    QVERIFY(at > corrupt_s && at <= corrupt_s + 0.11);
  }

  void aRestFarFromThePredictionFailsTheRun() {
    // The accelerometer reads 5 m/s² too much along x, the rail, for 2 s of the motion (a corrupt
    // stretch of rows; no magnets to tell it before): at the rest at the end the filter's
    // velocity is 10 m/s off at a σ of 0.4 m/s, and the run fails there rather than bend the
    // trajectory onto it. (A glitch of 0.3 m/s² is within that σ at the rest, and the smoother
    // explains it as a bias: the end 5.5 m off at a σ of 0.21 m, which no update can tell.)
    auto run = test::calibratedRun("rail-straight", 3, {{"magnet_count", 0}}, "imutrace-test-filter-inconsistent");
    QVERIFY(run.ok());
    const auto r = processedCorrupted(*run, [](SensorStream& accel, std::size_t motion_start) {
      for (std::size_t k = motion_start + 100; k < motion_start + 300; ++k) accel.values[3 * k] += 5.0;
    });
    QVERIFY(!r.ok());
    const std::string& message = r.error().message;
    qInfo("%s", message.c_str());
    QVERIFY2(message.find("a zero-velocity update lay") != std::string::npos, message.c_str());
    const double at = std::stod(message.substr(message.find("diverged at ") + 12));
    IMUTRACE_COMPARE_NEAR(at, eventTime(run->truth, "arrival_a"), 0.5, 0);
  }

  void theAttitudesSigmaAtRestIsWhatRestCannotTell() {
    // An uncalibrated device, level, at rest: its tilts are known only as well as its bias
    // across gravity (σ_b/g = 0.35/9.8 rad) and its heading as well as the start's yaw σ (0.05
    // rad), about the global axes; the forward run's σ at rest says exactly that.
    auto run = test::simulatedRun("pipe", 2, {}, "imutrace-test-filter-attitude-sigma", test::Device::Uncalibrated);
    QVERIFY(run.ok());
    auto settings = nav::settingsForTrial(run->file);
    QVERIFY(settings.ok() && !nav::setSetting(*settings, "smoother", 0));
    const auto r = nav::processTrial(run->trial, run->file, *settings);
    QVERIFY2(r.ok(), r.ok() ? "" : r.error().message.c_str());
    const Eigen::Vector3d sigma = r->estimate->sigma_attitude_rad[100];
    qInfo("attitude σ at rest [%.4f %.4f %.4f] rad", sigma.x(), sigma.y(), sigma.z());
    const double tilt = std::hypot(settings->uncalibrated_accel_bias_sigma_mps2 / r->gravity_mps2,
                                   settings->uncalibrated_accel_matrix_sigma);
    IMUTRACE_COMPARE_NEAR(sigma.x(), tilt, 0.05 * tilt, 0);
    IMUTRACE_COMPARE_NEAR(sigma.y(), tilt, 0.05 * tilt, 0);
    IMUTRACE_COMPARE_NEAR(sigma.z(), settings->initial_yaw_sigma_rad, 0.05 * settings->initial_yaw_sigma_rad, 0);
  }

  void anEstimateFarPastThePathsEndFailsTheRun() {
    // A rail 1.25 m long entered as 1.0 m: the carriage's estimate, held within millimetres by
    // its magnets, goes on to 25 cm past that end; the run fails where it first lies 20σ past it
    // (3 cm, on the way to B) and gives nothing. With the rail's own length it is processed.
    auto run = test::calibratedRun("rail-straight", 2, {}, "imutrace-test-filter-path-length");
    QVERIFY(run.ok());
    QVERIFY(nav::processTrial(run->trial, run->file, *nav::settingsForTrial(run->file)).ok());
    run->file.path->length_m = 1.0;
    const auto r = nav::processTrial(run->trial, run->file, *nav::settingsForTrial(run->file));
    QVERIFY(!r.ok());
    const std::string& message = r.error().message;
    qInfo("%s", message.c_str());
    QVERIFY2(message.find("beyond the path's end (length_m 1)") != std::string::npos, message.c_str());
    const double at = std::stod(message.substr(message.find(") at ") + 5));
    QVERIFY(at > eventTime(run->truth, "motion_start") && at < eventTime(run->truth, "arrival_b"));
  }

  void aWideRailToleranceKeepsSigmaHonest() {
    // The rolling rail's carriage swings its IMU up to 9 cm off the rail's axis; given its reach
    // as the rail's tolerance (0.105 m), the wall is cut only where the estimate's σ reaches it.
    // Cut whenever it was within 3σ, it shaved σ every 0.1 s: 20 % within 3σ, 99 σ at worst.
    auto run = test::calibratedRun("rail-roll", 1, {}, "imutrace-test-filter-wide-rail");
    QVERIFY(run.ok());
    run->file.path->axis_tolerance_m = 0.105;
    const auto r = nav::processTrial(run->trial, run->file, *nav::settingsForTrial(run->file));
    QVERIFY2(r.ok(), r.ok() ? "" : r.error().message.c_str());
    const sim::Simulation& s = run->truth;
    const double from = eventTime(s, "motion_start"), to = eventTime(s, "motion_end");
    const nav::Trajectory& e = *r->estimate;
    std::size_t motion = 0, within = 0;
    double worst = 0;
    for (std::size_t k = 0; k < std::min(e.size(), s.truth.size()); ++k) {
      if (s.truth[k].time_s < from || s.truth[k].time_s > to) continue;
      const Eigen::Vector3d error = e.states[k].p_global_m - s.truth[k].state.p_global_m;
      ++motion;
      within += std::abs(error.y()) <= 3 * e.sigma_position_m[k].y() ? 1 : 0;
      worst = std::max(worst, std::abs(error.y()) / e.sigma_position_m[k].y());
    }
    const double share = static_cast<double>(within) / static_cast<double>(motion);
    qInfo("across the rail: %.1f %% within 3σ, worst %.1f σ", 100 * share, worst);
    // (This seed is one of the family's worst: over 30 seeds 98.5 % lie within 3σ.)
    QVERIFY(share > 0.8);
    QVERIFY(worst < 5);
  }

  void aRestTooShortToUseSaysSo() {
    // A posterior static phase set by hand to 0.3 s, handling after it: without the 0.2 s at
    // each of its ends nothing is left, and the result says that it has no rest there.
    auto run = test::calibratedRun("rail-straight", 5, {}, "imutrace-test-filter-short-rest");
    QVERIFY(run.ok());
    const nav::ProcessResult good = *nav::processTrial(run->trial, run->file, *nav::settingsForTrial(run->file));
    std::vector<Phase> phases = good.phases;
    const auto posterior =
        std::find_if(phases.begin(), phases.end(), [](const Phase& p) { return p.kind == PhaseKind::PosteriorStatic; });
    QVERIFY(posterior != phases.end() && posterior + 1 == phases.end());
    Phase handling = *posterior;
    posterior->end_s = posterior->start_s + 0.3;
    handling.kind = PhaseKind::Handling;
    handling.start_s = posterior->end_s;
    phases.push_back(handling);
    run->file.phases = phases;
    const auto r = nav::processTrial(run->trial, run->file, *nav::settingsForTrial(run->file));
    QVERIFY(r.ok());
    QVERIFY(std::any_of(r->notes.begin(), r->notes.end(), [](const std::string& n) {
      return n.find("posterior static phase") != std::string::npos &&
             n.find("too short to be a rest") != std::string::npos;
    }));
    QVERIFY(std::none_of(good.notes.begin(), good.notes.end(),
                         [](const std::string& n) { return n.find("too short to be a rest") != std::string::npos; }));
  }

  void aRecordingWithoutAPathStopsInItsPauses() {
    // The sit-to-stand sample: two minutes of a participant standing up, pausing 1-5 s between.
    // Without a path nothing but a pause tells the velocity; each is a stop (widened, as the head
    // moves in it). Without them σ reached 6 km by the end.
    const auto file = loadTrialFile(std::string(IMUTRACE_SAMPLES_DIR) + "/classyglass-sit-to-stand/trial.json");
    QVERIFY(file.ok());
    const auto trial = importTrial(*file);
    QVERIFY(trial.ok());
    const auto r = nav::processTrial(*trial, *file, *nav::settingsForTrial(*file));
    QVERIFY2(r.ok(), r.ok() ? "" : r.error().message.c_str());
    const auto stops = std::count_if(r->notes.begin(), r->notes.end(), [](const std::string& n) {
      return n.find("no path: taken for a stop") != std::string::npos;
    });
    const Eigen::Vector3d& sigma = r->final_position_m->sigma;
    qInfo("%td stops; the end at σ %.2f %.2f %.2f m", stops, sigma.x(), sigma.y(), sigma.z());
    QVERIFY(stops >= 10);
    QVERIFY(sigma.maxCoeff() < 1.0);
    QVERIFY(std::any_of(r->notes.begin(), r->notes.end(),
                        [](const std::string& n) { return n.starts_with("no posterior static phase"); }));
  }

  void settingsAreCheckedByName() {
    nav::FilterSettings s;
    QVERIFY(!nav::setSetting(s, "magnet_sigma_m", 0.004));
    QCOMPARE(s.magnet_sigma_m, 0.004);
    QVERIFY(!nav::setSetting(s, "smoother", 0));
    QVERIFY(!s.smoother);
    const auto unknown = nav::setSetting(s, "magnet_sigma", 1);
    QVERIFY(unknown && unknown->message.find("known: accel_noise_density_mps2_per_rthz") != std::string::npos);
    const auto range = nav::setSetting(s, "magnet_sigma_m", -1);
    QVERIFY(range && range->message.find("expected a value in") != std::string::npos);
    QVERIFY(nav::setSetting(s, "use_pipe", 0.5).has_value());
    // Every setting in the table reads back what was set.
    for (const auto& info : nav::filterSettingInfos()) {
      const double v = info.logarithmic ? std::sqrt(info.minimum * info.maximum) : info.maximum;
      QVERIFY(!nav::setSetting(s, info.name, v));
      QCOMPARE(*nav::settingValue(s, info.name), v);
    }
  }
};

QTEST_GUILESS_MAIN(TestFilter)
#include "test_filter.moc"
