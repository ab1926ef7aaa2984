#include "imutrace/nav/measurements.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace imutrace::nav {

Observation zeroVelocity(const FilterState& x, double sigma) {
  Observation o;
  o.name = "zero-velocity";
  o.rows = 3;
  o.H.block<3, 3>(0, kVel).setIdentity();
  o.predicted = x.nav.v_global_mps;
  o.measured.setZero();
  o.sigma.setConstant(sigma);
  return o;
}

Observation zeroRate(const FilterState& x, const Eigen::Vector3d& mean_rate, double sigma) {
  Observation o;
  o.name = "zero-rate";
  o.rows = 3;
  o.H.block<3, 3>(0, kGyroBias).setIdentity();
  o.predicted = x.gyro_bias_radps;
  o.measured = mean_rate;
  o.sigma.setConstant(sigma);
  return o;
}

double magnetPeakShift_m(double tilt_max_rad, double distance_m) {
  return std::min(0.21 * tilt_max_rad, 0.25) * distance_m;
}

Observation alongPath(const FilterState& x, const Eigen::Vector3d& d, double dt, double distance, double sigma) {
  Observation o;
  o.name = "position along the path";
  o.rows = 1;
  o.H.block<1, 3>(0, kPos) = d.transpose();
  o.H.block<1, 3>(0, kVel) = dt * d.transpose();
  o.predicted[0] = d.dot(x.nav.p_global_m + dt * x.nav.v_global_mps);
  o.measured[0] = distance;
  o.sigma[0] = sigma;
  return o;
}

std::optional<Observation> magnetPass(const FilterState& x, const Eigen::Vector3d& d, double dt, double distance,
                                      double sigma, double offset_sigma) {
  const Eigen::Vector3d& v = x.nav.v_global_mps;
  const double along = d.dot(v), across = (v - d * along).norm();
  if (!(std::abs(along) > across)) return std::nullopt;
  Observation o = alongPath(x, d, dt, distance, sigma);
  o.name = "magnet pass";
  o.sigma[0] = std::hypot(sigma, offset_sigma * across / std::abs(along));
  return o;
}

Observation onAxis(const FilterState& x, const Eigen::Vector3d& d, double sigma) {
  // Two unit vectors across the path: any orthonormal pair perpendicular to d.
  const Eigen::Vector3d across_1 = d.unitOrthogonal(), across_2 = d.cross(across_1);
  Observation o;
  o.name = "rest on the axis";
  o.rows = 2;
  o.H.block<1, 3>(0, kPos) = across_1.transpose();
  o.H.block<1, 3>(1, kPos) = across_2.transpose();
  o.predicted.head<2>() << across_1.dot(x.nav.p_global_m), across_2.dot(x.nav.p_global_m);
  o.measured.setZero();
  o.sigma.setConstant(sigma);
  return o;
}

double inverseMillsRatio(double alpha) {
  constexpr double kSqrt2 = 1.4142135623730951, kSqrt2Pi = 2.5066282746310002;
  if (alpha > -5) return std::exp(-0.5 * alpha * alpha) / kSqrt2Pi / (0.5 * std::erfc(-alpha / kSqrt2));
  // Far in the tail Φ(α) and φ(α) underflow together: Laplace's continued fraction of the Mills
  // ratio Φ(α)/φ(α) = 1/(a + 1/(a + 2/(a + 3/(a + …)))), a = −α, converges fast for a ≥ 5.
  const double a = -alpha;
  double t = a;
  for (int k = 40; k >= 1; --k) t = a + k / t;
  return t;
}

std::optional<Observation> pipeWall(const FilterState& x, const ErrorCovariance& P, const Eigen::Vector3d& d,
                                    double radius) {
  const Eigen::Vector3d& p = x.nav.p_global_m;
  const Eigen::Vector3d off_axis = p - d * d.dot(p);
  const double r = off_axis.norm();
  if (r < 1e-9) return std::nullopt;
  const Eigen::Vector3d u = off_axis / r;
  const double variance = u.dot(P.block<3, 3>(kPos, kPos) * u);
  const double sigma = std::sqrt(variance);
  const double alpha = (radius - r) / sigma;  // the wall, in σ beyond the estimate
  // Only a wall within one σ of the estimate. The cut is repeated every interval, and each leaves
  // a Gaussian whose tails reach past the wall again: cut from 3σ away, the same bound took 1.3 %
  // off the variance each time as if it told something new (σ halved in 10 s), and a rolling rail
  // given its carriage's reach (0.105 m) as its tolerance had 36-46 % of its motion within 3σ
  // across it over 30 seeds (140 σ at worst).
  constexpr double kWallWithin_sigma = 1;
  if (!(sigma > 0) || alpha > kWallWithin_sigma) return std::nullopt;
  // Moments of N(r, σ²) truncated to (−∞, radius]: λ = φ(α)/Φ(α), the inverse Mills ratio.
  const double ratio = inverseMillsRatio(alpha);
  const double mean = r - sigma * ratio;
  // The cut narrows σ of r to no less than kWallFloor of the radius (the mean still moves in). An
  // estimate that rests at the wall is cut again every interval, each time by 64 % of its
  // variance, as if the same bound told something new: on uncalibrated straight rails (2 mm)
  // σ across fell to 0.0 mm with the error at 2 mm, 96.3 % of the height within 3σ (99.4 % with
  // the floor). A position spread evenly across the bore has σ 0.58 of the radius. At the floor a
  // cut keeps all but a millionth of the variance, which it must narrow to move the mean: σ loses
  // 2 % over an hour of cuts.
  constexpr double kWallFloor = 0.4, kKeptAtTheFloor = 1 - 1e-6;
  const double kept_variance = kKeptAtTheFloor * variance;
  const double floor_variance = std::min(kept_variance, kWallFloor * kWallFloor * radius * radius);
  const double truncated = std::clamp(variance * (1 - alpha * ratio - ratio * ratio), floor_variance, kept_variance);
  // The scalar measurement of r that turns N(r, variance) into N(mean, truncated).
  const double noise = variance * truncated / (variance - truncated);
  const double gain = variance / (variance + noise);
  Observation o;
  o.name = "pipe wall";
  o.checked = false;
  o.rows = 1;
  o.H.block<1, 3>(0, kPos) = u.transpose();
  o.predicted[0] = r;
  o.measured[0] = r + (mean - r) / gain;
  o.sigma[0] = std::sqrt(noise);
  return o;
}

}  // namespace imutrace::nav
