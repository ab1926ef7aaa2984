#include "imutrace/phases/stillness.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "../statistics.hpp"

namespace imutrace {
namespace {

/// Prefix sums of a three-axis stream's values and squares, taken about its first sample so the
/// differences of sums keep their digits: mean and spread of any run of samples in O(1).
class MomentSums {
 public:
  /// Of `s`, or empty for none.
  explicit MomentSums(const SensorStream* s) : sum_(s ? s->size() + 1 : 1, Eigen::Vector3d::Zero()), sq_(sum_) {
    if (s == nullptr || s->size() == 0) return;
    origin_ = s->vector3(0);
    for (std::size_t i = 0; i < s->size(); ++i) {
      const Eigen::Vector3d x = s->vector3(i) - origin_;
      sum_[i + 1] = sum_[i] + x;
      sq_[i + 1] = sq_[i] + x.cwiseAbs2();
    }
  }
  /// Mean and largest per-axis standard deviation of samples [begin, end).
  [[nodiscard]] std::pair<Eigen::Vector3d, double> over(std::size_t begin, std::size_t end) const {
    const double n = static_cast<double>(end - begin);
    const Eigen::Vector3d mean = (sum_[end] - sum_[begin]) / n;
    const Eigen::Vector3d variance = ((sq_[end] - sq_[begin]) / n - mean.cwiseAbs2()).cwiseMax(0.0);
    return {mean + origin_, std::sqrt(variance.maxCoeff())};
  }

 private:
  std::vector<Eigen::Vector3d> sum_, sq_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
};

struct Window {
  double accel_spread = 0, gyro_spread = 0, accel_norm = 0;
  Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero();
  bool has_rate = false;  ///< two gyroscope samples or more in its span
};

}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> runsOf(const std::vector<bool>& flags, std::size_t min_samples) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t k = 0; k < flags.size();) {
    if (!flags[k]) {
      ++k;
      continue;
    }
    std::size_t last = k;
    while (last + 1 < flags.size() && flags[last + 1]) ++last;
    if (last - k + 1 >= min_samples) out.emplace_back(k, last);
    k = last + 1;
  }
  return out;
}

