#pragma once
/// \file clock_model.hpp
/// Clock model of a sensor stream.
///
/// A sensor samples on its own oscillator: sample n is taken at epoch offset + n·period. The
/// logged epochs are noisy observations of those instants, in one of three ways:
/// - **grid**: the epochs sit on the clock up to their rounding (the board's own time stamps,
///   MetaBase's logging mode, a logger's nanosecond stamps);
/// - **latency**: stamped on arrival over Bluetooth, late and never early, often several samples
///   of one packet with one epoch: the clock runs along the lower envelope of the epochs;
/// - **symmetric**: software time stamps with noise on both sides: the clock runs through their
///   centre.
/// Lost samples (often whole packets) leave gaps of whole periods. A fourth kind, a host's times
/// of reading the sensor's buffer (ClockFit::read_in_bursts), is latency without losses.
///
/// The fit gives every sample its index n on the clock, counting the samples dropped before it,
/// and fits offset and period to (n, epoch). The indices are the most likely ones given the
/// epochs (a Viterbi path over the number of samples missing so far, which can only grow, with
/// the residuals' own distribution learnt from the data and a cost per gap), on a line that is
/// refined as the path grows over the recording; the period is the slope fitted through all
/// of them, and over recordings of minutes the clock's slow wander against the epochs' time base
/// is followed too (a phone's clock against the board's oscillator). Which of the three kinds the epochs are is read
/// off the residuals (a hard floor is latency) and decides where the offset goes (the envelope or the centre). A gap
/// whose length the epochs do not settle (another length is less than a hundred times less likely) is marked ambiguous.
/// Streams of one chip share an oscillator: their periods keep the ratio of their nominal rates and are fitted jointly
/// (fitSharedClock); when their samples sit on the same ticks they are placed on them exactly.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace imutrace {

/// A run of samples missing before sample `before_sample`.
struct ClockDrop {
  std::size_t before_sample = 0;  ///< index (in the stream) of the first sample after the gap
  std::int64_t missing = 0;       ///< whole periods lost
  bool ambiguous = false;         ///< a length one sample longer or shorter is not 100 times less likely
};

/// How the epochs relate to the true sample instants (see the file comment).
enum class TimestampNoise { Grid, Latency, Symmetric };

/// "grid", "latency", "symmetric".
[[nodiscard]] std::string_view timestampNoiseName(TimestampNoise noise);

struct ClockFit {
  bool fitted = false;               ///< false for streams of fewer than two distinct epochs
  double nominal_period_s = 0;       ///< 1 / nominal rate; the robust first estimate when unknown
  double period_s = 0;               ///< fitted sample period
  double offset_epoch_s = 0;         ///< fitted epoch of clock index 0 (the first sample)
  double drift_ppm = 0;              ///< (period / nominal period − 1)·1e6; 0 without a nominal rate
  double jitter_rms_s = 0;           ///< RMS of the epoch residuals about the fitted clock
  double max_gap_s = 0;              ///< longest interval between consecutive kept samples
  std::size_t dropped = 0;           ///< samples missing in all gaps together
  std::size_t ambiguous_gaps = 0;    ///< gaps whose length the epochs do not settle
  std::size_t duplicate_epochs = 0;  ///< samples whose epoch equals the previous one
  std::size_t backward_steps = 0;    ///< samples whose epoch is earlier than the previous one
  std::vector<ClockDrop> drops;      ///< in stream order; they define every sample's clock index

  TimestampNoise noise = TimestampNoise::Grid;
  /// The epochs are the times a host read the sensor's buffer, sample after sample (a logger
  /// polling an MPU6050's FIFO: steps of 1–2 ms between reads tens of ms apart): the period is the
  /// mean step, the clock runs along the lower envelope, and no sample is taken as lost (a loss
  /// there looks like a stall of the host).
  bool read_in_bursts = false;
  /// Grid and symmetric: the robust σ of the residuals; latency: the spread of the latency
  /// (its 10th to 90th percentile).
  double noise_scale_s = 0;
  /// Uncertainty of offset_epoch_s as the epoch of the true sample instants: the centre's
  /// standard error, or for latency the softness of the envelope (its 1st to 5th percentile).
  /// A latency every sample shares (the shortest a packet takes) cannot be seen in the epochs.
  double offset_sigma_s = 0;

  /// For a stream fitted with others of its chip: where its samples sit relative to the group's
  /// first stream, modulo the finer of their periods, as measured (before any move), and whether
  /// they were then put on the same ticks (within a quarter of that period).
  double tick_offset_s = 0;
  bool on_shared_ticks = false;

  /// The clock's slow wander against the epochs' time base, for streams of a few minutes or
  /// more: its values every `wander_knot` clock indices from 0, linear between; empty when none
  /// was fitted.
  std::vector<double> wander_s;
  double wander_knot = 0;

  /// The epoch of clock index k: offset + k · period + the wander there.
  [[nodiscard]] double epochOf(double k) const;
  /// Clock index of every one of `samples` samples: its position plus the samples dropped before it.
  [[nodiscard]] std::vector<std::int64_t> sampleIndices(std::size_t samples) const;
  [[nodiscard]] double rate_hz() const { return period_s > 0 ? 1.0 / period_s : 0.0; }
};

struct ClockOptions {
  double nominal_rate_hz = 0;  ///< from the file name; 0 = estimate from the data
};

/// Fits the clock of one stream. `epochs_s` in any time base, in file order.
[[nodiscard]] ClockFit fitClock(std::span<const double> epochs_s, const ClockOptions& options);

/// Fits streams that share an oscillator (see clockGroup in sensor.hpp): each keeps its own
/// indices, their periods share one scale relative to their nominal rates, and streams whose
/// samples fall on the same ticks share them. Streams without a nominal rate are fitted on
/// their own. `fits[i]` receives the fit of `epochs_s[i]`.
void fitSharedClock(std::span<const std::span<const double>> epochs_s, std::span<const ClockOptions> options,
                    std::span<ClockFit> fits);

/// The first sample whose epoch is earlier than the latest epoch before it by more than
/// `tolerance_s`; such a stream is refused rather than fitted.
[[nodiscard]] std::optional<std::size_t> firstBackwardJump(std::span<const double> epochs_s, double tolerance_s);

}  // namespace imutrace
