// processTrial's stages called one by one, as processTrial calls them, on simulated trials whose
// truth says where their answers lie.
#include <QTest>
#include <algorithm>

#include "imutrace/nav/process_stages.hpp"
#include "simulated_trial.hpp"
#include "simulation_figures.hpp"
#include "test_support.hpp"

using namespace imutrace;
using namespace imutrace::nav;

namespace {

/// A simulated trial's samples, and its first stages as processTrial runs them: the phases, the
/// rests and gravity (into `result`).
struct Staged {
  test::SimulatedRun run;
  std::vector<InertialSample> samples;
  ProcessResult result;
  stages::ProcessPhases phases;
  stages::Rests rests;
};

Staged staged(const std::string& scenario, unsigned seed) {
  auto run = test::simulatedRun(scenario, seed, {}, "imutrace-test-stages-" + scenario);
  if (!run) qFatal("%s", run.error().str().c_str());
  Staged out{std::move(*run), {}, {}, {}, {}};
  auto samples = inertialSamples(out.run.trial);
  auto settings = settingsForTrial(out.run.file);
  auto phases = trialPhases(out.run.trial, out.run.file.phases);
  if (!samples || !settings || !phases) qFatal("a simulated trial that cannot be staged");
  out.samples = std::move(*samples);
  out.result.settings = *settings;
  out.result.phases = std::move(*phases);
  auto process_phases = stages::processPhases(out.result.phases, scenario);
  if (!process_phases) qFatal("%s", process_phases.error().str().c_str());
  out.phases = *process_phases;
  out.rests = stages::restsOf(out.samples, out.phases, out.result);
  out.result.gravity_mps2 = stages::gravityOf(out.samples, out.rests, out.result.settings);
  return out;
}

}  // namespace

class TestProcessStages : public QObject {
  Q_OBJECT
 private slots:
  void aRecordingThatNeverRestsFirstIsRefusedSayingSo() {
    const std::vector<Phase> moving = {{PhaseKind::Dynamic, 0.0, 10.0, false}};
    const auto phases = stages::processPhases(moving, "moving");
    QVERIFY(!phases);
    QVERIFY(phases.error().message.find("no prior static phase of 0.5 s or more") != std::string::npos);
    const std::vector<Phase> short_rest = {{PhaseKind::PriorStatic, 0.0, 0.4, false},
                                           {PhaseKind::Dynamic, 0.4, 10.0, false}};
    QVERIFY(!stages::processPhases(short_rest, "short"));
  }

  void thePipesExitIsTimedWithinASampleOfTheTruth() {
    // Where the specific force crosses half of gravity, between samples; a free fall's start set
    // by hand is the crossing within 2.5 samples of it, or else the start as set.
    for (unsigned seed = 1; seed <= 3; ++seed) {
      Staged s = staged("pipe", seed);
      QVERIFY(std::abs(s.result.gravity_mps2 - 9.8017) < 0.5);  // uncalibrated: within its errors
      const double motion_end_s = stages::exitAndMotionEnd(s.samples, s.run.file.path, s.phases, s.result);
      const double truth_s = test::eventTime(s.run.truth, "pipe_exit");
      qInfo("seed %u: exit at %.4f s, the truth's at %.4f s", seed, motion_end_s, truth_s);
      QVERIFY(s.result.exit_time_s && s.result.exit_sample);
      QCOMPARE(motion_end_s, *s.result.exit_time_s);
      IMUTRACE_COMPARE_NEAR(motion_end_s, truth_s, 0.01, 0);
      IMUTRACE_COMPARE_NEAR(s.samples[*s.result.exit_sample].time_s, truth_s, 0.01, 0);
      const auto setByHand = [&](double late_s) {
        Phase by_hand = *s.phases.free_fall;
        by_hand.start_s += late_s;
        by_hand.manual = true;
        stages::ProcessPhases phases = s.phases;
        phases.free_fall = &by_hand;
        return stages::exitAndMotionEnd(s.samples, s.run.file.path, phases, s.result);
      };
      QCOMPARE(setByHand(0.01), motion_end_s);  // the crossing beside it
      const double far_s = s.phases.free_fall->start_s + 0.08;
      QCOMPARE(setByHand(0.08), far_s);  // none within 2.5 samples: as set, and a note says so
      QVERIFY(s.result.notes.back().find("is not within 2.5 samples of it") != std::string::npos);
    }
  }

