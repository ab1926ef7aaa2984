// The clock model against synthetic epochs whose truth is known.
#include <QTest>
#include <random>

#include "clock_families.hpp"
#include "imutrace/sim/epoch_stamping.hpp"
#include "imutrace/timing/clock_model.hpp"
#include "test_support.hpp"

using namespace imutrace;
using imutrace::sim::stampEpochs;
using imutrace::sim::StampingSpec;

namespace {

ClockFit fit(const imutrace::sim::StampedEpochs& s, double nominal_rate_hz) {
  ClockOptions options;
  options.nominal_rate_hz = nominal_rate_hz;
  return fitClock(s.epochs_s, options);
}

double periodErrorPpm(const ClockFit& f, const imutrace::sim::StampedEpochs& s) {
  return (f.period_s / s.period_s - 1.0) * 1e6;
}

void compareDrops(const ClockFit& f, const imutrace::sim::StampedEpochs& s) {
  QCOMPARE(f.drops.size(), s.drops.size());
  for (std::size_t i = 0; i < s.drops.size(); ++i) {
    QCOMPARE(f.drops[i].before_sample, s.drops[i].before_sample);
    QCOMPARE(f.drops[i].missing, s.drops[i].missing);
  }
  QVERIFY(f.sampleIndices(s.epochs_s.size()) == s.clock_index);
}

/// Data rows: the stream's rate not known (0), and given as the MetaBase file name gives it.
void nominalRateRows() {
  QTest::addColumn<double>("nominal_rate_hz");
  QTest::newRow("rate unknown") << 0.0;
  QTest::newRow("rate 100 Hz given") << 100.0;
}

}  // namespace

class TestClockModel : public QObject {
  Q_OBJECT
 private slots:
  void roundedEpochsWithDriftGiveThePeriodWithin10ppm_data() {
    QTest::addColumn<double>("rate_hz");
    QTest::addColumn<double>("drift_ppm");
    QTest::newRow("100 Hz, +150 ppm") << 100.0 << 150.0;
    QTest::newRow("100 Hz, -420 ppm") << 100.0 << -420.0;
    QTest::newRow("25 Hz, +80 ppm") << 25.0 << 80.0;
    QTest::newRow("12.5 Hz, -35 ppm") << 12.5 << -35.0;
  }
  void roundedEpochsWithDriftGiveThePeriodWithin10ppm() {
    QFETCH(double, rate_hz);
    QFETCH(double, drift_ppm);
    StampingSpec spec;
    spec.rate_hz = rate_hz;
    spec.drift_ppm = drift_ppm;
    spec.samples = static_cast<std::size_t>(600 * rate_hz);  // ten minutes
    const auto s = stampEpochs(spec);
    const ClockFit f = fit(s, rate_hz);
    IMUTRACE_COMPARE_NEAR(periodErrorPpm(f, s), 0.0, 10.0, 0);
    IMUTRACE_COMPARE_NEAR(f.drift_ppm, drift_ppm, 10.0, 0);
    QCOMPARE(f.dropped, std::size_t{0});
    // Rounding to 1 ms is uniform noise of RMS 1/√12 ms.
    IMUTRACE_COMPARE_NEAR(f.jitter_rms_s * 1e3, 1.0 / std::sqrt(12.0), 0.02, 0);
  }

  void burstsAreNotMistakenForGaps() {
    StampingSpec spec;
    spec.drift_ppm = 210;
    spec.burst = 4;
    spec.latency_min_s = 0.004;
    spec.latency_max_s = 0.025;
    const auto s = stampEpochs(spec);
    const ClockFit f = fit(s, 100);
    IMUTRACE_COMPARE_NEAR(periodErrorPpm(f, s), 0.0, 10.0, 0);
    QCOMPARE(f.dropped, std::size_t{0});
    QVERIFY(f.duplicate_epochs > s.epochs_s.size() / 2);
    QVERIFY(f.sampleIndices(s.epochs_s.size()) == s.clock_index);
  }

