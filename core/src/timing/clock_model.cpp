#include "imutrace/timing/clock_model.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "../statistics.hpp"

namespace imutrace {
namespace {

/// Values sampled where a median is only a scale or a first guess: enough, and cheap.
constexpr std::size_t kMedianSamples = 1 << 16;

/// Samples (or packets) in a window of `window_s`, at least 16.
std::size_t windowLength(double window_s, double spacing_s) {
  return std::max<std::size_t>(16, static_cast<std::size_t>(std::ceil(window_s / spacing_s)));
}

/// Median of (e[i+lag] - e[i]) / lag: robust to bursts (they average out over the lag) and to
/// drops (they inflate only the few windows that contain one).
double robustPeriod(std::span<const double> e) {
  const std::size_t n = e.size();
  const std::size_t lag = std::clamp<std::size_t>(n / 20, 1, 200);
  const std::size_t stride = std::max<std::size_t>(1, (n - lag) / kMedianSamples);
  std::vector<double> steps;
  for (std::size_t i = 0; i + lag < n; i += stride) steps.push_back((e[i + lag] - e[i]) / static_cast<double>(lag));
  return detail::median(std::move(steps));
}

/// Refines a period guess from the slope of the lower envelope: the minimum of e - j·T over
/// consecutive windows moves by (true period - T) per sample, except across a drop, which the
/// median of the window-to-window slopes ignores.
double refinePeriod(std::span<const double> e, double period, double window_s) {
  for (int iteration = 0; iteration < 2; ++iteration) {
    const std::size_t length = windowLength(window_s, period);
    if (e.size() < 3 * length) return period;
    std::vector<double> minima;
    for (std::size_t start = 0; start + length <= e.size(); start += length) {
      double m = std::numeric_limits<double>::infinity();
      for (std::size_t j = start; j < start + length; ++j)
        m = std::min(m, (e[j] - e[0]) - static_cast<double>(j) * period);
      minima.push_back(m);
    }
    std::vector<double> slopes;
    for (std::size_t k = 1; k < minima.size(); ++k) {
      slopes.push_back((minima[k] - minima[k - 1]) / static_cast<double>(length));
    }
    period += detail::median(std::move(slopes));
  }
  return period;
}

/// Least-squares change point of `values` (relative to `level`): before it the values sit at
/// `level`, from it on at their own mean. Sums are of values minus `level`, so they stay small.
std::size_t changePoint(std::span<const double> values, double level) {
  const std::size_t count = values.size();
  std::vector<double> sum(count + 1, 0.0), sum_sq(count + 1, 0.0);
  for (std::size_t q = 0; q < count; ++q) {
    const double d = values[q] - level;
    sum[q + 1] = sum[q] + d;
    sum_sq[q + 1] = sum_sq[q] + d * d;
  }
  double best_cost = std::numeric_limits<double>::infinity();
  std::size_t best = 0;
  for (std::size_t c = 0; c < count; ++c) {
    const double post_sum = sum[count] - sum[c];
    const double cost = sum_sq[count] - post_sum * post_sum / static_cast<double>(count - c);
    if (cost < best_cost) best_cost = cost, best = c;
  }
  return best;
}

/// The drops in `e` for a period guess T.
///
/// Samples that share an epoch came in one packet; each packet is represented by its last
/// sample, whose offset o = e - j·T (j its position in the file) is the packet's latency plus
/// T times the samples dropped so far. Without drops o is stationary; a drop of m samples raises
/// it by m·T for good. The scan compares the mean offset of the next `window` packets with the
/// mean of the last `window` (already corrected); where they differ by a quarter period, a
/// change-point fit over the window ahead locates the step (least squares, the level before it
/// known) and the minima of equally many packets before and after it measure it in whole
/// periods (latency is one-sided, so the lowest offsets are the clock). A step of less than
/// one period is a false alarm and the scan moves on. `offset` is a workspace.
std::vector<ClockDrop> findDrops(std::span<const double> e, double period, double window_s,
                                 std::vector<double>& offset) {
  const std::size_t n = e.size();
  std::vector<std::size_t> packet_start;  // left empty when every sample has its own epoch
  for (std::size_t j = 1; j < n; ++j) {
    if (e[j] == e[j - 1]) {
      packet_start.push_back(0);
      for (std::size_t k = 1; k < n; ++k)
        if (e[k] != e[k - 1]) packet_start.push_back(k);
      break;
    }
  }
  const std::size_t packets = packet_start.empty() ? n : packet_start.size();
  const auto firstSample = [&](std::size_t p) { return packet_start.empty() ? p : packet_start[p]; };
  const auto lastSample = [&](std::size_t p) { return p + 1 < packets ? firstSample(p + 1) - 1 : n - 1; };
  const std::size_t window = windowLength(window_s, period * static_cast<double>(n) / static_cast<double>(packets));
  offset.resize(packets);
  for (std::size_t p = 0; p < packets; ++p) {
    const std::size_t j = lastSample(p);
    offset[p] = (e[j] - e[0]) - static_cast<double>(j) * period;
  }

  // Running sum of the uncorrected offsets over [ahead_begin, ahead_end); both only advance.
  std::size_t ahead_begin = 0, ahead_end = 0;
  double ahead_sum = 0;
  const auto aheadMean = [&](std::size_t p) {
    const std::size_t end = std::min(packets, p + window);
    for (; ahead_end < end; ++ahead_end) ahead_sum += offset[ahead_end];
    for (; ahead_begin < p; ++ahead_begin) ahead_sum -= offset[ahead_begin];
    return ahead_sum / static_cast<double>(ahead_end - ahead_begin);
  };
  std::deque<double> behind;  // corrected offsets of the last `window` packets
  double behind_sum = 0;
  const auto pushBehind = [&](double corrected) {
    behind.push_back(corrected);
    behind_sum += corrected;
    if (behind.size() > window) behind_sum -= behind.front(), behind.pop_front();
  };

  std::vector<ClockDrop> drops;
  std::int64_t missing = 0;
  std::size_t quiet_until = 1;  // after a false alarm, no new alarm before this packet
  pushBehind(offset[0]);
  for (std::size_t p = 1; p < packets; ++p) {
    const double shift = static_cast<double>(missing) * period;
    const double level = behind_sum / static_cast<double>(behind.size());
    if (p >= quiet_until && aheadMean(p) - shift - level > 0.25 * period) {
      const std::size_t end = std::min(packets, p + window);
      const std::size_t best = p + changePoint(std::span(offset).subspan(p, end - p), shift + level);
      // Equally many packets before and after the change point; those before p are corrected.
      const std::size_t probe_end = std::min(packets, best + window);
      double post_min = std::numeric_limits<double>::infinity(), pre_min = post_min, pre_max = -post_min;
      for (std::size_t q = best; q < probe_end; ++q) post_min = std::min(post_min, offset[q] - shift);
      for (std::size_t q = best > window ? best - window : 0; q < best; ++q) {
        const double corrected = q < p ? behind[behind.size() - (p - q)] : offset[q] - shift;
        pre_min = std::min(pre_min, corrected);
        pre_max = std::max(pre_max, corrected);
      }
      // Near the end fewer packets follow: then only a step beyond what latency did before counts.
      const bool enough_evidence =
          probe_end - best >= window || post_min - pre_min > (pre_max - pre_min) + 0.5 * period;
      const std::int64_t step = enough_evidence ? std::llround((post_min - pre_min) / period) : 0;
      if (step >= 1) {
        for (; p < best; ++p) pushBehind(offset[p] - shift);
        missing += step;
        drops.push_back({firstSample(best), step});
      } else {
        quiet_until = p + std::max<std::size_t>(1, window / 2);
      }
    }
    pushBehind(offset[p] - static_cast<double>(missing) * period);
  }
  return drops;
}

/// Calls f(i, k) for every `stride`-th sample i with its clock index k, given the drops.
template <typename F>
void forEachIndex(std::size_t n, const std::vector<ClockDrop>& drops, F&& f, std::size_t stride = 1) {
  std::int64_t missing = 0;
  auto next = drops.begin();
  for (std::size_t i = 0; i < n; i += stride) {
    for (; next != drops.end() && next->before_sample <= i; ++next) missing += next->missing;
    f(i, static_cast<std::int64_t>(i) + missing);
  }
}

bool sameDrops(const std::vector<ClockDrop>& a, const std::vector<ClockDrop>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const ClockDrop& x, const ClockDrop& y) {
    return x.before_sample == y.before_sample && x.missing == y.missing;
  });
}

