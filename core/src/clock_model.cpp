#include "imutrace/clock_model.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>

namespace imutrace {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

/// Median of (e[i+lag] - e[i]) / lag: robust to bursts (they average out over the lag) and to
/// drops (they inflate only the few windows that contain one).
double robustPeriod(std::span<const double> e) {
  const std::size_t n = e.size();
  const std::size_t lag = std::clamp<std::size_t>(n / 20, 1, 200);
  std::vector<double> steps;
  steps.reserve(n - lag);
  for (std::size_t i = 0; i + lag < n; ++i) steps.push_back((e[i + lag] - e[i]) / static_cast<double>(lag));
  return median(std::move(steps));
}

/// Samples (or packets) in a window of `window_s`, at least 16.
std::size_t windowLength(double window_s, double spacing_s) {
  return std::max<std::size_t>(16, static_cast<std::size_t>(std::ceil(window_s / spacing_s)));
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
      for (std::size_t j = start; j < start + length; ++j) m = std::min(m, (e[j] - e[0]) - static_cast<double>(j) * period);
      minima.push_back(m);
    }
    std::vector<double> slopes;
    for (std::size_t k = 1; k < minima.size(); ++k) slopes.push_back((minima[k] - minima[k - 1]) / static_cast<double>(length));
    period += median(std::move(slopes));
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

/// Clock indices for a period guess T.
///
/// Samples that share an epoch came in one packet; each packet is represented by its last
/// sample, whose offset o = e - j·T (j its position in the file) is the packet's latency plus
/// T times the samples dropped so far. Without drops o is stationary; a drop of m samples raises
/// it by m·T for good. The scan compares the mean offset of the next `window` packets with the
/// mean of the last `window` (already corrected); where they differ by a quarter period, a
/// change-point fit over the window ahead locates the step (least squares, the level before it
/// known) and the minima of equally many packets before and after it measure it in whole
/// periods. A step of less than one period is a false alarm and the scan moves on.
std::vector<std::int64_t> assignIndices(std::span<const double> e, double period, double window_s) {
  const std::size_t n = e.size();
  std::vector<std::size_t> last_of_packet;  // file position of each packet's last sample
  for (std::size_t j = 1; j <= n; ++j)
    if (j == n || e[j] != e[j - 1]) last_of_packet.push_back(j - 1);
  const std::size_t packets = last_of_packet.size();
  const double samples_per_packet = static_cast<double>(n) / static_cast<double>(packets);
  const std::size_t window = windowLength(window_s, period * samples_per_packet);
  std::vector<double> offset(packets);  // o, relative to e[0]
  for (std::size_t p = 0; p < packets; ++p) {
    const std::size_t j = last_of_packet[p];
    offset[p] = (e[j] - e[0]) - static_cast<double>(j) * period;
  }
  std::vector<double> prefix(packets + 1, 0.0);  // prefix sums of the uncorrected offsets
  for (std::size_t p = 0; p < packets; ++p) prefix[p + 1] = prefix[p] + offset[p];

  std::vector<std::int64_t> missing_before(packets, 0);  // per packet
  std::int64_t missing = 0;
  std::deque<double> behind;  // corrected offsets of the last `window` packets
  double behind_sum = 0;
  const auto pushBehind = [&](double corrected) {
    behind.push_back(corrected);
    behind_sum += corrected;
    if (behind.size() > window) behind_sum -= behind.front(), behind.pop_front();
  };
  std::size_t quiet_until = 0;  // after a false alarm, no new alarm before this packet
  for (std::size_t p = 0; p < packets; ++p) {
    if (p > 0 && p >= quiet_until) {
      const std::size_t end = std::min(packets, p + window);
      const double shift = static_cast<double>(missing) * period;
      const double ahead_mean = (prefix[end] - prefix[p]) / static_cast<double>(end - p) - shift;
      const double level = behind_sum / static_cast<double>(behind.size());
      if (ahead_mean - level > 0.25 * period) {
        const std::size_t best = changePoint(std::span(offset).subspan(p, end - p), shift + level) + p;
        // Latency is one-sided, so the lowest offsets are the clock: the step is measured between
        // the minima of equally many packets just before and just after the change point.
        const std::size_t probe = window;
        const std::size_t probe_end = std::min(packets, best + probe);
        double post_min = std::numeric_limits<double>::infinity(), pre_min = post_min;
        double pre_max = -post_min;
        for (std::size_t q = best; q < probe_end; ++q) post_min = std::min(post_min, offset[q] - shift);
        for (std::size_t q = best > probe ? best - probe : 0; q < best; ++q) {
          const double corrected = offset[q] - static_cast<double>(q < p ? missing_before[q] : missing) * period;
          pre_min = std::min(pre_min, corrected);
          pre_max = std::max(pre_max, corrected);
        }
        // Near the end fewer packets follow: then only a step beyond what latency did before counts.
        const bool enough_evidence =
            probe_end - best >= probe || post_min - pre_min > (pre_max - pre_min) + 0.5 * period;
        const std::int64_t step = enough_evidence && best > 0 ? std::llround((post_min - pre_min) / period) : 0;
        if (step >= 1) {
          // Packets from p up to the change point keep the current count.
          for (; p < best; ++p) {
            missing_before[p] = missing;
            pushBehind(offset[p] - shift);
          }
          missing += step;
        } else {
          quiet_until = p + std::max<std::size_t>(1, window / 2);
        }
      }
    }
    missing_before[p] = missing;
    pushBehind(offset[p] - static_cast<double>(missing) * period);
  }

  std::vector<std::int64_t> index(n);
  std::size_t p = 0;
  for (std::size_t j = 0; j < n; ++j) {
    index[j] = static_cast<std::int64_t>(j) + missing_before[p];
    if (j == last_of_packet[p]) ++p;
  }
  return index;
}

struct GroupMember {
  std::span<const double> epochs;
  double unit_period = 0;  ///< regressor scale: nominal period (or the robust estimate)
  double guess_period = 0;
  std::vector<std::int64_t> index;
  std::vector<double> weight;
  double offset_rel = 0;  ///< fitted epoch of index 0, relative to epochs[0]
};

/// Robust joint line fit e - e0 = b_m + c · index · unit_period_m (Huber IRLS); returns c.
double fitLines(std::vector<GroupMember>& members) {
  double c = 1.0;
  for (auto& m : members) m.weight.assign(m.epochs.size(), 1.0);
  for (int iteration = 0; iteration < 6; ++iteration) {
    double sxy = 0, sxx = 0;
    std::vector<double> mean_u(members.size()), mean_e(members.size());
    for (std::size_t g = 0; g < members.size(); ++g) {
      const auto& m = members[g];
      double sw = 0, su = 0, se = 0;
      for (std::size_t i = 0; i < m.epochs.size(); ++i) {
        const double u = static_cast<double>(m.index[i]) * m.unit_period;
        sw += m.weight[i];
        su += m.weight[i] * u;
        se += m.weight[i] * (m.epochs[i] - m.epochs[0]);
      }
      mean_u[g] = su / sw;
      mean_e[g] = se / sw;
      for (std::size_t i = 0; i < m.epochs.size(); ++i) {
        const double du = static_cast<double>(m.index[i]) * m.unit_period - mean_u[g];
        sxy += m.weight[i] * du * ((m.epochs[i] - m.epochs[0]) - mean_e[g]);
        sxx += m.weight[i] * du * du;
      }
    }
    c = sxx > 0 ? sxy / sxx : 1.0;
    std::vector<double> abs_residuals;
    for (std::size_t g = 0; g < members.size(); ++g) {
      auto& m = members[g];
      m.offset_rel = mean_e[g] - c * mean_u[g];
      for (std::size_t i = 0; i < m.epochs.size(); ++i) {
        const double fitted = m.offset_rel + c * static_cast<double>(m.index[i]) * m.unit_period;
        abs_residuals.push_back(std::abs((m.epochs[i] - m.epochs[0]) - fitted));
      }
    }
    const double sigma = 1.4826 * median(abs_residuals);
    const double huber = 1.345 * sigma;
    std::size_t k = 0;
    for (auto& m : members)
      for (double& w : m.weight) {
        const double r = abs_residuals[k++];
        w = (huber <= 0 || r <= huber) ? 1.0 : huber / r;
      }
  }
  return c;
}

ClockFit summarise(const GroupMember& m, double period, double nominal_period, bool has_nominal) {
  ClockFit fit;
  const std::span<const double> e = m.epochs;
  fit.fitted = true;
  fit.nominal_period_s = nominal_period;
  fit.period_s = period;
  fit.offset_epoch_s = e[0] + m.offset_rel;
  fit.drift_ppm = has_nominal ? (period / nominal_period - 1.0) * 1e6 : 0.0;
  fit.sample_index = m.index;
  double sum_sq = 0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double r = (e[i] - e[0]) - (m.offset_rel + static_cast<double>(m.index[i]) * period);
    sum_sq += r * r;
    if (i == 0) continue;
    const std::int64_t step = m.index[i] - m.index[i - 1];
    fit.max_gap_s = std::max(fit.max_gap_s, static_cast<double>(step) * period);
    if (step > 1) {
      fit.drops.push_back({i, step - 1});
      fit.dropped += static_cast<std::size_t>(step - 1);
    }
    if (e[i] == e[i - 1]) ++fit.duplicate_epochs;
    if (e[i] < e[i - 1]) ++fit.backward_steps;
  }
  fit.jitter_rms_s = std::sqrt(sum_sq / static_cast<double>(e.size()));
  return fit;
}

