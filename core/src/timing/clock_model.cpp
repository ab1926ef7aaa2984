#include "imutrace/timing/clock_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "../statistics.hpp"
#include "imutrace/conventions.hpp"

namespace imutrace {
namespace {

/// Values sampled where an order statistic is only a scale or a first guess: enough, and cheap.
constexpr std::size_t kOrderSamples = 1 << 16;
/// A gap is ambiguous when another length (or place) is less than 100 times less likely.
const double kAmbiguousCost = std::log(100.0);
/// The first stretch the path is found on, in packets; it then doubles until it is the stream.
constexpr std::size_t kFirstSegment = 32;
/// Most candidate counts of missing samples per packet the path considers.
constexpr std::int64_t kMaxStates = 64;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// The lower envelope of stamps that are late, never early: the quantile the clock runs along.
constexpr double kEnvelopeQuantile = 0.02;
/// Packets the envelope's slope is searched on (an even subsample): its quantile stays precise.
constexpr std::size_t kEnvelopeSamples = 1 << 14;
/// The packets on which the hypotheses are compared before the winner goes on alone.
constexpr std::size_t kHypothesisPrefix = 4096;
/// The clock's wander is followed with knots this far apart (so streams of a minute have none).
constexpr double kWanderKnot_s = 30.0;

/// One stream's epochs grouped into packets: runs of samples that share an epoch, when nearly
/// all of them hold as many samples or a multiple of it (a Bluetooth stream stamps each packet
/// on its arrival; two packets may arrive within one millisecond). A packet is represented by its last sample: stamped
/// after all of them, it is the nearest to the clock. Samples of a packet are consecutive on the clock, and losses take
/// whole packets. Equal epochs without such a rhythm are coincidences of noisy stamps (a late sample and an early next
/// one): each sample is then its own packet.
struct Stream {
  std::span<const double> e;
  std::vector<std::size_t> last;  ///< last sample of each packet; empty when every sample is its own
  std::int64_t packet_size = 1;   ///< samples per packet: gaps are multiples of it

  explicit Stream(std::span<const double> epochs) : e(epochs) {
    if (std::adjacent_find(e.begin(), e.end()) == e.end()) return;
    for (std::size_t k = 1; k < e.size(); ++k)
      if (e[k] != e[k - 1]) last.push_back(k - 1);
    last.push_back(e.size() - 1);
    // The packet: the most common run among the interior ones (the first and the last may be
    // cut); runs of a multiple of it are packets whose stamps happened to coincide.
    std::map<std::size_t, std::size_t> sizes;
    for (std::size_t p = 1; p + 1 < last.size(); ++p) ++sizes[samplesIn(p)];
    const auto common =
        std::max_element(sizes.begin(), sizes.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    std::size_t multiples = 0;
    if (common != sizes.end()) {
      for (const auto& [size, count] : sizes) multiples += size % common->first == 0 ? count : 0;
    }
    if (last.size() < 4 || common == sizes.end() || common->first < 2 || multiples * 100 < 99 * (last.size() - 2)) {
      last.clear();
    } else {
      packet_size = static_cast<std::int64_t>(common->first);
    }
  }
  [[nodiscard]] std::size_t packets() const { return last.empty() ? e.size() : last.size(); }
  [[nodiscard]] std::size_t samplesIn(std::size_t p) const { return lastSample(p) + 1 - firstSample(p); }
  [[nodiscard]] std::size_t lastSample(std::size_t p) const { return last.empty() ? p : last[p]; }
  [[nodiscard]] std::size_t firstSample(std::size_t p) const { return p == 0 ? 0 : lastSample(p - 1) + 1; }
  /// The packet's epoch relative to the first (epochs near 1.6e9 s keep 0.2 µs in a double).
  [[nodiscard]] double epoch(std::size_t p) const { return e[lastSample(p)] - e[0]; }
};

/// epoch − e[0] of clock index k: offset + k · period.
struct Line {
  double offset = 0, period = 0;
  /// The clock's slow wander against the epochs' time base (a phone's clock against the board's
  /// oscillator, ±40 ms over ten minutes in a real recording): its values every `knot` clock
  /// indices from 0, linear between them; empty for short streams.
  std::vector<double> wander;
  double knot = 0;

  [[nodiscard]] double wanderAt(double k) const {
    if (wander.empty()) return 0;
    const double x = std::clamp(k / knot, 0.0, static_cast<double>(wander.size() - 1));
    const auto b = std::min(static_cast<std::size_t>(x), wander.size() - 2);
    return wander[b] + (x - static_cast<double>(b)) * (wander[b + 1] - wander[b]);
  }
  [[nodiscard]] double at(double k) const { return offset + k * period + wanderAt(k); }
};

/// Missing samples so far, per packet (non-decreasing, 0 for the first): the path.
using Path = std::vector<std::int64_t>;

double residual(const Stream& s, const Line& line, std::size_t p, std::int64_t missing) {
  return s.epoch(p) - line.at(static_cast<double>(static_cast<std::int64_t>(s.lastSample(p)) + missing));
}

/// −log of the residuals' density under a model (a normalised density, so that two models'
/// costs of one path compare as likelihoods), tabulated; beyond the table it keeps rising, so an
/// outlier is costly but never forbidden.
class ResidualCost {
 public:
  /// Symmetric noise of σ `sigma_s`.
  static ResidualCost gaussian(double sigma_s) {
    return tabulate(-5 * sigma_s, 5 * sigma_s, sigma_s / 8, 5.0 / sigma_s,
                    [&](double r) { return 0.5 * r * r / (sigma_s * sigma_s); });
  }
  /// Latency above a floor at 0, spread over `spread_s` (a box with soft edges: the floor's by
  /// the epochs' rounding, `floor_width_s`; the top's by an eighth of the spread).
  static ResidualCost oneSided(double spread_s, double floor_width_s) {
    const double top = std::max(floor_width_s, spread_s / 8);
    return tabulate(-4 * floor_width_s, spread_s + 4 * top, floor_width_s / 4, 4.0 / top, [&](double r) {
      const double below = std::min(r, 0.0) / floor_width_s, above = std::max(r - spread_s, 0.0) / top;
      return 0.5 * (below * below + above * above);
    });
  }