  void everyDroppedRunIsFoundWithItsLength() {
    StampingSpec spec;
    spec.drift_ppm = -150;
    spec.jitter_s = 0.0015;
    spec.drop_runs = {{500, 1}, {1200, 3}, {7000, 7}, {20000, 40}, {20100, 2}, {45000, 1000}};
    const auto s = stampEpochs(spec);
    const ClockFit f = fit(s, 100);
    IMUTRACE_COMPARE_NEAR(periodErrorPpm(f, s), 0.0, 10.0, 0);
    compareDrops(f, s);
    QCOMPARE(f.dropped, std::size_t{1 + 3 + 7 + 40 + 2 + 1000});
    IMUTRACE_COMPARE_NEAR(f.max_gap_s, 1001 * s.period_s, 1e-6, 0);
  }

  void lostPacketsInBurstyStreamsAreFound() {
    StampingSpec spec;
    spec.drift_ppm = 90;
    spec.burst = 3;
    spec.latency_min_s = 0.002;
    spec.latency_max_s = 0.018;
    spec.drop_runs = {{300, 3}, {3003, 6}, {9000, 30}, {30000, 3}};
    const auto s = stampEpochs(spec);
    const ClockFit f = fit(s, 100);
    IMUTRACE_COMPARE_NEAR(periodErrorPpm(f, s), 0.0, 10.0, 0);
    compareDrops(f, s);
  }

  void randomDropsOverManySeedsAreAllFoundAndNoneInvented_data() {
    QTest::addColumn<std::size_t>("burst");
    QTest::addColumn<double>("jitter_s");
    QTest::newRow("single samples, 1.5 ms jitter") << std::size_t{1} << 0.0015;
    QTest::newRow("packets of 3, 2-18 ms late") << std::size_t{3} << 0.0;
    QTest::newRow("packets of 4, 4-25 ms late") << std::size_t{4} << 0.0;
  }
  void randomDropsOverManySeedsAreAllFoundAndNoneInvented() {
    QFETCH(std::size_t, burst);
    QFETCH(double, jitter_s);
    for (unsigned seed = 1; seed <= 20; ++seed) {
      std::mt19937 rng(seed);
      StampingSpec spec;
      spec.seed = seed;
      spec.samples = 30000;
      spec.burst = burst;
      spec.jitter_s = jitter_s;
      spec.drift_ppm = std::uniform_real_distribution<double>(-500, 500)(rng);
      if (burst > 1) spec.latency_min_s = burst == 3 ? 0.002 : 0.004, spec.latency_max_s = burst == 3 ? 0.018 : 0.025;
      // Lost packets: whole packets, at least 300 samples apart, away from both ends.
      for (std::size_t at = 500 + rng() % 1000; at < spec.samples - 1000; at += 300 + rng() % 3000) {
        const std::size_t length = burst * (1 + rng() % (burst > 1 ? 5 : 40));
        spec.drop_runs.emplace_back(at - at % burst, length);
      }
      const auto s = stampEpochs(spec);
      const ClockFit f = fit(s, 100);
      IMUTRACE_COMPARE_NEAR(periodErrorPpm(f, s), 0.0, 10.0, 0);
      compareDrops(f, s);
    }
  }

  void aWrongNominalRateIsOvercomeAndReported() {
    // The thesis says 25 Hz for the magnetometer; the MetaWear delivered 20 Hz.
    StampingSpec spec;
    spec.rate_hz = 20;
    spec.samples = 6000;
    const auto s = stampEpochs(spec);
    const ClockFit f = fit(s, 25);
    IMUTRACE_COMPARE_NEAR(f.rate_hz(), 20.0, 0, 1e-5);
    IMUTRACE_COMPARE_NEAR(f.drift_ppm, 250000.0, 100, 0);
    QCOMPARE(f.dropped, std::size_t{0});
  }

  void withoutANominalRateTheDataGiveIt() {
    StampingSpec spec;
    spec.drift_ppm = 500;
    spec.round_to_ms = false;
    spec.jitter_s = 2e-4;
    spec.drop_runs = {{100, 2}};
    const auto s = stampEpochs(spec);
    const ClockFit f = fit(s, 0);
    IMUTRACE_COMPARE_NEAR(periodErrorPpm(f, s), 0.0, 10.0, 0);
    QCOMPARE(f.drift_ppm, 0.0);
    compareDrops(f, s);
  }

  void eightHundredHertzStampedToTheMillisecondLosesNothing() {
    // Steps of 0, 1 and 2 ms: their median, the stamps' 1 ms, is not the period (read as it, the
    // stream was 1000 Hz with a fifth of its samples dropped).
    StampingSpec spec;
    spec.rate_hz = 800;
    spec.drift_ppm = 200;
    spec.jitter_s = 3e-4;
    spec.samples = 11000;
    const auto s = stampEpochs(spec);
    const ClockFit f = fit(s, 0);
    IMUTRACE_COMPARE_NEAR(periodErrorPpm(f, s), 0.0, 100.0, 0);
    QCOMPARE(f.dropped, std::size_t{0});
  }