ClockFit trivialFit(std::span<const double> e, double nominal_period) {
  ClockFit fit;
  fit.nominal_period_s = nominal_period;
  fit.period_s = nominal_period;
  fit.offset_epoch_s = e.empty() ? 0.0 : e[0];
  fit.sample_index.assign(e.size(), 0);
  return fit;
}

/// Alternates index assignment and the joint line fit until the indices settle.
void fitGroup(std::vector<GroupMember>& members, double window_s, std::vector<double>& periods) {
  double c = 1.0;
  for (int round = 0; round < 4; ++round) {
    bool changed = false;
    for (auto& m : members) {
      const double period = round == 0 ? refinePeriod(m.epochs, m.guess_period, window_s) : c * m.unit_period;
      auto index = assignIndices(m.epochs, period, window_s);
      changed = changed || index != m.index;
      m.index = std::move(index);
    }
    if (!changed) break;
    c = fitLines(members);
  }
  periods.clear();
  for (const auto& m : members) periods.push_back(c * m.unit_period);
}

}  // namespace

ClockFit fitClock(std::span<const double> epochs_s, const ClockOptions& options) {
  const std::span<const double> e[] = {epochs_s};
  ClockFit fit;
  fitSharedClock(e, std::span(&options, 1), std::span(&fit, 1));
  return fit;
}

