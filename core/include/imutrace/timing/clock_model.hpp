#pragma once
/// \file clock_model.hpp
/// Clock model of a sensor stream.
///
/// A sensor samples on its own oscillator: sample n is taken at epoch offset + n·period. The
/// logged epochs are noisy observations of those instants: MetaBase rounds them to whole
/// milliseconds, Bluetooth delivers samples in bursts (several share one epoch, always late,
/// never early), and lost packets remove whole runs of samples. Integrating over raw epoch
/// differences therefore adds errors of centimetres to metres.
///
/// The fit (a) gives every sample its index n on the clock, counting the samples that were
/// dropped, from the lower envelope of the epochs (bursts are only ever late, so the envelope is
/// the clock), and (b) fits offset and period to (n, epoch) by robust least squares. Steps (a) and
/// (b) alternate until the indices settle. For streams delivered in bursts, or with more jitter
/// than millisecond rounding gives, the offset then moves to the lower envelope (the 2nd
/// percentile of the residuals): stamps are late, never early, so the least-squares line would be
/// late by the mean latency. Streams of one chip share an
/// oscillator: their periods keep the ratio of their nominal rates and are fitted jointly
/// (fitSharedClock).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace imutrace {

/// A run of samples missing before sample `before_sample`.
struct ClockDrop {
  std::size_t before_sample = 0;  ///< index (in the stream) of the first sample after the gap
  std::int64_t missing = 0;       ///< whole periods lost
};

struct ClockFit {
  bool fitted = false;               ///< false for streams of fewer than two samples
  double nominal_period_s = 0;       ///< 1 / nominal rate; the robust first estimate when unknown
  double period_s = 0;               ///< fitted sample period
  double offset_epoch_s = 0;         ///< fitted epoch of clock index 0 (the first sample)
  double drift_ppm = 0;              ///< (period / nominal period − 1)·1e6; 0 without a nominal rate
  double jitter_rms_s = 0;           ///< RMS of the epoch residuals about the fitted clock
  double max_gap_s = 0;              ///< longest interval between consecutive kept samples
  std::size_t dropped = 0;           ///< samples missing in all gaps together
  std::size_t duplicate_epochs = 0;  ///< samples whose epoch equals the previous one
  std::size_t backward_steps = 0;    ///< samples whose epoch is earlier than the previous one
  std::vector<ClockDrop> drops;      ///< in stream order; they define every sample's clock index

  /// Clock index of every one of `samples` samples: its position plus the samples dropped before it.
  [[nodiscard]] std::vector<std::int64_t> sampleIndices(std::size_t samples) const;
  [[nodiscard]] double rate_hz() const { return period_s > 0 ? 1.0 / period_s : 0.0; }
};

struct ClockOptions {
  double nominal_rate_hz = 0;  ///< from the file name; 0 = estimate from the data
  /// How far ahead the lower envelope looks: longer than the longest burst, shorter than the
  /// time over which the clock drifts by a fraction of a period.
  double envelope_window_s = 2.0;
};

/// Fits the clock of one stream. `epochs_s` in any time base, in file order.
[[nodiscard]] ClockFit fitClock(std::span<const double> epochs_s, const ClockOptions& options);

/// Fits streams that share an oscillator (see clockGroup in sensor.hpp): each keeps its own
/// offset and indices, their periods share one scale relative to their nominal rates. Streams
/// without a nominal rate are fitted on their own. `fits[i]` receives the fit of `epochs_s[i]`.
void fitSharedClock(std::span<const std::span<const double>> epochs_s, std::span<const ClockOptions> options,
                    std::span<ClockFit> fits);

/// The first sample whose epoch is earlier than the latest epoch before it by more than
/// `tolerance_s`; such a stream is refused rather than fitted.
[[nodiscard]] std::optional<std::size_t> firstBackwardJump(std::span<const double> epochs_s, double tolerance_s);

}  // namespace imutrace