  void lossesWithoutANominalRateKeepThePeriod_data() {
    QTest::addColumn<std::size_t>("burst");
    QTest::newRow("one sample a stamp") << std::size_t{1};
    QTest::newRow("packets of 3") << std::size_t{3};
  }
  void lossesWithoutANominalRateKeepThePeriod() {
    // Stamps to the millisecond that resolve the period: the median step is the period, and a
    // windowed one (for stamps coarser than it) would be 5 % long with 5 % of the samples lost.
    QFETCH(std::size_t, burst);
    StampingSpec spec;
    spec.burst = burst;
    spec.loss_fraction = 0.05;
    spec.seed = 7;
    const auto s = stampEpochs(spec);
    const ClockFit f = fit(s, 0);
    IMUTRACE_COMPARE_NEAR(periodErrorPpm(f, s), 0.0, 1000.0, 0);
    QVERIFY(f.dropped > 0);
  }

  void aBufferReadByAHostGivesTheSampleRateNotTheReadRate_data() { nominalRateRows(); }
  void aBufferReadByAHostGivesTheSampleRateNotTheReadRate() {
    // sunsided's MPU6050 logs: steps of 2.2 ms (one sample read after another) between reads
    // 50-60 ms apart, 99 Hz in all. Read as losses at the median step, 78 % of the samples were
    // missing and the period 2.2 ms.
    QFETCH(double, nominal_rate_hz);
    double worst_ppm = 0, worst_time_ms = 0;
    for (unsigned seed = 1; seed <= 20; ++seed) {
      StampingSpec spec;
      spec.drift_ppm = 8000;
      spec.samples = 2400;
      spec.round_to_ms = false;
      spec.host_read_interval_s = 0.055;
      spec.seed = seed;
      const auto s = stampEpochs(spec);
      const ClockFit f = fit(s, nominal_rate_hz);
      QCOMPARE(f.dropped, std::size_t{0});
      QCOMPARE(f.noise, TimestampNoise::Latency);
      worst_ppm = std::max(worst_ppm, std::abs(periodErrorPpm(f, s)));
      // Every sample's time from the fitted clock, up to the shortest latency, which all share.
      const std::vector<std::int64_t> index = f.sampleIndices(s.epochs_s.size());
      std::vector<double> late(index.size());
      for (std::size_t k = 0; k < index.size(); ++k) {
        const double truth = spec.start_epoch_s + static_cast<double>(s.clock_index[k]) * s.period_s;
        late[k] = f.epochOf(static_cast<double>(index[k])) - truth;
      }
      const auto [earliest, latest] = std::minmax_element(late.begin(), late.end());
      worst_time_ms = std::max(worst_time_ms, (*latest - *earliest) * 1e3);
    }
    qInfo("worst period error %.0f ppm; sample times' spread about the truth %.1f ms", worst_ppm, worst_time_ms);
    QVERIFY(worst_ppm < 300);
    QVERIFY(worst_time_ms < 5);
  }

  void lossesAreNotTakenForReadsInBursts_data() { nominalRateRows(); }
  void lossesAreNotTakenForReadsInBursts() {
    // More than half of the samples lost: Bluetooth packets of 4 arriving 2-18 ms late (their
    // gaps' phases spread round the circle as a buffer's reads do), and a grid with three long
    // dropouts. Neither is a host's reads.
    QFETCH(double, nominal_rate_hz);
    StampingSpec packets;
    packets.samples = 6000;
    packets.burst = 4;
    packets.latency_min_s = 0.002;
    packets.latency_max_s = 0.018;
    packets.loss_fraction = 0.6;
    packets.loss_run_max = 8;
    StampingSpec dropouts;
    dropouts.samples = 12000;
    dropouts.drop_runs = {{1000, 3000}, {5000, 2500}, {8000, 1500}};
    for (const StampingSpec& spec : {packets, dropouts}) {
      const auto s = stampEpochs(spec);
      const ClockFit f = fit(s, nominal_rate_hz);
      QVERIFY(!f.read_in_bursts);
      // With the rate given every loss is found; without it, packets this late and this lossy
      // are beyond the model (91 Hz, README), but still not read as a buffer's reads.
      if (nominal_rate_hz > 0) QCOMPARE(f.dropped, spec.samples - s.epochs_s.size());
    }
  }

