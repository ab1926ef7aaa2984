#include "imutrace/nav/axis_agreement.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

namespace imutrace::nav {
namespace {

/// Spans of AxisAgreement::kSpan_s: a turn of a few tenths of a radian moves a reading of gravity
/// by metres per second squared, well above a hand's or a rig's jolts. Their ends are means over
/// kEnd_s.
constexpr double kSpan_s = AxisAgreement::kSpan_s;
constexpr double kEnd_s = 0.05;
constexpr double kLeastTurn_rad = 0.1;
constexpr double kForceWithin = 0.3;
constexpr std::size_t kLeastSpans = 10;
/// Another order must fit better than this share of the axes as read. Measured: real axes that
/// disagree 0.08-0.40 (sunsided's), simulated 0.03; real axes that agree, where another order
/// came out best, 0.83 and 1.0 (x-io, glasses; 0.78 on a session of 6 spans, too few to tell).
constexpr double kMostMisfitShare = 0.7;
/// And its predictions must lie this share of the reading's change from the axes' as read. Orders
/// that agree on the axis an IMU turns about differ only by the rates about the others: on turns
/// about one axis, its gyroscope's misalignment, 1-2 % of the turn, which an accelerometer's
/// misalignment and bias can make another order fit better (a simulated MPU6050 turned about x:
/// x, −y, −z at 0.66 of the misfit, 0.04 of the change apart). Measured: real and simulated axes
/// that disagree, 0.25-1.9.
constexpr double kLeastSeparationShare = 0.1;

Eigen::Vector3d meanForce(const std::vector<InertialSample>& s, std::size_t first, std::size_t last) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = first; k <= last; ++k) sum += s[k].specific_force_imu_mps2;
  return sum / static_cast<double>(last - first + 1);
}

/// The 48 signed permutations.
std::vector<Eigen::Matrix3d> signedOrders() {
  std::vector<Eigen::Matrix3d> out;
  std::array<int, 3> order{0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
      for (int row = 0; row < 3; ++row) m(row, order[row]) = (signs >> row & 1) != 0 ? -1.0 : 1.0;
      out.push_back(m);
    }
  } while (std::next_permutation(order.begin(), order.end()));
  return out;
}

}  // namespace

bool AxisAgreement::disagrees() const {
  return spans >= kLeastSpans && !gyroscope_to_accelerometer.isIdentity() &&
         misfit_best_mps2 < kMostMisfitShare * misfit_as_read_mps2 &&
         separation_mps2 >= kLeastSeparationShare * unexplained_mps2;
}

std::string AxisAgreement::describe() const {
  static const char* const kAxis[] = {"x", "y", "z"};
  std::string out;
  for (int column = 0; column < 3; ++column) {
    for (int row = 0; row < 3; ++row) {
      const double sign = gyroscope_to_accelerometer(row, column);
      if (sign == 0) continue;
      out += std::string(out.empty() ? "" : ", ") + (sign < 0 ? "−" : "") + kAxis[row];
    }
  }
  return out;
}

AxisAgreement gyroscopeAxesAgainstAccelerometer(const std::vector<InertialSample>& samples, double gravity_mps2,
                                                const Eigen::Vector3d& rate_bias_imu_radps) {
  const std::vector<Eigen::Matrix3d> orders = signedOrders();
  std::vector<double> misfit(orders.size(), 0.0), separation(orders.size(), 0.0);
  AxisAgreement out;
  double change = 0;
  const auto within = [&](const Eigen::Vector3d& f) {
    return std::abs(f.norm() - gravity_mps2) < kForceWithin * gravity_mps2;
  };
  // Spans one after another: [first, last], their ends' means over kEnd_s.
  for (std::size_t first = 0; first < samples.size();) {
    std::size_t start_end = first, last = first;
    while (start_end + 1 < samples.size() && samples[start_end + 1].time_s - samples[first].time_s < kEnd_s)
      ++start_end;
    while (last + 1 < samples.size() && samples[last + 1].time_s - samples[first].time_s < kSpan_s) ++last;
    if (last + 1 >= samples.size()) break;
    std::size_t end_start = last;
    while (end_start > start_end + 1 && samples[last].time_s - samples[end_start - 1].time_s < kEnd_s) --end_start;
    const Eigen::Vector3d f_start = meanForce(samples, first, start_end), f_end = meanForce(samples, end_start, last);
    // The turn from the start's middle to the end's, under each order of the axes; only a turn
    // across the reading moves it.
    const std::size_t from = (first + start_end) / 2, to = (end_start + last) / 2;
    const auto rate = [&](std::size_t k) -> Eigen::Vector3d { return samples[k].rate_imu_radps - rate_bias_imu_radps; };
    const Eigen::Vector3d along = f_start.normalized();
    double turn = 0;
    for (std::size_t k = from; k < to; ++k)
      turn += rate(k).cross(along).norm() * (samples[k + 1].time_s - samples[k].time_s);
    first = last + 1;
    if (turn < kLeastTurn_rad || !within(f_start) || !within(f_end)) continue;
    const auto predicted = [&](const Eigen::Matrix3d& order) {
      Quaternion q_start_now = Quaternion::Identity();
      for (std::size_t k = from; k < to; ++k) {
        const Eigen::Vector3d mean_rate = order * (0.5 * (rate(k) + rate(k + 1)));
        q_start_now = q_start_now * rotationFromVector(mean_rate * (samples[k + 1].time_s - samples[k].time_s));
      }
      return Eigen::Vector3d(q_start_now.conjugate() * f_start);
    };
    const Eigen::Vector3d as_read = predicted(Eigen::Matrix3d::Identity());
    for (std::size_t o = 0; o < orders.size(); ++o) {
      const Eigen::Vector3d so = predicted(orders[o]);
      misfit[o] += (f_end - so).squaredNorm();
      separation[o] += (so - as_read).squaredNorm();
    }
    change += (f_end - f_start).squaredNorm();
    ++out.spans;
  }
  if (out.spans == 0) return out;
  const double n = static_cast<double>(out.spans);
  const std::size_t best = static_cast<std::size_t>(std::min_element(misfit.begin(), misfit.end()) - misfit.begin());
  out.gyroscope_to_accelerometer = orders[best];
  out.misfit_best_mps2 = std::sqrt(misfit[best] / n);
  out.misfit_as_read_mps2 = std::sqrt(misfit[0] / n);  // signedOrders() starts with the identity
  out.separation_mps2 = std::sqrt(separation[best] / n);
  out.unexplained_mps2 = std::sqrt(change / n);
  return out;
}

}  // namespace imutrace::nav
