#include "imutrace/nav/measurements.hpp"

#include <Eigen/Geometry>

namespace imutrace::nav {

Observation zeroVelocity(const FilterState& x, double sigma) {
  Observation o;
  o.rows = 3;
  o.H.block<3, 3>(0, kVel).setIdentity();
  o.predicted = x.nav.v_global_mps;
  o.measured.setZero();
  o.sigma.setConstant(sigma);
  return o;
}

Observation zeroRate(const FilterState& x, const Eigen::Vector3d& mean_rate, double sigma) {
  Observation o;
  o.rows = 3;
  o.H.block<3, 3>(0, kGyroBias).setIdentity();
  o.predicted = x.gyro_bias_radps;
  o.measured = mean_rate;
  o.sigma.setConstant(sigma);
  return o;
}

Observation alongPath(const FilterState& x, const Eigen::Vector3d& d, double dt, double distance, double sigma) {
  Observation o;
  o.rows = 1;
  o.H.block<1, 3>(0, kPos) = d.transpose();
  o.H.block<1, 3>(0, kVel) = dt * d.transpose();
  o.predicted[0] = d.dot(x.nav.p_global_m + dt * x.nav.v_global_mps);
  o.measured[0] = distance;
  o.sigma[0] = sigma;
  return o;
}

Observation onAxis(const FilterState& x, const Eigen::Vector3d& d, double sigma) {
  // Two unit vectors across the path: any orthonormal pair perpendicular to d.
  const Eigen::Vector3d across_1 = d.unitOrthogonal(), across_2 = d.cross(across_1);
  Observation o;
  o.rows = 2;
  o.H.block<1, 3>(0, kPos) = across_1.transpose();
  o.H.block<1, 3>(1, kPos) = across_2.transpose();
  o.predicted.head<2>() << across_1.dot(x.nav.p_global_m), across_2.dot(x.nav.p_global_m);
  o.measured.setZero();
  o.sigma.setConstant(sigma);
  return o;
}

std::optional<Observation> pipeWall(const FilterState& x, const Eigen::Vector3d& d, double radius, double sigma) {
  const Eigen::Vector3d& p = x.nav.p_global_m;
  const Eigen::Vector3d off_axis = p - d * d.dot(p);
  const double r = off_axis.norm();
  if (r <= radius) return std::nullopt;
  Observation o;
  o.rows = 1;
  o.H.block<1, 3>(0, kPos) = (off_axis / r).transpose();
  o.predicted[0] = r;
  o.measured[0] = radius;
  o.sigma[0] = sigma;
  return o;
}

}  // namespace imutrace::nav