void fitSharedClock(std::span<const std::span<const double>> epochs_s,
                    std::span<const ClockOptions> options, std::span<ClockFit> fits) {
  struct Prepared {
    double nominal_period = 0;
    double guess = 0;
    bool has_nominal = false;
  };
  std::vector<Prepared> prepared(epochs_s.size());
  std::vector<GroupMember> shared;
  std::vector<std::size_t> shared_ids;
  for (std::size_t s = 0; s < epochs_s.size(); ++s) {
    const auto e = epochs_s[s];
    Prepared& p = prepared[s];
    p.has_nominal = options[s].nominal_rate_hz > 0;
    const double estimate = e.size() >= 2 ? robustPeriod(e) : 0.0;
    p.nominal_period = p.has_nominal ? 1.0 / options[s].nominal_rate_hz : estimate;
    // A file name can state a rate the device did not deliver; then the data win as first guess.
    p.guess = (estimate > 0 && std::abs(estimate / p.nominal_period - 1.0) > 0.02) ? estimate : p.nominal_period;
    if (e.size() < 2 || p.guess <= 0) {
      fits[s] = trivialFit(e, p.nominal_period);
      continue;
    }
    GroupMember m{e, p.nominal_period, p.guess, {}, {}, 0};
    if (p.has_nominal) {
      shared.push_back(std::move(m));
      shared_ids.push_back(s);
    } else {
      std::vector<GroupMember> alone{std::move(m)};
      std::vector<double> periods;
      fitGroup(alone, options[s].envelope_window_s, periods);
      fits[s] = summarise(alone[0], periods[0], p.nominal_period, false);
    }
  }
  if (shared.empty()) return;
  std::vector<double> periods;
  fitGroup(shared, options[shared_ids[0]].envelope_window_s, periods);
  for (std::size_t g = 0; g < shared.size(); ++g) {
    const Prepared& p = prepared[shared_ids[g]];
    fits[shared_ids[g]] = summarise(shared[g], periods[g], p.nominal_period, true);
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