struct GroupMember {
  std::span<const double> epochs;
  double unit_period = 0;  ///< regressor scale: nominal period (or the robust estimate)
  double guess_period = 0;
  std::vector<ClockDrop> drops;
  double offset_rel = 0;  ///< fitted epoch of index 0, relative to epochs[0]
};

/// Robust joint line fit e - e0 = b_m + c · index · unit_period_m; returns c. Huber IRLS: the
/// weights follow from the residuals of the previous iteration and are recomputed on the fly,
/// the scale from the median absolute residual of an evenly spread subsample. Sums are of
/// values taken relative to each member's middle sample, so one pass gives the moments.
double fitLines(std::vector<GroupMember>& members) {
  double c = 1.0;
  double huber = 0;  // 0: ordinary least squares in the first iteration
  std::vector<double> sampled;
  for (int iteration = 0; iteration < 3; ++iteration) {
    const double previous_c = c;
    double sxy = 0, sxx = 0;
    std::vector<double> mean_u, mean_e;  // per member, relative to its middle sample
    for (const GroupMember& m : members) {
      const std::span<const double> e = m.epochs;
      const std::size_t mid = e.size() / 2;
      const double u_mid = static_cast<double>(static_cast<std::int64_t>(mid)) * m.unit_period;
      const double e_mid = e[mid] - e[0];
      const double previous_offset = m.offset_rel;
      double sw = 0, su = 0, se = 0, suu = 0, sue = 0;
      forEachIndex(e.size(), m.drops, [&](std::size_t i, std::int64_t k) {
        const double u = static_cast<double>(k) * m.unit_period;
        const double y = e[i] - e[0];
        const double r = std::abs(y - (previous_offset + previous_c * u));
        const double w = (huber <= 0 || r <= huber) ? 1.0 : huber / r;
        const double du = u - u_mid, dy = y - e_mid;
        sw += w, su += w * du, se += w * dy, suu += w * du * du, sue += w * du * dy;
      });
      mean_u.push_back(su / sw);
      mean_e.push_back(se / sw);
      sxx += suu - su * su / sw;
      sxy += sue - su * se / sw;
    }
    c = sxx > 0 ? sxy / sxx : 1.0;
    sampled.clear();
    for (std::size_t g = 0; g < members.size(); ++g) {
      GroupMember& m = members[g];
      const std::span<const double> e = m.epochs;
      const std::size_t mid = e.size() / 2;
      m.offset_rel = (e[mid] - e[0]) + mean_e[g] - c * (static_cast<double>(mid) * m.unit_period + mean_u[g]);
      const std::size_t stride = std::max<std::size_t>(1, e.size() / kMedianSamples);
      forEachIndex(
          e.size(), m.drops,
          [&](std::size_t i, std::int64_t k) {
            sampled.push_back(std::abs((e[i] - e[0]) - (m.offset_rel + c * static_cast<double>(k) * m.unit_period)));
          },
          stride);
    }
    huber = 1.345 * 1.4826 * detail::median(sampled);
  }
  return c;
}