  void sharedClockKeepsTheRatioOfNominalRates() {
    // BMI160: accelerometer at 12.5 Hz and gyroscope at 25 Hz on one oscillator.
    StampingSpec a, g;
    a.rate_hz = 12.5, g.rate_hz = 25;
    a.drift_ppm = g.drift_ppm = 300;
    a.samples = 7500, g.samples = 15000;
    g.start_epoch_s = a.start_epoch_s - 0.33;
    g.seed = 2;
    const auto sa = stampEpochs(a), sg = stampEpochs(g);
    const std::span<const double> epochs[] = {sa.epochs_s, sg.epochs_s};
    ClockOptions options[2];
    options[0].nominal_rate_hz = 12.5;
    options[1].nominal_rate_hz = 25;
    ClockFit fits[2];
    fitSharedClock(epochs, options, fits);
    IMUTRACE_COMPARE_NEAR(fits[0].period_s / fits[1].period_s, 2.0, 0, 1e-12);
    IMUTRACE_COMPARE_NEAR(periodErrorPpm(fits[1], sg), 0.0, 10.0, 0);
    IMUTRACE_COMPARE_NEAR(fits[1].offset_epoch_s - fits[0].offset_epoch_s, -0.33, 1e-3, 0);
    // 8¼ gyroscope periods apart: not on common ticks, and said so.
    QVERIFY(!fits[1].on_shared_ticks);
    IMUTRACE_COMPARE_NEAR(std::abs(fits[1].tick_offset_s), 0.01, 1e-3, 0);
  }

  // The bounds, over families of one-minute streams (bench_clock prints the figures).
  void exactGridsWithLossUpTo30PercentKeepEveryDropAndTheRate() {
    for (const double loss : {0.0, 0.1, 0.2, 0.3}) {
      const test::ClockFamily family{.name = "grid", .loss_fraction = loss, .loss_run_max = 6, .drift_ppm_max = 0};
      const test::ClockFigures r = test::runFamily(family, 8);
      QVERIFY2(r.worst_rate_error <= 1e-6, test::describe(family, r).c_str());
      QVERIFY2(r.exact == r.gaps && r.invented == 0 && r.wrong_index == 0, test::describe(family, r).c_str());
      QVERIFY(loss == 0 || r.gaps > 100);
    }
  }

  void noisyStampsWithPacketsAndLossGiveTheRateAndEveryGapsLength_data() {
    QTest::addColumn<double>("noise_sigma_s");
    QTest::addColumn<double>("latency_max_s");
    QTest::addColumn<std::size_t>("packet");
    for (const std::size_t packet : {1, 2, 4}) {
      for (const double sigma : {0.5e-3, 2e-3})
        QTest::addRow("symmetric %.1f ms, packets of %zu", sigma * 1e3, packet) << sigma << 0.0 << packet;
    }
    QTest::addRow("latency 2-18 ms, packets of 2") << 0.0 << 0.018 << std::size_t{2};
    QTest::addRow("latency 2-18 ms, packets of 4") << 0.0 << 0.018 << std::size_t{4};
    QTest::addRow("latency 2-30 ms, packets of 4") << 0.0 << 0.030 << std::size_t{4};
  }
  void noisyStampsWithPacketsAndLossGiveTheRateAndEveryGapsLength() {
    QFETCH(double, noise_sigma_s);
    QFETCH(double, latency_max_s);
    QFETCH(std::size_t, packet);
    for (const double loss : {0.0, 0.1}) {
      const test::ClockFamily family{.name = QTest::currentDataTag(),
                                     .packet = packet,
                                     .latency_max_s = latency_max_s,
                                     .latency_min_s = latency_max_s > 0 ? 0.002 : 0.0,
                                     .noise_sigma_s = noise_sigma_s,
                                     .loss_fraction = loss,
                                     .loss_run_max = 3};
      const test::ClockFigures r = test::runFamily(family, 6);
      const std::string what = test::describe(family, r);
      QVERIFY2(r.worst_rate_error <= 20e-6, what.c_str());
      QVERIFY2(r.lengthShare() >= 0.99, what.c_str());
      QVERIFY2(r.invented == 0, what.c_str());
    }
  }