  double operator()(double r) const {
    const double x = (r - low_) / bin_;
    const double last = static_cast<double>(cost_.size() - 1);
    if (x <= 0) return cost_.front() - x * bin_ * slope_;
    if (x >= last) return cost_.back() + (x - last) * bin_ * slope_;
    const auto b = static_cast<std::size_t>(x);
    const double f = x - static_cast<double>(b);
    return (1 - f) * cost_[b] + f * cost_[b + 1];
  }
  [[nodiscard]] double lowest() const { return low_; }
  [[nodiscard]] double highest() const { return low_ + bin_ * static_cast<double>(cost_.size() - 1); }

 private:
  /// The table of `shape` over [low, high] in steps of `bin` (coarser when that would take more
  /// than kMostBins: epochs that are not epochs can ask for a spread of years), rising by
  /// `slope` per second beyond, shifted so that exp(−cost) integrates to one.
  template <typename Shape>
  static ResidualCost tabulate(double low, double high, double bin, double slope, Shape&& shape) {
    constexpr double kMostBins = 1e5;
    bin = std::max(bin, (high - low) / kMostBins);
    ResidualCost c;
    c.low_ = low, c.bin_ = bin, c.slope_ = slope;
    for (double r = low; r <= high + 1e-15; r += bin) c.cost_.push_back(shape(r));
    double mass = (std::exp(-c.cost_.front()) + std::exp(-c.cost_.back())) / slope;  // the tails
    for (const double cost : c.cost_) mass += std::exp(-cost) * bin;
    for (double& cost : c.cost_) cost += std::log(mass);
    return c;
  }

  double low_ = 0, bin_ = 1, slope_ = 1;
  std::vector<double> cost_;  ///< at low_ + b · bin_
};

/// The cost of a gap, and of none, per packet, from how often gaps were seen.
struct GapCost {
  double gap = std::log(100.0), none = 0;
  /// From the gaps seen, with a prior of one gap in a hundred packets worth a hundred packets,
  /// so a short stretch with a few (perhaps wrong) gaps does not make gaps cheap.
  static GapCost of(std::size_t gaps, std::size_t packets) {
    const double rate = std::clamp((static_cast<double>(gaps) + 1) / (static_cast<double>(packets) + 100), 1e-6, 0.3);
    return {-std::log(rate), -std::log1p(-rate)};
  }
};

/// A count of periods as an integer: whole, and within ±2^53 (where a double still counts by
/// ones), whatever epochs that are not epochs make of it.
std::int64_t wholePeriods(double periods) {
  constexpr double kMost = 9007199254740992.0;  // 2^53
  return std::isnan(periods) ? 0 : static_cast<std::int64_t>(std::clamp(periods, -kMost, kMost));
}

/// The most likely path over the first `count` packets (Viterbi). Per packet the candidate
/// counts of missing samples, in whole multiples of `step` (a packet's samples, when losses take
/// whole packets), are those whose residual lies within the cost's table. The first packet is
/// placed like any other and the path then counted from it, so the line's offset, not the first
/// packet, fixes where the clock is.
Path mostLikelyPath(const Stream& s, std::size_t count, const Line& line, const ResidualCost& cost, GapCost gaps,
                    std::int64_t step) {
  Path path(count, 0);
  if (count == 0) return path;
  const double unit = line.period * static_cast<double>(step);
  std::vector<std::int64_t> low(count);          // in steps
  std::vector<std::size_t> start(count + 1, 0);  // into `from`
  std::vector<std::uint8_t> from;                // per state: the previous packet's state it came from
  from.reserve(8 * count);
  std::vector<double> previous, current, best_below;
  std::vector<std::uint8_t> argmin_below;
  for (std::size_t p = 0; p < count; ++p) {
    const double x = (s.epoch(p) - line.at(static_cast<double>(s.lastSample(p)))) / unit;
    const std::int64_t centre = wholePeriods(std::round(x));
    std::int64_t lo = wholePeriods(std::floor(x - cost.highest() / unit)) - 1;
    std::int64_t hi = wholePeriods(std::ceil(x - cost.lowest() / unit)) + 1;
    lo = std::max(lo, centre - kMaxStates / 2);
    hi = std::min(hi, centre + kMaxStates / 2);
    if (p > 0) lo = std::max(lo, low[p - 1]);  // a path never loses missing samples
    hi = std::max(hi, lo);
    low[p] = lo;
    const std::int64_t prev_lo = p > 0 ? low[p - 1] : lo;
    const auto prev_width = static_cast<std::int64_t>(previous.size());
    best_below.assign(previous.size() + 1, kInfinity);  // best_below[i]: min over previous states < i
    argmin_below.assign(previous.size() + 1, 0);
    for (std::size_t i = 0; i < previous.size(); ++i) {
      const bool better = previous[i] < best_below[i];
      best_below[i + 1] = better ? previous[i] : best_below[i];
      argmin_below[i + 1] = better ? static_cast<std::uint8_t>(i) : argmin_below[i];
    }
    current.assign(static_cast<std::size_t>(hi - lo + 1), kInfinity);
    double lowest = kInfinity;
    for (std::int64_t m = lo; m <= hi; ++m) {
      double total = 0;
      std::uint8_t came = 0;
      if (p > 0) {
        const std::int64_t i = m - prev_lo;  // the same count in the previous packet
        const double stay = i < prev_width ? previous[static_cast<std::size_t>(i)] + gaps.none : kInfinity;
        const auto below = static_cast<std::size_t>(std::min(i, prev_width));
        const double jump = best_below[below] + gaps.gap;
        total = stay <= jump ? stay : jump;
        came = stay <= jump ? static_cast<std::uint8_t>(i) : argmin_below[below];
      }
      total += cost(residual(s, line, p, m * step));
      current[static_cast<std::size_t>(m - lo)] = total;
      from.push_back(came);
      lowest = std::min(lowest, total);
    }
    for (double& c : current) c -= lowest;  // keep the numbers small
    start[p + 1] = from.size();
    std::swap(previous, current);
  }
  std::size_t state = static_cast<std::size_t>(std::min_element(previous.begin(), previous.end()) - previous.begin());
  for (std::size_t p = count; p-- > 0;) {
    path[p] = (low[p] + static_cast<std::int64_t>(state)) * step;
    state = from[start[p] + state];
  }
  const std::int64_t first = path.front();
  for (std::int64_t& m : path) m -= first;
  return path;
}

/// The path that rounds each step between packets to whole periods: exact for epochs on a grid
/// (their noise far below half a period), where it needs no line. Returns the largest distance
/// of a step from whole periods, in periods.
double roundedPath(const Stream& s, double period, Path& path) {
  path.assign(s.packets(), 0);
  double worst = 0;
  for (std::size_t p = 1; p < s.packets(); ++p) {
    const double steps = (s.epoch(p) - s.epoch(p - 1)) / period;
    const std::int64_t whole = wholePeriods(std::round(steps));
    const auto consecutive = static_cast<std::int64_t>(s.lastSample(p) - s.lastSample(p - 1));
    worst = std::max(worst, std::abs(steps - static_cast<double>(whole)));
    path[p] = path[p - 1] + std::max<std::int64_t>(0, whole - consecutive);
  }
  return worst;
}

/// A stream being fitted: its packets, path and line, alone or with the others of its group.
struct Member {
  Stream stream;
  double unit_period = 0;         ///< the nominal period (or the data's): the group's periods are c · unit
  double first_period = 0;        ///< the first guess (firstPeriod), which the slope's prior holds to
  double period_prior_sigma = 0;  ///< relative: what an oscillator or a first guess may be off by
  Line line;
  Path path;
  ResidualCost cost = ResidualCost::gaussian(1e-3);
  GapCost gaps;
  bool on_grid = false;         ///< the rounded path held (no Viterbi needed)
  bool envelope = false;        ///< the clock runs along the epochs' lower envelope (latency)
  bool read_in_bursts = false;  ///< epochs of a host's reads of the sensor's buffer (readInBursts)