  void theEstimatorReadsItsSetupNotTheTrialFile() {
    // A setup written in code, with no trial file behind it, processes as the trial file does,
    // and its magnets are the ones used.
    auto run = test::simulatedRun("rail-straight", 3, {}, "imutrace-test-stages-setup");
    QVERIFY(run.ok());
    QVERIFY(!run->file.landmark_distances_m.empty());
    const FilterSettings settings = *settingsForTrial(run->file);
    const auto from_file = processTrial(run->trial, run->file, settings);
    QVERIFY(from_file.ok());
    const TrialSetup in_code{
        .source = "in code", .path = run->file.path, .landmark_distances_m = run->file.landmark_distances_m};
    const auto from_setup = processTrial(run->trial, in_code, settings);
    QVERIFY(from_setup.ok());
    QCOMPARE(from_setup->final_position_m->value, from_file->final_position_m->value);
    QCOMPARE(from_setup->final_position_m->sigma, from_file->final_position_m->sigma);

    TrialSetup moved = in_code;
    for (double& d : moved.landmark_distances_m) d += 0.01;
    const auto with_moved = processTrial(run->trial, moved, settings);
    QVERIFY(with_moved.ok());
    const double shift_m = (with_moved->final_position_m->value - from_file->final_position_m->value).norm();
    qInfo("magnets 10 mm farther along: the end %.2f mm away", 1e3 * shift_m);
    QVERIFY(shift_m > 1e-3);
  }

  void aPauseInTheHandIsAStopWhereItsAttitudeHolds() {
    // Turned twice in the hand: the pause between the turns is found still up to 0.8 s into
    // them; the schedule keeps the part where the attitude holds, within half a second of the pause
    // (where the window shrunk at each end alone left 0.6 s).
    Staged s = staged("hand-turns", 1);
    QCOMPARE(s.rests.still.size(), std::size_t{2});  // the rests before and after the turns
    const double motion_end_s = stages::exitAndMotionEnd(s.samples, s.run.file.path, s.phases, s.result);
    const auto plan =
        stages::measurementSchedule(s.samples, s.run.trial, *trialSetup(s.run.file), s.phases, s.rests,
                                    stages::MagnetEvidence{}, stillStretches(s.run.trial), motion_end_s, s.result);
    QCOMPARE(plan.still.size(), std::size_t{3});
    const stages::SampleRange stop = plan.still.back().samples;
    const double pause_from_s = test::eventTime(s.run.truth, "motion_start") + s.run.truth.parameters.at("turn_s");
    const double pause_to_s = pause_from_s + s.run.truth.parameters.at("pause_s");
    const double from_s = s.samples[stop.first].time_s, to_s = s.samples[stop.last].time_s;
    qInfo("the stop's updates from %.2f to %.2f s; the pause from %.2f to %.2f s", from_s, to_s, pause_from_s,
          pause_to_s);
    QVERIFY(from_s > pause_from_s - 0.5 && from_s < pause_from_s + 0.3);
    QVERIFY(to_s < pause_to_s + 0.5 && to_s > pause_to_s - 0.3);
    QVERIFY(std::any_of(s.result.notes.begin(), s.result.notes.end(), [](const std::string& note) {
      return note.find("where its attitude holds") != std::string::npos;
    }));
  }
};

QTEST_GUILESS_MAIN(TestProcessStages)
#include "test_process_stages.moc"