  void beyondTheBoundsTheWrongGapsAreMarkedAmbiguous() {
    // σ 5 ms at 10 ms: a gap's length is often not in the epochs. More gaps are marked than
    // are wrong, and few wrong ones go unmarked, so the timing report can say so.
    const test::ClockFamily family{
        .name = "symmetric 5 ms", .noise_sigma_s = 5e-3, .loss_fraction = 0.05, .loss_run_max = 3};
    const test::ClockFigures r = test::runFamily(family, 4);
    const std::size_t wrong = r.gaps - r.length_right;
    QVERIFY2(wrong > 0 && r.ambiguous > wrong, test::describe(family, r).c_str());
    QVERIFY2(r.wrong_unflagged * 20 < r.gaps, test::describe(family, r).c_str());
  }

  void accelerometerAndGyroscopeOfOneChipSitOnTheSameTicks() {
    // One oscillator, both at 100 Hz, sampled together; each stream loses its own packets and
    // is stamped with its own latency.
    for (unsigned seed = 1; seed <= 5; ++seed) {
      StampingSpec a, g;
      a.drift_ppm = g.drift_ppm = 140;
      a.samples = g.samples = 6000;
      a.burst = g.burst = 4;
      a.latency_min_s = g.latency_min_s = 0.002;
      a.latency_max_s = g.latency_max_s = 0.018;
      a.loss_fraction = g.loss_fraction = 0.02;
      a.seed = seed, g.seed = seed + 100;
      const auto sa = stampEpochs(a), sg = stampEpochs(g);
      const std::span<const double> epochs[] = {sa.epochs_s, sg.epochs_s};
      const ClockOptions options[2] = {{.nominal_rate_hz = 100}, {.nominal_rate_hz = 100}};
      ClockFit fits[2];
      fitSharedClock(epochs, options, fits);
      QVERIFY(fits[0].on_shared_ticks && fits[1].on_shared_ticks);
      QVERIFY(std::abs(fits[1].tick_offset_s) < 0.002);
      // Samples of the same true instant get the same time (the clock index × one period).
      IMUTRACE_COMPARE_NEAR(fits[1].offset_epoch_s - fits[0].offset_epoch_s, 0.0, 1e-9, 0);
      QCOMPARE(fits[0].period_s, fits[1].period_s);
      QVERIFY(fits[0].sampleIndices(sa.epochs_s.size()) == sa.clock_index);
      QVERIFY(fits[1].sampleIndices(sg.epochs_s.size()) == sg.clock_index);
    }
  }

  void tinyStreamsDoNotBreakIt() {
    const std::vector<double> none, one{5.0}, two{5.0, 5.01};
    QVERIFY(!fitClock(none, {}).fitted);
    QVERIFY(!fitClock(one, {}).fitted);
    const ClockFit f = fitClock(two, {});
    QVERIFY(f.fitted);
    IMUTRACE_COMPARE_NEAR(f.period_s, 0.01, 1e-12, 0);
    const std::vector<double> same{5.0, 5.0, 5.0};
    QVERIFY(!fitClock(same, {}).fitted);
  }

  void backwardJumpsBeyondTheToleranceAreFound() {
    const std::vector<double> e{1.0, 1.01, 1.02, 1.015, 1.04, 0.5, 1.06};
    QCOMPARE(firstBackwardJump(e, 0.1).value_or(0), std::size_t{5});
    QVERIFY(!firstBackwardJump(std::vector<double>{1.0, 1.01, 1.005, 1.02}, 0.1));
    // Small steps back (reordered stamps) are counted, and the clock is fitted through them.
    std::vector<double> reordered;
    for (int i = 0; i < 400; ++i) reordered.push_back(100.0 + 0.01 * i);
    std::swap(reordered[100], reordered[101]);
    std::swap(reordered[300], reordered[301]);
    const ClockFit f = fitClock(reordered, {.nominal_rate_hz = 100});
    QCOMPARE(f.backward_steps, std::size_t{2});
    QCOMPARE(f.dropped, std::size_t{0});
    IMUTRACE_COMPARE_NEAR(f.period_s, 0.01, 1e-7, 0);
  }
};

QTEST_GUILESS_MAIN(TestClockModel)
#include "test_clock_model.moc"
