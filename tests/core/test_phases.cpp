// Phase detection against the simulator's events and on real recordings.
#include <QTest>
#include <algorithm>
#include <random>

#include "imutrace/io/recordings.hpp"
#include "imutrace/io/trial_file.hpp"
#include "imutrace/phases/phase_edits.hpp"
#include "imutrace/phases/phases.hpp"
#include "imutrace/phases/stillness.hpp"
#include "imutrace/sim/simulator.hpp"
#include "simulated_trial.hpp"
#include "test_support.hpp"

using namespace imutrace;

namespace {

struct Simulated {
  sim::Simulation truth;
  Trial trial;
};

Simulated simulated(const std::string& scenario, unsigned seed, const sim::Parameters& overrides = {}) {
  auto s = sim::simulate(scenario, seed, overrides);
  if (!s) qFatal("%s", s.error().str().c_str());
  auto trial = imutrace::test::throughExport(*s, "imutrace-test-phases-" + scenario);
  if (!trial) qFatal("%s", trial.error().str().c_str());
  return {std::move(*s), std::move(*trial)};
}

double eventTime(const sim::Simulation& s, const char* name) {
  for (const auto& e : s.events)
    if (e.name == name) return e.time_s;
  qFatal("no event %s", name);
}

const Phase& phase(const std::vector<Phase>& phases, PhaseKind kind) {
  for (const auto& p : phases)
    if (p.kind == kind) return p;
  qFatal("no %s phase", std::string(phaseKindName(kind)).c_str());
}

std::string describe(const std::vector<Phase>& phases) {
  std::string out;
  for (const auto& p : phases) {
    char line[120];
    std::snprintf(line, sizeof line, "%s %.3f-%.3f; ", std::string(phaseKindName(p.kind)).c_str(), p.start_s, p.end_s);
    out += line;
  }
  return out;
}

}  // namespace

class TestPhases : public QObject {
  Q_OBJECT
 private slots:
  void thePipeTrialsPhasesAreWhereTheSimulatorPutThem_data() {
    QTest::addColumn<unsigned>("seed");
    for (unsigned seed = 1; seed <= 5; ++seed) QTest::newRow(qPrintable(QString("seed %1").arg(seed))) << seed;
  }
  void thePipeTrialsPhasesAreWhereTheSimulatorPutThem() {
    QFETCH(unsigned, seed);
    const Simulated s = simulated("pipe", seed);
    const auto phases = detectPhases(s.trial);
    QVERIFY2(phases.ok(), phases.ok() ? "" : phases.error().str().c_str());
    qInfo("%s", describe(*phases).c_str());
    QCOMPARE(phases->size(), std::size_t{5});
    // Boundaries to the sample; the start and end of a motion within the stillness window.
    IMUTRACE_COMPARE_NEAR(phase(*phases, PhaseKind::Dynamic).start_s, eventTime(s.truth, "motion_start"), 0.2, 0);
    IMUTRACE_COMPARE_NEAR(phase(*phases, PhaseKind::FreeFall).start_s, eventTime(s.truth, "pipe_exit"), 0.2, 0);
    IMUTRACE_COMPARE_NEAR(phase(*phases, PhaseKind::FreeFall).end_s, eventTime(s.truth, "landing"), 0.2, 0);
    IMUTRACE_COMPARE_NEAR(phase(*phases, PhaseKind::PosteriorStatic).start_s, eventTime(s.truth, "rest"), 0.4, 0);
    // In free fall the accelerometer reads nearly nothing; at rest, gravity (uncalibrated: to
    // within the drawn bias and scale errors).
    QVERIFY(phase(*phases, PhaseKind::FreeFall).accel_mean_mps2 < 2.0);
    IMUTRACE_COMPARE_NEAR(phase(*phases, PhaseKind::PriorStatic).accel_mean_mps2, 9.8017, 0.8, 0);
  }