Expected<Stillness> analyseStillness(const SensorStream& accel, const SensorStream* gyro,
                                     const StillnessOptions& options) {
  const std::size_t n = accel.size();
  const double period = accel.clock.period_s > 0 ? accel.clock.period_s : 0.01;
  const std::size_t half =
      std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(0.5 * options.window_s / period)));
  if (n < 4 * half + 2)
    return Diagnostic{accel.provenance.file, 0, "too few accelerometer samples to tell rest from motion"};
  Stillness out;
  out.window_samples = 2 * half + 1;

  // The window centred on every sample (cut at the ends); the gyroscope's over the same span.
  const MomentSums a_sums(&accel);
  const bool has_gyro = gyro != nullptr && gyro->size() > 1;
  const MomentSums g_sums(has_gyro ? gyro : nullptr);
  std::vector<Window> windows(n);
  std::size_t g_begin = 0, g_end = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t begin = i > half ? i - half : 0, end = std::min(n, i + half + 1);
    Window& w = windows[i];
    Eigen::Vector3d mean;
    std::tie(mean, w.accel_spread) = a_sums.over(begin, end);
    w.accel_norm = mean.norm();
    if (!has_gyro) continue;
    const double t0 = accel.time_s[begin] - 0.5 * period, t1 = accel.time_s[end - 1] + 0.5 * period;
    while (g_begin < gyro->size() && gyro->time_s[g_begin] < t0) ++g_begin;
    g_end = std::max(g_end, g_begin);
    while (g_end < gyro->size() && gyro->time_s[g_end] < t1) ++g_end;
    w.has_rate = g_end > g_begin + 1;
    if (w.has_rate) std::tie(w.gyro_mean, w.gyro_spread) = g_sums.over(g_begin, g_end);
  }

  // The sensor's noise: the quietest tenth of the windows (the gyroscope's, of those it has
  // samples in: a gap in its stream reads as no spread at all).
  std::vector<double> a_spread, g_spread;
  const std::size_t stride = std::max<std::size_t>(1, n / 65536);
  for (std::size_t i = 0; i < n; i += stride) {
    a_spread.push_back(windows[i].accel_spread);
    if (windows[i].has_rate) g_spread.push_back(windows[i].gyro_spread);
  }
  out.accel_noise_mps2 = detail::quantile(a_spread, 0.1);
  out.gyro_noise_radps = detail::quantile(g_spread, 0.1);
  // What a rest reads: the medians over the slowest quarter of the quiet windows, those within
  // twice the quietest tenth's spreads (all of them without a gyroscope). Quiet is not enough, as
  // a steady turn is as quiet as a rest: a fall tumbling at a steady rate, or a turn in the hand,
  // whose tremor spreads the rests' rates as much as the turns' (a little more on the axis it
  // shakes most, which turning mixes with the others: then the quietest tenth is all turns). A
  // rest's rate is the gyroscope's bias, slower than such motions (the slowest of the rests'
  // windows lean toward zero by a window's noise, well within the still test's four).
  std::vector<const Window*> quiet;
  for (std::size_t i = 0; i < n; i += stride) {
    const Window& w = windows[i];
    if ((w.has_rate || !has_gyro) && w.gyro_spread <= 2 * out.gyro_noise_radps &&
        w.accel_spread <= 2 * out.accel_noise_mps2)
      quiet.push_back(&w);
  }
  if (quiet.empty()) return Diagnostic{accel.provenance.file, 0, "no still window: the IMU never rests"};
  auto slowest = quiet.end();
  if (has_gyro) {
    slowest = quiet.begin() + static_cast<std::ptrdiff_t>((quiet.size() + 3) / 4);
    std::nth_element(quiet.begin(), slowest - 1, quiet.end(),
                     [](const Window* a, const Window* b) { return a->gyro_mean.norm() < b->gyro_mean.norm(); });
  }
  std::vector<double> quiet_norms, quiet_rates[3];
  for (auto w = quiet.begin(); w != slowest; ++w) {
    for (int axis = 0; axis < 3; ++axis) quiet_rates[axis].push_back((*w)->gyro_mean[axis]);
    quiet_norms.push_back((*w)->accel_norm);
  }
  for (int axis = 0; axis < 3; ++axis) out.rest_rate_radps[axis] = detail::median(std::move(quiet_rates[axis]));
  out.gravity_mps2 = detail::median(std::move(quiet_norms));

  // Still: held by a still window (the windows' centres dilated by half a window).
  const double f = options.noise_factor;
  std::vector<int> cover(n + 1, 0);  // difference array of the still windows' spans
  for (std::size_t i = 0; i < n; ++i) {
    const Window& w = windows[i];
    const bool still = w.accel_spread <= f * out.accel_noise_mps2 && w.gyro_spread <= f * out.gyro_noise_radps &&
                       (w.gyro_mean - out.rest_rate_radps).norm() <= f * out.gyro_noise_radps;
    if (!still) continue;
    ++cover[i > half ? i - half : 0];
    --cover[std::min(n, i + half + 1)];
  }
  out.still.resize(n);
  for (std::size_t i = 0, depth = 0; i < n; ++i) {
    depth = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(depth) + cover[i]);
    out.still[i] = depth > 0;
  }
  // Falling: the median of three magnitudes under half of gravity.
  out.falling.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    double m[3];
    for (int d = -1; d <= 1; ++d) {
      const auto j = static_cast<std::size_t>(
          std::clamp<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(i) + d, 0, static_cast<std::ptrdiff_t>(n) - 1));
      m[d + 1] = accel.vector3(j).norm();
    }
    std::sort(m, m + 3);
    out.falling[i] = m[1] < 0.5 * out.gravity_mps2;
  }
  return out;
}

}  // namespace imutrace