ClockFit summarise(GroupMember& m, double period, double nominal_period, bool has_nominal) {
  ClockFit fit;
  const std::span<const double> e = m.epochs;
  fit.fitted = true;
  fit.nominal_period_s = nominal_period;
  fit.period_s = period;
  fit.offset_epoch_s = e[0] + m.offset_rel;
  fit.drift_ppm = has_nominal ? (period / nominal_period - 1.0) * 1e6 : 0.0;
  double sum_sq = 0;
  forEachIndex(e.size(), m.drops, [&](std::size_t i, std::int64_t k) {
    const double r = (e[i] - e[0]) - (m.offset_rel + static_cast<double>(k) * period);
    sum_sq += r * r;
    if (i > 0 && e[i] == e[i - 1]) ++fit.duplicate_epochs;
    if (i > 0 && e[i] < e[i - 1]) ++fit.backward_steps;
  });
  fit.jitter_rms_s = std::sqrt(sum_sq / static_cast<double>(e.size()));
  constexpr double kRoundingJitter_s = 1e-3;  // whole-millisecond stamps alone: 0.29 ms RMS
  if (fit.duplicate_epochs * 100 > e.size() || fit.jitter_rms_s > kRoundingJitter_s) {
    // Packets arrive late, never early: the clock runs along the lower envelope of the epochs,
    // not through their middle (the least-squares line is late by the mean latency). Streams
    // of one sample per packet have latency too, only no bursts: without this, the
    // magnetometer's times would be ~10 ms later than the accelerometer's on a MetaWear.
    std::vector<double> residuals;
    const std::size_t stride = std::max<std::size_t>(1, e.size() / kMedianSamples);
    forEachIndex(
        e.size(), m.drops,
        [&](std::size_t i, std::int64_t k) {
          residuals.push_back((e[i] - e[0]) - (m.offset_rel + static_cast<double>(k) * period));
        },
        stride);
    const auto low = residuals.begin() + static_cast<std::ptrdiff_t>(residuals.size() / 50);
    std::nth_element(residuals.begin(), low, residuals.end());
    fit.offset_epoch_s += *low;
  }
  std::int64_t longest = 0;
  for (const ClockDrop& d : m.drops) {
    fit.dropped += static_cast<std::size_t>(d.missing);
    longest = std::max(longest, d.missing);
  }
  fit.max_gap_s = static_cast<double>(longest + 1) * period;
  fit.drops = std::move(m.drops);
  return fit;
}