  [[nodiscard]] double clockIndex(std::size_t p) const {
    return static_cast<double>(static_cast<std::int64_t>(stream.lastSample(p)) + path[p]);
  }
  [[nodiscard]] std::size_t gapCount(std::size_t count) const {
    std::size_t n = 0;
    for (std::size_t p = 1; p < count; ++p) n += path[p] != path[p - 1];
    return n;
  }
  /// Residuals of the first `count` packets (an even subsample of at most kOrderSamples).
  [[nodiscard]] std::vector<double> residuals(std::size_t count) const {
    std::vector<double> r;
    const std::size_t stride = std::max<std::size_t>(1, count / kOrderSamples);
    for (std::size_t p = 0; p < count; p += stride) r.push_back(residual(stream, line, p, path[p]));
    return r;
  }
};

/// Huber-weighted least squares of the packets' epochs on their clock indices, the first
/// `count[m]` packets of each member: one slope c (periods c · unit_period), an offset each.
/// Sums are taken relative to each member's middle packet, so one pass gives the moments.
/// The slope keeps a prior, the members' first guesses within their period_prior_sigma,
/// weighed against the residuals' scale: on a short stretch of noisy epochs it holds the slope
/// where the first guess put it; over a whole stream it is nothing.
void fitLines(std::vector<Member>& members, std::span<const std::size_t> count) {
  double c = members.front().line.period / members.front().unit_period;
  std::vector<double> sampled;
  double prior_c = 0;
  for (const Member& m : members) prior_c += m.first_period / m.unit_period / static_cast<double>(members.size());
  const double prior_sigma = members.front().period_prior_sigma;
  double prior_weight = 0;  // set from the residuals' scale after the first, ordinary fit
  double huber = 0;         // 0: ordinary least squares in the first iteration
  for (int iteration = 0; iteration < 4; ++iteration) {
    double sxy = 0, sxx = 0;
    std::vector<double> mean_u(members.size()), mean_e(members.size()), mid_u(members.size()), mid_e(members.size());
    for (std::size_t g = 0; g < members.size(); ++g) {
      const Member& m = members[g];
      const std::size_t mid = count[g] / 2;
      mid_u[g] = m.clockIndex(mid) * m.unit_period;
      mid_e[g] = m.stream.epoch(mid) - m.line.wanderAt(m.clockIndex(mid));
      double sw = 0, su = 0, se = 0, suu = 0, sue = 0;
      for (std::size_t p = 0; p < count[g]; ++p) {
        const double u = m.clockIndex(p) * m.unit_period, y = m.stream.epoch(p) - m.line.wanderAt(m.clockIndex(p));
        const double r = std::abs(y - (m.line.offset + c * u));
        const double w = (huber <= 0 || r <= huber) ? 1.0 : huber / r;
        const double du = u - mid_u[g], dy = y - mid_e[g];
        sw += w, su += w * du, se += w * dy, suu += w * du * du, sue += w * du * dy;
      }
      mean_u[g] = su / sw;
      mean_e[g] = se / sw;
      sxx += suu - su * su / sw;
      sxy += sue - su * se / sw;
    }
    c = (sxy + prior_weight * prior_c) / (sxx + prior_weight);
    sampled.clear();
    for (std::size_t g = 0; g < members.size(); ++g) {
      Member& m = members[g];
      m.line.offset = mid_e[g] + mean_e[g] - c * (mid_u[g] + mean_u[g]);
      m.line.period = c * m.unit_period;
      const std::size_t stride = std::max<std::size_t>(1, count[g] / kOrderSamples);
      for (std::size_t p = 0; p < count[g]; p += stride)
        sampled.push_back(std::abs(residual(m.stream, m.line, p, m.path[p])));
    }
    const double scale = std::max(1e-6, 1.4826 * detail::median(sampled));
    huber = 1.345 * scale;
    prior_weight = scale * scale / (prior_sigma * prior_sigma);
  }
}

/// The line along the lower envelope of the packets' epochs: the slope c and each member's
/// offset minimising the check loss of the `tau` quantile (quantile regression; with a hard floor
/// it pins the clock far better than the residuals' middle does), the offset the tau quantile.
/// The loss is convex in c: a ternary search about the least-squares slope.
void fitEnvelopes(std::vector<Member>& members, std::span<const std::size_t> count, double tau) {
  std::vector<std::vector<double>> u(members.size()), y(members.size());
  for (std::size_t g = 0; g < members.size(); ++g) {
    const Member& m = members[g];
    const std::size_t stride = std::max<std::size_t>(1, count[g] / kEnvelopeSamples);
    for (std::size_t p = 0; p < count[g]; p += stride) {
      u[g].push_back(m.clockIndex(p) * m.unit_period);
      y[g].push_back(m.stream.epoch(p) - m.line.wanderAt(m.clockIndex(p)));
    }
  }
  std::vector<double> r, offsets(members.size());
  const auto loss = [&](double c) {
    double total = 0;
    for (std::size_t g = 0; g < members.size(); ++g) {
      r.resize(u[g].size());
      for (std::size_t i = 0; i < r.size(); ++i) r[i] = y[g][i] - c * u[g][i];
      offsets[g] = detail::quantile(r, tau);
      for (const double x : r) total += x >= offsets[g] ? tau * (x - offsets[g]) : (1 - tau) * (offsets[g] - x);
    }
    return total;
  };
  // Golden-section search: one new loss a step.
  const double c_ls = members.front().line.period / members.front().unit_period;
  const double ratio = 0.5 * (std::sqrt(5.0) - 1);
  double lo = c_ls * (1 - 2e-3), hi = c_ls * (1 + 2e-3);
  double a = hi - ratio * (hi - lo), b = lo + ratio * (hi - lo);
  double loss_a = loss(a), loss_b = loss(b);
  while (hi - lo > 1e-9 * c_ls) {
    if (loss_a < loss_b) {
      hi = b, b = a, loss_b = loss_a;
      a = hi - ratio * (hi - lo), loss_a = loss(a);
    } else {
      lo = a, a = b, loss_a = loss_b;
      b = lo + ratio * (hi - lo), loss_b = loss(b);
    }
  }
  const double c = 0.5 * (lo + hi);
  loss(c);
  for (std::size_t g = 0; g < members.size(); ++g) {
    members[g].line.offset = offsets[g];
    members[g].line.period = c * members[g].unit_period;
  }
}

/// The clock's wander over the first `count` packets of a stream that lasts long enough for
/// it (kWanderKnot_s apart, at least three knots): per knot the residuals' location about the
/// straight line (their median, or the envelope's quantile) within half a knot on either side,
/// less the straight line through those (which the line itself holds).
void fitWander(Member& m, std::size_t count) {
  Line& line = m.line;
  const double span = m.clockIndex(count - 1);
  line.knot = kWanderKnot_s / line.period;
  const double knots_spanned = std::floor(span / line.knot) + 1;
  // More knots than packets (a gap of days in seconds of data, or epochs that are not epochs):
  // nothing to follow between them, and their count could be anything.
  if (!(knots_spanned >= 3 && knots_spanned <= static_cast<double>(count))) {  // NaN too
    line.wander.clear();
    return;
  }
  const auto knots = static_cast<std::size_t>(knots_spanned);
  std::vector<std::vector<double>> near(knots + 1);
  for (std::size_t p = 0; p < count; ++p) {
    const double k = m.clockIndex(p);
    const auto b = static_cast<std::size_t>(std::lround(k / line.knot));
    near[b].push_back(m.stream.epoch(p) - line.offset - k * line.period);
  }
  near.resize(knots + (near[knots].empty() ? 0 : 1));
  // Knots with few packets near them (a quarter of what a knot spans; in a long gap) are
  // interpolated from their neighbours: so few cannot tell the wander from a gap's length.
  const double per_knot = line.knot / static_cast<double>(m.stream.packet_size);
  std::vector<double> w(near.size());
  std::vector<std::size_t> known;
  for (std::size_t b = 0; b < near.size(); ++b) {
    if (static_cast<double>(near[b].size()) < 0.25 * per_knot) continue;
    w[b] = m.envelope ? detail::quantile(near[b], kEnvelopeQuantile) : detail::median(near[b]);
    known.push_back(b);
  }
  if (known.size() < 3) {
    line.wander.clear();
    return;
  }
  for (std::size_t b = 0, next = 0; b < w.size(); ++b) {
    while (next < known.size() && known[next] < b) ++next;
    if (next < known.size() && known[next] == b) continue;
    const std::size_t before = next > 0 ? known[next - 1] : known[next],
                      after = next < known.size() ? known[next] : before;
    const double f = after == before ? 0.0 : static_cast<double>(b - before) / static_cast<double>(after - before);
    w[b] = w[before] + f * (w[after] - w[before]);
  }
  // Less its straight line (weighted by the packets at each knot).
  double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const std::size_t b : known) {
    const double n = static_cast<double>(near[b].size()), x = static_cast<double>(b);
    sw += n, sx += n * x, sy += n * w[b], sxx += n * x * x, sxy += n * x * w[b];
  }
  const double slope = (sw * sxy - sx * sy) / (sw * sxx - sx * sx), intercept = (sy - slope * sx) / sw;
  for (std::size_t b = 0; b < w.size(); ++b) w[b] -= intercept + slope * static_cast<double>(b);
  line.wander = std::move(w);
}

/// How the epochs are thought to scatter about the clock while the path is being found.
enum class Hypothesis { Latency, Symmetric };

/// The steps between consecutive packets less the samples between them: the difference of two
/// stamps' noise, plus a gap's periods where samples were lost. A gap only adds, so the lower
/// tail is the noise's alone.
std::vector<double> stepNoise(const Member& m) {
  const Stream& s = m.stream;
  std::vector<double> steps;
  const std::size_t stride = std::max<std::size_t>(1, s.packets() / kOrderSamples);
  for (std::size_t p = 1; p < s.packets(); p += stride) {
    steps.push_back(s.epoch(p) - s.epoch(p - 1) -
                    static_cast<double>(s.lastSample(p) - s.lastSample(p - 1)) * m.line.period);
  }
  return steps;
}

/// The first model of the residuals, and where the line starts, from the first packets (taken
/// to have lost nothing): for latency the line on their lowest offset and the spread from the
/// steps' lower tail (for a latency spread L the difference of two is down to −L), for symmetric
/// noise the line through their median and σ from the steps' lower quartile (the difference of
/// two has σ·√2).
void startModel(Member& m, Hypothesis h) {
  const Stream& s = m.stream;
  const std::vector<double> steps = stepNoise(m);
  std::vector<double> first;
  for (std::size_t p = 0; p < std::min<std::size_t>(s.packets(), 9); ++p)
    first.push_back(s.epoch(p) - static_cast<double>(s.lastSample(p)) * m.line.period);
  if (h == Hypothesis::Latency) {
    m.line.offset = *std::min_element(first.begin(), first.end());
    m.cost = ResidualCost::oneSided(std::max(1e-3, -detail::quantile(steps, 0.002) / 0.94), 3e-4);
  } else {
    m.line.offset = detail::median(std::move(first));
    const double lower_quartile = detail::median(steps) - detail::quantile(steps, 0.25);
    m.cost = ResidualCost::gaussian(std::max(2e-4, lower_quartile / 0.6745 / std::sqrt(2.0)));
  }
  m.gaps = GapCost{};
}

/// The model again from the current path and line: under latency the floor's softness from the
/// residuals below the envelope (the spread stays the steps', which no wrong path can widen),
/// under symmetric noise σ from the residuals.
void relearn(Member& m, std::size_t count, Hypothesis h) {
  std::vector<double> r = m.residuals(count);
  m.gaps = GapCost::of(m.gapCount(count), count);
  if (h == Hypothesis::Latency) {
    const std::vector<double> steps = stepNoise(m);
    m.cost = ResidualCost::oneSided(std::max(1e-3, -detail::quantile(steps, 0.002) / 0.94),
                                    std::max(3e-4, -detail::quantile(r, 0.001)));
  } else {
    const double centre = detail::median(r);
    for (double& x : r) x = std::abs(x - centre);
    m.cost = ResidualCost::gaussian(std::max(1e-4, 1.4826 * detail::median(std::move(r))));
  }
}

/// −log-likelihood of the path over the first `count` packets: their residuals under the model,
/// and the gaps.
double pathCost(const Member& m, std::size_t count) {
  double total = 0;
  for (std::size_t p = 0; p < count; ++p) {
    total += m.cost(residual(m.stream, m.line, p, m.path[p]));
    if (p > 0) total += m.path[p] != m.path[p - 1] ? m.gaps.gap : m.gaps.none;
  }
  return total;
}

/// Passes over the first `count` packets: the path, the line, the model.
void refine(std::vector<Member>& one, std::size_t count, Hypothesis h, int passes) {
  Member& m = one.front();
  for (int pass = 0; pass < passes; ++pass) {
    const Path found = mostLikelyPath(m.stream, count, m.line, m.cost, m.gaps, m.stream.packet_size);
    std::copy(found.begin(), found.end(), m.path.begin());
    std::fill(m.path.begin() + static_cast<std::ptrdiff_t>(count), m.path.end(), found.back());
    const std::size_t upto[] = {count};
    fitLines(one, upto);
    if (m.envelope) fitEnvelopes(one, upto, kEnvelopeQuantile);
    fitWander(m, count);
    relearn(m, count, h);
  }
}

/// The most likely path under one hypothesis: found over a stretch that doubles until it is
/// the whole stream, the line and the model refined twice on each stretch.
Member fitUnder(const Member& start, Hypothesis h, std::size_t upto) {
  std::vector<Member> one{start};
  Member& m = one.front();
  startModel(m, h);
  m.envelope = h == Hypothesis::Latency;
  for (std::size_t count = std::min(upto, kFirstSegment);; count = std::min(upto, 2 * count)) {
    refine(one, count, h, 2);
    if (count == upto) break;
  }
  return std::move(m);
}

/// Goes on doubling the stretch of a path found over the first `from` packets to the whole stream.
void growToTheEnd(Member& m, std::size_t from) {
  std::vector<Member> one{std::move(m)};
  const std::size_t n = one.front().stream.packets();
  const Hypothesis h = one.front().envelope ? Hypothesis::Latency : Hypothesis::Symmetric;
  for (std::size_t count = from; count < n;) {
    count = std::min(n, 2 * count);
    refine(one, count, h, 2);
  }
  m = std::move(one.front());
}

/// Latency again from a path found under symmetric noise: its slope, which a sawtooth of
/// compensating gaps cannot bend under a Gaussian, with the line moved onto the envelope.
Member latencyFrom(const Member& symmetric, std::size_t count) {
  std::vector<Member> one{symmetric};
  Member& m = one.front();
  m.envelope = true;
  const std::size_t upto[] = {count};
  fitEnvelopes(one, upto, kEnvelopeQuantile);
  relearn(m, count, Hypothesis::Latency);
  refine(one, count, Hypothesis::Latency, 3);
  return std::move(m);
}

/// The path and line of one stream, alone: the rounded path when the epochs are on a grid;
/// else the more likely of the paths found under latency and under symmetric noise (only
/// latency for packets: they are stamped on arrival).
void fitAlone(Member& m) {
  const Stream& s = m.stream;
  m.path.assign(s.packets(), 0);
  if (m.read_in_bursts) {
    // Late, never early, by up to a stall of the host: the clock on the epochs' lower envelope,
    // and its wander. Losses are not looked for: one raises the envelope for good where a stall
    // raises it until the next reads, which the Viterbi path does not tell apart.
    std::vector<Member> one{m};
    one.front().envelope = true;
    const std::size_t all[] = {s.packets()};
    fitLines(one, all);
    fitEnvelopes(one, all, kEnvelopeQuantile);
    fitWander(one.front(), s.packets());
    relearn(one.front(), s.packets(), Hypothesis::Latency);
    m = std::move(one.front());
    return;
  }
  if (roundedPath(s, m.line.period, m.path) < 0.25) {
    std::vector<Member> one{m};
    const std::size_t all[] = {s.packets()};
    fitLines(one, all);
    const std::vector<double> r = one.front().residuals(s.packets());
    const auto [lo, hi] = std::minmax_element(r.begin(), r.end());
    if (*hi - *lo < 0.5 * m.line.period) {
      m = std::move(one.front());
      m.on_grid = true;
      return;
    }
  }
  const std::size_t n = s.packets();
  if (!s.last.empty()) {
    m = fitUnder(m, Hypothesis::Latency, n);
    return;
  }
  // The hypotheses compared on the first stretch; the most likely goes on alone.
  const std::size_t prefix = std::min(n, kHypothesisPrefix);
  Member latency = fitUnder(m, Hypothesis::Latency, prefix);
  Member symmetric = fitUnder(m, Hypothesis::Symmetric, prefix);
  Member latency_again = latencyFrom(symmetric, prefix);
  if (pathCost(latency_again, prefix) < pathCost(latency, prefix)) latency = std::move(latency_again);
  m = pathCost(latency, prefix) <= pathCost(symmetric, prefix) ? std::move(latency) : std::move(symmetric);
  growToTheEnd(m, prefix);
}

/// Whether the residuals have a hard floor (latency) or soft tails (symmetric noise), or are
/// nothing but the epochs' rounding (grid); where the offset then goes, and how well it is known.
void placeOffset(const Member& m, bool packets, ClockFit& fit) {
  std::vector<double> r = m.residuals(m.stream.packets());
  const double q01 = detail::quantile(r, 0.01), q02 = detail::quantile(r, 0.02), q05 = detail::quantile(r, 0.05);
  const double q10 = detail::quantile(r, 0.10), q50 = detail::quantile(r, 0.50), q90 = detail::quantile(r, 0.90);
  const double q99 = detail::quantile(r, 0.99);
  std::vector<double> deviation;
  for (const double x : r) deviation.push_back(std::abs(x - q50));
  const double sigma = 1.4826 * detail::median(std::move(deviation));
  constexpr double kRounding_s = 1.2e-3;  // whole-millisecond stamps span 1 ms
  if (packets || m.read_in_bursts) {
    fit.noise = TimestampNoise::Latency;  // stamped on arrival, or on reading
  } else if (q99 - q01 <= kRounding_s || sigma < m.line.period / 50) {
    fit.noise = TimestampNoise::Grid;
  } else {
    // A Gaussian's lower tail gives (q50 − q01) / (q50 − q10) = 1.82; a hard floor ~1.2.
    fit.noise = (q50 - q01) < 1.5 * (q50 - q10) ? TimestampNoise::Latency : TimestampNoise::Symmetric;
  }
  const double samples = static_cast<double>(r.size());
  if (fit.noise == TimestampNoise::Latency) {
    fit.noise_scale_s = q90 - q10;
    fit.offset_epoch_s += q02;
    fit.offset_sigma_s = std::max(q05 - q01, 1.2533 * sigma / std::sqrt(samples));
  } else {
    fit.noise_scale_s = sigma;
    fit.offset_epoch_s += q50;
    fit.offset_sigma_s = 1.2533 * std::max(sigma, 0.29e-3 / std::sqrt(3.0)) / std::sqrt(samples);
  }
}

/// Marks the gaps whose length (one more or one less sample) or place (one packet earlier or
/// later) is not 100 times less likely than the one chosen.
void markAmbiguous(const Member& m, std::vector<ClockDrop>& drops) {
  if (m.on_grid) return;
  const Stream& s = m.stream;
  const std::size_t n = s.packets();
  std::vector<std::size_t> at;  // packet of each gap
  for (std::size_t p = 1; p < n; ++p)
    if (m.path[p] != m.path[p - 1]) at.push_back(p);
  const auto cost = [&](std::size_t p, std::int64_t missing) { return m.cost(residual(s, m.line, p, missing)); };
  for (std::size_t g = 0; g < at.size(); ++g) {
    const std::size_t begin = at[g], end = g + 1 < at.size() ? at[g + 1] : n;
    const std::int64_t length = m.path[begin] - m.path[begin - 1];
    double longer = 0, shorter = 0;
    for (std::size_t p = begin; p < end; ++p) {
      const double here = cost(p, m.path[p]);
      longer += cost(p, m.path[p] + 1) - here;
      shorter += cost(p, m.path[p] - 1) - here;
    }
    // A gap that disappears saves its cost; the next gap absorbs the difference.
    if (length == 1) shorter += m.gaps.none - m.gaps.gap;
    if (end < n && m.path[end] - m.path[end - 1] == 1) longer += m.gaps.none - m.gaps.gap;
    const double earlier = cost(begin - 1, m.path[begin]) - cost(begin - 1, m.path[begin - 1]);
    const double later = begin + 1 < end ? cost(begin, m.path[begin - 1]) - cost(begin, m.path[begin]) : kInfinity;
    const double margin = std::min({longer, shorter, earlier, later});
    if (margin < kAmbiguousCost) {
      const std::size_t sample = s.firstSample(begin);
      for (ClockDrop& d : drops)
        if (d.before_sample == sample) d.ambiguous = true;
    }
  }
}

ClockFit summarise(const Member& m, double nominal_period, bool has_nominal) {
  const Stream& s = m.stream;
  ClockFit fit;
  fit.fitted = true;
  fit.read_in_bursts = m.read_in_bursts;
  fit.nominal_period_s = nominal_period;
  fit.period_s = m.line.period;
  fit.offset_epoch_s = s.e[0] + m.line.offset;
  fit.wander_s = m.line.wander;
  fit.wander_knot = m.line.knot;
  fit.drift_ppm = has_nominal ? (m.line.period / nominal_period - 1.0) * 1e6 : 0.0;
  for (std::size_t p = 1; p < s.packets(); ++p) {
    if (m.path[p] != m.path[p - 1]) fit.drops.push_back({s.firstSample(p), m.path[p] - m.path[p - 1], false});
  }
  // Every sample, packets included, about the line through the residuals' middle.
  double sum_sq = 0;
  auto next = fit.drops.begin();
  std::int64_t missing = 0;
  for (std::size_t i = 0; i < s.e.size(); ++i) {
    for (; next != fit.drops.end() && next->before_sample <= i; ++next) missing += next->missing;
    const double r = (s.e[i] - s.e[0]) - m.line.at(static_cast<double>(static_cast<std::int64_t>(i) + missing));
    sum_sq += r * r;
    if (i > 0 && s.e[i] == s.e[i - 1]) ++fit.duplicate_epochs;
    if (i > 0 && s.e[i] < s.e[i - 1]) ++fit.backward_steps;
  }
  fit.jitter_rms_s = std::sqrt(sum_sq / static_cast<double>(s.e.size()));
  placeOffset(m, !s.last.empty(), fit);
  markAmbiguous(m, fit.drops);
  std::int64_t longest = 0;
  for (const ClockDrop& d : fit.drops) {
    fit.dropped += static_cast<std::size_t>(d.missing);
    fit.ambiguous_gaps += d.ambiguous;
    longest = std::max(longest, d.missing);
  }
  fit.max_gap_s = static_cast<double>(longest + 1) * m.line.period;
  return fit;
}

ClockFit trivialFit(std::span<const double> e, double nominal_period) {
  ClockFit fit;
  fit.nominal_period_s = nominal_period;
  fit.period_s = nominal_period;
  fit.offset_epoch_s = e.empty() ? 0.0 : e[0];
  return fit;
}

/// Whether the epochs are a host's times of reading a sensor's buffer, one sample after another
/// (a logger polling an MPU6050's FIFO): most steps are then the read time of a sample (1–2 ms)
/// and the sampling shows only in the mean step. Read as losses at the median step, more than
/// half of the samples would be missing, and the gaps, many of them (20 or more, and 5 % of the
/// steps), would not be whole periods: their phases at the median step spread round the circle
/// (mean resultant length under 0.3; a gap's length with noise of σ = 0.18 periods gives 0.29,
/// where gaps are no longer settled anyway). Not asked of packets (their gaps are packets of
/// samples, their phases spread by the arrival's latency) nor of a stream whose median step is
/// its nominal period.
bool readInBursts(std::span<const double> e, double median_step, double mean_step) {
  if (!(median_step < 0.5 * mean_step)) return false;
  double sum_cos = 0, sum_sin = 0;
  std::size_t gaps = 0;
  for (std::size_t i = 1; i < e.size(); ++i) {
    const double step = e[i] - e[i - 1];
    if (step < 1.5 * median_step) continue;
    const double phase = 2 * kPi * step / median_step;
    sum_cos += std::cos(phase);
    sum_sin += std::sin(phase);
    ++gaps;
  }
  const bool many = gaps >= 20 && 20 * gaps >= e.size() - 1;
  return many && std::hypot(sum_cos, sum_sin) < 0.3 * static_cast<double>(gaps);
}

/// The resolution of the epochs: the coarsest of 1 ms, 0.1 ms, … 1 µs of which every step is a
/// whole multiple (to 1 % of it); 0 when none is.
double stampResolution(std::span<const double> e) {
  const std::size_t stride = std::max<std::size_t>(1, e.size() / kOrderSamples);
  for (double resolution = 1e-3; resolution >= 0.99e-6; resolution /= 10) {
    bool whole = true;
    for (std::size_t i = 1; i < e.size() && whole; i += stride) {
      const double ticks = (e[i] - e[i - 1]) / resolution;
      whole = std::abs(ticks - std::round(ticks)) < 0.01;
    }
    if (whole) return resolution;
  }
  return 0;
}

/// The period of epochs stamped more coarsely than the samples come (an 800 Hz stream stamped
/// to the millisecond: steps of 0, 1 and 2 ms, whose median, 1 ms, is the stamps' resolution,
/// not the period), or 0 where the stamps resolve it (a median step of more than two of their
/// resolution): the median over windows of kWindow samples of their steps per sample, each a
/// 1/kWindow of a tick from the truth. Not asked of packets (their runs are the median's own).
double quantisedPeriod(std::span<const double> e, double median_step) {
  constexpr std::size_t kWindow = 32;
  if (e.size() < 4 * kWindow) return 0;
  const double resolution = stampResolution(e);
  if (!(resolution > 0 && median_step <= 2 * resolution * (1 + 1e-6))) return 0;
  std::vector<double> windows;
  const std::size_t stride = std::max<std::size_t>(1, e.size() / kOrderSamples);
  for (std::size_t i = 0; i + kWindow < e.size(); i += std::max(stride, kWindow)) {
    windows.push_back((e[i + kWindow] - e[i]) / static_cast<double>(kWindow));
  }
  return detail::median(std::move(windows));
}

struct FirstPeriod {
  double period_s = 0;          ///< 0: none to be had
  bool read_in_bursts = false;  ///< the epochs are reading times (readInBursts): the period is the mean step
};

/// The first period: the nominal one, unless the data disagree by more than 10 % (a file name
/// can state a rate the device did not deliver, e.g. 25 Hz for 20; no oscillator is that far
/// off, while noisy stamps with losses move the data's estimate by several per cent). The
/// data's is the median over runs of equal epochs of the step to the next run per sample of it,
/// or the mean step of epochs read in bursts.
FirstPeriod firstPeriod(std::span<const double> e, double nominal_period, bool packets) {
  std::vector<double> steps;
  const std::size_t stride = std::max<std::size_t>(1, e.size() / kOrderSamples);
  std::size_t run_start = 0, previous_start = 0;
  for (std::size_t i = 1; i <= e.size(); ++i) {
    if (i < e.size() && e[i] == e[i - 1]) continue;
    if (run_start > 0 && run_start % stride == 0)
      steps.push_back((e[run_start] - e[previous_start]) / static_cast<double>(i - run_start));
    previous_start = run_start;
    run_start = i;
  }
  double data = detail::median(std::move(steps));
  const bool usable = std::isfinite(data) && data > 0;
  FirstPeriod first;
  const double mean_step = (e.back() - e.front()) / static_cast<double>(e.size() - 1);
  const bool nominal_holds = nominal_period > 0 && std::abs(data / nominal_period - 1.0) <= 0.1;
  if (usable && !packets && !nominal_holds && readInBursts(e, data, mean_step)) {
    data = mean_step;
    first.read_in_bursts = true;
  } else if (const double quantised = usable && !packets && !nominal_holds ? quantisedPeriod(e, data) : 0.0;
             quantised > 0) {
    data = quantised;
  }
  if (nominal_period > 0 && (!usable || std::abs(data / nominal_period - 1.0) <= 0.1)) {
    first.period_s = nominal_period;
  } else {
    first.period_s = usable ? data : 0.0;
  }
  return first;
}

/// Streams of one group whose samples fall on the same ticks (modulo the finer period, within a
/// fifth of it) are put on them: a shared phase, the mean of theirs.
void shareTicks(std::vector<ClockFit*>& fits) {
  if (fits.size() < 2) return;
  const ClockFit& reference = *fits.front();
  std::vector<std::pair<ClockFit*, double>> shifts;  // snapped fits and their whole-tick offsets
  double phase_sum = 0;
  for (std::size_t g = 1; g < fits.size(); ++g) {
    ClockFit& f = *fits[g];
    const double tick = std::min(f.period_s, reference.period_s);
    const double ticks = (f.offset_epoch_s - reference.offset_epoch_s) / tick;
    const double whole = std::round(ticks);
    f.tick_offset_s = (ticks - whole) * tick;
    f.on_shared_ticks = std::abs(ticks - whole) < 0.2;
    if (!f.on_shared_ticks) continue;
    shifts.emplace_back(&f, whole * tick);
    phase_sum += f.tick_offset_s;
  }
  if (shifts.empty()) return;
  const double phase = phase_sum / static_cast<double>(shifts.size() + 1);
  const double origin = reference.offset_epoch_s;
  fits.front()->on_shared_ticks = true;
  fits.front()->offset_epoch_s = origin + phase;
  for (auto& [f, whole] : shifts) f->offset_epoch_s = origin + whole + phase;
}

}  // namespace

std::string_view timestampNoiseName(TimestampNoise noise) {
  switch (noise) {
    case TimestampNoise::Grid:
      return "grid";
    case TimestampNoise::Latency:
      return "latency";
    case TimestampNoise::Symmetric:
      break;
  }
  return "symmetric";
}

double ClockFit::epochOf(double k) const {
  const Line line{0, period_s, wander_s, wander_knot};
  return offset_epoch_s + line.at(k);
}

std::vector<std::int64_t> ClockFit::sampleIndices(std::size_t samples) const {
  std::vector<std::int64_t> index(samples);
  std::int64_t missing = 0;
  auto next = drops.begin();
  for (std::size_t i = 0; i < samples; ++i) {
    for (; next != drops.end() && next->before_sample <= i; ++next) missing += next->missing;
    index[i] = static_cast<std::int64_t>(i) + missing;
  }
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
  std::vector<Member> shared;
  std::vector<std::size_t> shared_ids;
  std::vector<double> nominal_periods(epochs_s.size());
  for (std::size_t s = 0; s < epochs_s.size(); ++s) {
    const bool has_nominal = options[s].nominal_rate_hz > 0;
    Member m{Stream(epochs_s[s])};
    const double nominal = has_nominal ? 1.0 / options[s].nominal_rate_hz : 0.0;
    if (m.stream.packets() < 2) {
      fits[s] = trivialFit(epochs_s[s], nominal);
      continue;
    }
    const FirstPeriod first = firstPeriod(epochs_s[s], nominal, !m.stream.last.empty());
    m.line.period = first.period_s;
    m.read_in_bursts = first.read_in_bursts;
    if (m.line.period <= 0) {
      fits[s] = trivialFit(epochs_s[s], nominal);
      continue;
    }
    m.unit_period = has_nominal ? nominal : m.line.period;
    m.first_period = m.line.period;
    // A crystal or RC oscillator within 0.3 % of its nominal rate; the data's own median step
    // within 1 %.
    m.period_prior_sigma = has_nominal && m.line.period == nominal ? 3e-3 : 1e-2;
    nominal_periods[s] = has_nominal ? nominal : m.line.period;
    fitAlone(m);
    if (has_nominal) {
      shared.push_back(std::move(m));
      shared_ids.push_back(s);
    } else {
      fits[s] = summarise(m, nominal_periods[s], false);
    }
  }
  if (shared.empty()) return;
  if (shared.size() > 1) {
    // One slope through all of them, then each path again on its share of it.
    std::vector<std::size_t> counts;
    for (const Member& m : shared) counts.push_back(m.stream.packets());
    const auto fitJointly = [&] {
      fitLines(shared, counts);
      // The envelope only where every member's epochs have one.
      if (std::all_of(shared.begin(), shared.end(), [](const Member& m) { return m.envelope; }))
        fitEnvelopes(shared, counts, kEnvelopeQuantile);
    };
    fitJointly();
    for (Member& m : shared) {
      if (m.on_grid || m.read_in_bursts) continue;
      m.path = mostLikelyPath(m.stream, m.stream.packets(), m.line, m.cost, m.gaps, m.stream.packet_size);
    }
    fitJointly();
  }
  std::vector<ClockFit*> group;
  for (std::size_t g = 0; g < shared.size(); ++g) {
    fits[shared_ids[g]] = summarise(shared[g], nominal_periods[shared_ids[g]], true);
    group.push_back(&fits[shared_ids[g]]);
  }
  shareTicks(group);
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