  void everyFallOfATenthOfASecondOrMoreIsFoundToTheSample() {
    // Falls of 0.1-0.6 s (drops of 5 cm to 1.8 m) at random offsets to any window: found, from
    // within one sample of the exit to within 20 ms of the landing (and the clock's 2 ms: the
    // simulated stamps' least latency, which no epoch shows).
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> offset(0, 0.2);
    for (const double fall_s : {0.1, 0.15, 0.2, 0.29, 0.4, 0.6}) {
      for (unsigned seed = 1; seed <= 3; ++seed) {
        const double height = 0.5 * 9.8017 * fall_s * fall_s;
        const double prior_s = 8 + offset(rng);
        const Simulated s = simulated("pipe", 40 + seed, {{"fall_height_m", height}, {"prior_static_s", prior_s}});
        const auto phases = detectPhases(s.trial);
        QVERIFY2(phases.ok(), phases.ok()
                                  ? ""
                                  : (phases.error().str() + " (seed " + std::to_string(40 + seed) + ", prior static " +
                                     std::to_string(prior_s) + " s, fall " + std::to_string(fall_s) + " s)")
                                        .c_str());
        const std::string what = describe(*phases) + " fall " + std::to_string(fall_s) + " s, exit " +
                                 std::to_string(eventTime(s.truth, "pipe_exit")) + ", landing " +
                                 std::to_string(eventTime(s.truth, "landing"));
        QVERIFY2(
            std::any_of(phases->begin(), phases->end(), [](const Phase& p) { return p.kind == PhaseKind::FreeFall; }),
            what.c_str());
        const Phase& fall = phase(*phases, PhaseKind::FreeFall);
        QVERIFY2(std::abs(fall.start_s - eventTime(s.truth, "pipe_exit")) <= 0.010 + 0.002, what.c_str());
        QVERIFY2(std::abs(fall.end_s - eventTime(s.truth, "landing")) <= 0.020, what.c_str());
      }
    }
  }

  void aDwellDuringARoundTripStaysDynamic() {
    const Simulated s = simulated("rail-roll", 2);
    const auto phases = detectPhases(s.trial);
    QVERIFY(phases.ok());
    qInfo("%s", describe(*phases).c_str());
    QCOMPARE(phases->size(), std::size_t{3});
    IMUTRACE_COMPARE_NEAR(phase(*phases, PhaseKind::Dynamic).start_s, eventTime(s.truth, "motion_start"), 0.3, 0);
    IMUTRACE_COMPARE_NEAR(phase(*phases, PhaseKind::PosteriorStatic).start_s, eventTime(s.truth, "arrival_a"), 0.5, 0);
  }

  void handlingAfterTheRestIsItsOwnPhase() {
    // Thesis C–D: the IMU taken out of the bucket after its rest there.
    const Simulated s = simulated("pipe", 6, {{"handling_s", 3}});
    const auto phases = detectPhases(s.trial);
    QVERIFY2(phases.ok(), phases.ok() ? "" : phases.error().str().c_str());
    qInfo("%s", describe(*phases).c_str());
    QCOMPARE(phases->size(), std::size_t{6});
    QCOMPARE(phases->back().kind, PhaseKind::Handling);
    IMUTRACE_COMPARE_NEAR(phases->back().start_s, eventTime(s.truth, "handling_start"), 0.4, 0);
  }

  void aRecordingThatStartsMovingIsRefused() {
    const Simulated s = simulated("rail-straight", 4, {{"prior_static_s", 0.1}});
    const auto phases = detectPhases(s.trial);
    QVERIFY(!phases.ok());
    QVERIFY(phases.error().message.find("no prior static phase") != std::string::npos);
    QVERIFY(phases.error().message.find("the workbench's Phases panel splits the recording") != std::string::npos);
    // Where none were found the user starts from the whole recording, split at the cursor.
    const auto [start_s, end_s] = trialTimeSpan(s.trial);
    const auto split = splitPhase(s.trial, {}, 3.0);
    QVERIFY2(split.ok(), split.ok() ? "" : split.error().message.c_str());
    QCOMPARE(split->size(), std::size_t{2});
    QCOMPARE(split->front().start_s, start_s);
    QCOMPARE(split->front().end_s, 3.0);
    QCOMPARE(split->back().end_s, end_s);
    QVERIFY(split->front().manual && split->front().accel_mean_mps2 > 9);  // measured like any phase set by hand
  }