ClockFit trivialFit(std::span<const double> e, double nominal_period) {
  ClockFit fit;
  fit.nominal_period_s = nominal_period;
  fit.period_s = nominal_period;
  fit.offset_epoch_s = e.empty() ? 0.0 : e[0];
  return fit;
}

/// Alternates drop finding and the joint line fit until the drops settle.
std::vector<double> fitGroup(std::vector<GroupMember>& members, double window_s) {
  double c = 1.0;
  std::vector<double> workspace;
  for (int round = 0; round < 4; ++round) {
    bool changed = round == 0;
    for (auto& m : members) {
      const double period = round == 0 ? refinePeriod(m.epochs, m.guess_period, window_s) : c * m.unit_period;
      auto drops = findDrops(m.epochs, period, window_s, workspace);
      changed = changed || !sameDrops(drops, m.drops);
      m.drops = std::move(drops);
    }
    if (!changed) break;
    c = fitLines(members);
  }
  std::vector<double> periods;
  for (const auto& m : members) periods.push_back(c * m.unit_period);
  return periods;
}

}  // namespace

std::vector<std::int64_t> ClockFit::sampleIndices(std::size_t samples) const {
  std::vector<std::int64_t> index(samples);
  forEachIndex(samples, drops, [&](std::size_t i, std::int64_t k) { index[i] = k; });
  return index;
}

ClockFit fitClock(std::span<const double> epochs_s, const ClockOptions& options) {
  const std::span<const double> e[] = {epochs_s};
  ClockFit fit;
  fitSharedClock(e, std::span(&options, 1), std::span(&fit, 1));
  return fit;
}

void fitSharedClock(std::span<const std::span<const double>> epochs_s, std::span<const ClockOptions> options,
                    std::span<ClockFit> fits) {
  std::vector<GroupMember> shared;
  std::vector<std::size_t> shared_ids;
  std::vector<double> nominal_periods(epochs_s.size());
  for (std::size_t s = 0; s < epochs_s.size(); ++s) {
    const auto e = epochs_s[s];
    const bool has_nominal = options[s].nominal_rate_hz > 0;
    const double estimate = e.size() >= 2 ? robustPeriod(e) : 0.0;
    const double nominal = has_nominal ? 1.0 / options[s].nominal_rate_hz : estimate;
    nominal_periods[s] = nominal;
    // A file name can state a rate the device did not deliver; then the data win as first guess.
    const double guess = (estimate > 0 && std::abs(estimate / nominal - 1.0) > 0.02) ? estimate : nominal;
    if (e.size() < 2 || guess <= 0) {
      fits[s] = trivialFit(e, nominal);
      continue;
    }
    GroupMember m{e, nominal, guess, {}, 0};
    if (has_nominal) {
      shared.push_back(std::move(m));
      shared_ids.push_back(s);
      continue;
    }
    std::vector<GroupMember> alone;
    alone.push_back(std::move(m));
    const double period = fitGroup(alone, options[s].envelope_window_s).front();
    fits[s] = summarise(alone.front(), period, nominal, false);
  }
  if (shared.empty()) return;
  const std::vector<double> periods = fitGroup(shared, options[shared_ids.front()].envelope_window_s);
  for (std::size_t g = 0; g < shared.size(); ++g) {
    fits[shared_ids[g]] = summarise(shared[g], periods[g], nominal_periods[shared_ids[g]], true);
  }
}

std::optional<std::size_t> firstBackwardJump(std::span<const double> epochs_s, double tolerance_s) {
  double latest = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < epochs_s.size(); ++i) {
    if (epochs_s[i] < latest - tolerance_s) return i;
    latest = std::max(latest, epochs_s[i]);
  }
  return std::nullopt;
}

}  // namespace imutrace
