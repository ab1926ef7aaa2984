#include "imutrace/calib/ellipsoid_fit.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "imutrace/conventions.hpp"

namespace imutrace {
namespace {

/// Centre p and radius r of the least-squares sphere |x|² = 2 x·p + q (linear in p and q).
bool sphereFit(const std::vector<Eigen::Vector3d>& x, Eigen::Vector3d& centre, double& radius) {
  Eigen::MatrixXd a(static_cast<Eigen::Index>(x.size()), 4);
  Eigen::VectorXd b(static_cast<Eigen::Index>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    a.row(row) << 2 * x[i].x(), 2 * x[i].y(), 2 * x[i].z(), 1.0;
    b[row] = x[i].squaredNorm();
  }
  const Eigen::Vector4d s = a.colPivHouseholderQr().solve(b);
  centre = s.head<3>();
  const double r2 = s[3] + centre.squaredNorm();
  if (!(r2 > 0) || !centre.allFinite()) return false;
  radius = std::sqrt(r2);
  return true;
}

using Parameters = Eigen::Matrix<double, 9, 1>;  // a11 a12 a13 a22 a23 a33 c1 c2 c3

Eigen::Matrix3d upperTriangular(const Parameters& t) {
  Eigen::Matrix3d a;
  a << t[0], t[1], t[2], 0, t[3], t[4], 0, 0, t[5];
  return a;
}

/// Residuals |A x − c| − m and their Jacobian J_r_theta.
double evaluate(const std::vector<Eigen::Vector3d>& x, double m, const Parameters& t, Eigen::VectorXd& r,
                Eigen::Matrix<double, Eigen::Dynamic, 9>* jacobian) {
  const Eigen::Matrix3d a = upperTriangular(t);
  const Eigen::Vector3d c = t.tail<3>();
  r.resize(static_cast<Eigen::Index>(x.size()));
  if (jacobian) jacobian->resize(static_cast<Eigen::Index>(x.size()), 9);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto row = static_cast<Eigen::Index>(i);
    const Eigen::Vector3d y = a * x[i] - c;
    const double n = y.norm();
    r[row] = n - m;
    if (!jacobian) continue;
    const Eigen::Vector3d u = y / n;
    auto j = jacobian->row(row);
    j << u.x() * x[i].x(), u.x() * x[i].y(), u.x() * x[i].z(), u.y() * x[i].y(), u.y() * x[i].z(), u.z() * x[i].z(),
        -u.x(), -u.y(), -u.z();
  }
  return r.squaredNorm();
}

}  // namespace

EllipsoidFit fitEllipsoid(const std::vector<Eigen::Vector3d>& raw, double magnitude) {
  EllipsoidFit fit;
  Eigen::Vector3d centre;
  double radius = 0;
  if (raw.size() < 9 || magnitude <= 0 || !sphereFit(raw, centre, radius)) return fit;
  // Fit |A x − c| = 1 on x = (raw − centre) / radius, where every parameter is of order one;
  // the scaling is undone below.
  std::vector<Eigen::Vector3d> x;
  x.reserve(raw.size());
  for (const auto& v : raw) x.push_back((v - centre) / radius);
  Parameters t;
  t << 1, 0, 0, 1, 0, 1, 0, 0, 0;
  Eigen::VectorXd r;
  Eigen::Matrix<double, Eigen::Dynamic, 9> j;
  double cost = evaluate(x, 1.0, t, r, &j);
  double lambda = 1e-3;
  for (fit.iterations = 0; fit.iterations < 200; ++fit.iterations) {
    const Eigen::Matrix<double, 9, 9> h = j.transpose() * j;
    const Parameters g = j.transpose() * r;
    Eigen::Matrix<double, 9, 9> damped = h;
    damped.diagonal() += lambda * h.diagonal().cwiseMax(1e-12);
    const Parameters step = damped.ldlt().solve(-g);
    Eigen::VectorXd r_new;
    const double new_cost = evaluate(x, 1.0, t + step, r_new, nullptr);
    if (new_cost < cost) {
      const double improvement = cost - new_cost;
      t += step;
      cost = evaluate(x, 1.0, t, r, &j);
      lambda = std::max(lambda / 10, 1e-12);
      if (improvement <= 1e-15 * std::max(cost, 1e-30) || step.norm() < 1e-12) {
        fit.converged = true;
        break;
      }
    } else {
      lambda *= 10;
      if (lambda > 1e12) {
        fit.converged = true;  // no step improves: at the minimum to machine precision
        break;
      }
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eigen(j.transpose() * j);
  const double smallest = std::max(eigen.eigenvalues().minCoeff(), 0.0);
  fit.condition = smallest > 0 ? std::sqrt(eigen.eigenvalues().maxCoeff() / smallest) : INFINITY;
  // Undo the scaling: true = s·(A (raw − centre)/radius − c) with s = magnitude (the fit made |·| = 1).
  const Eigen::Matrix3d a = upperTriangular(t);
  const Eigen::Matrix3d m_inverse = (magnitude / radius) * a;
  const Eigen::Vector3d offset = magnitude * (a * centre / radius + t.tail<3>());
  fit.sphere_radius_raw = radius;
  fit.matrix = m_inverse.inverse();
  fit.bias = offset;  // true = M⁻¹ raw − bias
  fit.centre_raw = fit.matrix * fit.bias;
  fit.residuals.resize(raw.size());
  double sum_sq = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    fit.residuals[i] = (m_inverse * raw[i] - offset).norm() - magnitude;
    sum_sq += fit.residuals[i] * fit.residuals[i];
  }
  fit.rms_residual = std::sqrt(sum_sq / static_cast<double>(raw.size()));
  fit.converged = fit.converged && fit.matrix.allFinite();
  return fit;
}

double sphereCoverage(const std::vector<Eigen::Vector3d>& vectors) {
  constexpr int kPatches = 100;
  static const std::vector<Eigen::Vector3d> centres = [] {
    std::vector<Eigen::Vector3d> c;
    for (int k = 0; k < kPatches; ++k) {  // Fibonacci sphere: nearly equal areas
      const double z = 1 - 2 * (k + 0.5) / kPatches;
      const double phi = k * kPi * (3 - std::sqrt(5.0));
      c.emplace_back(std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z);
    }
    return c;
  }();
  std::vector<bool> reached(kPatches, false);
  for (const auto& v : vectors) {
    if (v.norm() <= 0) continue;
    const Eigen::Vector3d u = v.normalized();
    int best = 0;
    for (int k = 1; k < kPatches; ++k)
      if (u.dot(centres[k]) > u.dot(centres[best])) best = k;
    reached[static_cast<std::size_t>(best)] = true;
  }
  return static_cast<double>(std::count(reached.begin(), reached.end(), true)) / kPatches;
}

}  // namespace imutrace