  void phasesSetByHandWinAndSurviveASave() {
    // A rail round trip at constant speed looks still on the way back; the user says otherwise.
    const Simulated s = simulated("rail-straight", 7);
    const std::string text = R"({"format": "imutrace-trial", "version": 1, "sensors": {"accelerometer": "a.csv"},
        "phases": [{"kind": "prior_static", "start_s": 0, "end_s": 7.9},
                   {"kind": "dynamic", "start_s": 7.9, "end_s": 30.7},
                   {"kind": "posterior_static", "start_s": 30.7, "end_s": 38.5}]})";
    const auto file = parseTrialFile(text, "/x/trial.json");
    QVERIFY2(file.ok(), file.ok() ? "" : file.error().str().c_str());
    const auto phases = trialPhases(s.trial, file->phases);
    QVERIFY(phases.ok());
    QCOMPARE(phases->size(), std::size_t{3});
    QVERIFY(phases->at(1).manual);
    QVERIFY(phases->at(1).accel_peak_mps2 > 0);  // measured, not copied
    const auto again = parseTrialFile(serializeTrialFile(*file, "/x/trial.json"), "/x/trial.json");
    QCOMPARE(again->phases.size(), std::size_t{3});
    QCOMPARE(again->phases[1].end_s, 30.7);
    const auto overlapping =
        parseTrialFile(R"({"format": "imutrace-trial", "version": 1, "sensors": {"accelerometer": "a"},
        "phases": [{"kind": "dynamic", "start_s": 2, "end_s": 5}, {"kind": "free_fall", "start_s": 4, "end_s": 6}]})",
                       "/x/trial.json");
    QVERIFY(!overlapping.ok());
    QVERIFY(overlapping.error().message.starts_with("phases: expected"));
  }

  void editsByHandMoveSplitRemoveAndRelabelPhases() {
    const Simulated s = simulated("pipe", 3);
    const auto detected = detectPhases(s.trial);
    QVERIFY(detected.ok());
    const Phase prior = phase(*detected, PhaseKind::PriorStatic);
    const double start = prior.end_s;

    // A shared boundary moves both phases, and the statistics follow.
    const auto moved = moveBoundary(s.trial, *detected, start, start - 1.0);
    QVERIFY(moved.ok());
    QCOMPARE(moved->size(), detected->size());
    QCOMPARE(moved->at(0).end_s, start - 1.0);
    QCOMPARE(moved->at(1).start_s, start - 1.0);
    QVERIFY(moved->at(0).manual && moved->at(1).manual);
    QVERIFY(std::abs(moved->at(1).start_s - moved->at(1).end_s) > 1.0);
    // The prior static phase lost only rest: its statistics barely change; the dynamic phase's
    // mean specific force falls towards gravity as rest is added to it.
    QVERIFY(std::abs(moved->at(0).accel_mean_mps2 - prior.accel_mean_mps2) < 0.01);
    QVERIFY(moved->at(1).accel_std_mps2 < detected->at(1).accel_std_mps2);

    // A boundary cannot pass the next edge: clamped kShortestPhase_s before it.
    const auto far = moveBoundary(s.trial, *detected, start, 1e6);
    QVERIFY(far.ok());
    QCOMPARE(far->at(1).end_s - far->at(1).start_s, kShortestPhase_s);
    QVERIFY(!moveBoundary(s.trial, *detected, start + 0.123, start).ok());

    // Split, relabel, remove: back to the same cover of the trial.
    const auto split = splitPhase(s.trial, *detected, start + 0.5);
    QVERIFY(split.ok());
    QCOMPARE(split->size(), detected->size() + 1);
    QCOMPARE(split->at(1).end_s, start + 0.5);
    QCOMPARE(split->at(2).start_s, start + 0.5);
    const auto relabelled = setPhaseKind(s.trial, *split, 1, PhaseKind::Handling);
    QVERIFY(relabelled.ok());
    QVERIFY(relabelled->at(1).kind == PhaseKind::Handling);
    const auto removed = removePhase(s.trial, *relabelled, 1);
    QVERIFY(removed.ok());
    QCOMPARE(removed->size(), detected->size());
    QCOMPARE(removed->at(0).end_s, start + 0.5);  // the phase before grew over it
    QVERIFY(!splitPhase(s.trial, *detected, -5).ok());
    QVERIFY(!removePhase(s.trial, *detected, 99).ok());
  }

  void anActivityWithPausesIsMotionToItsEnd() {
    // The sit-to-stand sample: a participant stands up again and again for two minutes, with
    // pauses of 1-5 s. The longest pause comes before nearly all of the motion: not the rest
    // after a trial (which was taken for one, and the two minutes for handling).
    const auto file = loadTrialFile(std::string(IMUTRACE_SAMPLES_DIR) + "/classyglass-sit-to-stand/trial.json");
    QVERIFY(file.ok());
    const auto trial = importTrial(*file);
    QVERIFY(trial.ok());
    const auto phases = detectPhases(*trial);
    QVERIFY(phases.ok());
    qInfo("%s", describe(*phases).c_str());
    QCOMPARE(phases->size(), std::size_t{2});
    QCOMPARE(phases->back().kind, PhaseKind::Dynamic);
    QCOMPARE(phases->back().end_s, trial->specificForce()->time_s.back() + trial->specificForce()->clock.period_s);
    QVERIFY(stillStretches(*trial).size() >= 10);
  }

  void aGapInTheGyroscopeIsNotARest() {
    // Rests of 5 s either side of 10 s of shaking, the gyroscope biased by 0.05 rad/s and silent
    // for 2 s of the first rest. Its gap's windows hold no rate, not a rate of zero: taken for
    // the slowest windows, they made the rest's rate zero, and the rests moving at 0.05 rad/s.
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 1.0);
    SensorStream accel, gyro;
    accel.kind = SensorKind::Accelerometer, gyro.kind = SensorKind::Gyroscope;
    accel.clock.period_s = gyro.clock.period_s = 0.01;
    accel.channel_names = gyro.channel_names = {"x", "y", "z"};
    for (int k = 0; k < 2000; ++k) {
      const double t = 0.01 * k;
      const bool shaking = t >= 5 && t < 15;
      accel.time_s.push_back(t), accel.raw_epoch_s.push_back(t);
      accel.values.insert(accel.values.end(), {0.02 * noise(rng) + (shaking ? 2 * std::sin(9 * t) : 0.0),
                                               0.02 * noise(rng), 9.81 + 0.02 * noise(rng)});
      if (t >= 1 && t < 3) continue;
      gyro.time_s.push_back(t), gyro.raw_epoch_s.push_back(t);
      gyro.values.insert(gyro.values.end(), {0.05 + 0.002 * noise(rng) + (shaking ? std::cos(7 * t) : 0.0),
                                             0.002 * noise(rng), 0.002 * noise(rng)});
    }
    const auto s = analyseStillness(accel, &gyro);
    QVERIFY2(s.ok(), s.ok() ? "" : s.error().str().c_str());
    qInfo("rest rate %.4f rad/s, gyroscope noise %.4f rad/s", s->rest_rate_radps.x(), s->gyro_noise_radps);
    IMUTRACE_COMPARE_NEAR(s->rest_rate_radps.x(), 0.05, 0.002, 0);
    QVERIFY(s->gyro_noise_radps > 0.001);
    QVERIFY(s->still[50] && s->still[400] && s->still[1700] && !s->still[1000]);
  }

  void aHandHeldRecordingsRestsAreFoundAmongItsTurns() {
    // Turned twice in the hand: a tremor spreads the rates of rests and turns alike, and the
    // turns' steady middles are most of the quietest windows; their rate was taken for the rest's,
    // and no rest was found (the simulator's trial file sets its phases by hand for that reason).
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Simulated s = simulated("hand-turns", seed);
      const auto phases = detectPhases(s.trial);
      QVERIFY2(phases.ok(), phases.ok() ? "" : phases.error().str().c_str());
      qInfo("seed %u: %s", seed, describe(*phases).c_str());
      // A tremor's rest cannot be told from a turn's first second (0.8 s here): as it starts, the
      // turn's rate is within what a window's mean rate strays by in the hand.
      const double start = eventTime(s.truth, "motion_start"), end = eventTime(s.truth, "motion_end");
      const double pause_s = s.truth.parameters.at("pause_s"), turn_s = s.truth.parameters.at("turn_s");
      IMUTRACE_COMPARE_NEAR(phase(*phases, PhaseKind::PriorStatic).end_s, start + 0.5, 0.5, 0);
      IMUTRACE_COMPARE_NEAR(phase(*phases, PhaseKind::PosteriorStatic).start_s, end - 0.5, 0.5, 0);
      const double pause_middle_s = start + turn_s + 0.5 * pause_s;
      const auto still = stillStretches(s.trial);
      QVERIFY(std::any_of(still.begin(), still.end(), [&](const auto& stretch) {
        return stretch.first < pause_middle_s - 0.4 * pause_s && stretch.second > pause_middle_s + 0.4 * pause_s;
      }));
    }
  }

  void theXioRecordingStartsAtRest() {
    IMUTRACE_REQUIRE_SHARED("xio-fusion-sensor-data/sensor_data.csv", file);
    const auto trial = importSingleCsv(file.string());
    QVERIFY(trial.ok());
    const auto phases = detectPhases(*trial);
    QVERIFY2(phases.ok(), phases.ok() ? "" : phases.error().str().c_str());
    qInfo("%s", describe(*phases).c_str());
    QCOMPARE(phases->front().kind, PhaseKind::PriorStatic);
    QVERIFY(phases->front().end_s - phases->front().start_s > 1.0);
    QVERIFY(phases->size() >= 2);
  }
};

QTEST_GUILESS_MAIN(TestPhases)
#include "test_phases.moc"
