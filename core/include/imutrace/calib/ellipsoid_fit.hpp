#pragma once
/// \file ellipsoid_fit.hpp
/// The fit behind the accelerometer and magnetometer calibrations: the thesis's sensor model
/// raw = M · (true + bias) read backwards, true = M⁻¹ · raw − bias, with |true| = magnitude for
/// every sample (gravity for static accelerometer poses, the local field for the magnetometer).
///
/// M⁻¹ is taken upper triangular: the data fix M·Mᵀ (the ellipsoid's shape) but not a rotation
/// of the calibrated frame, and upper triangular M⁻¹ is the convention that keeps the calibrated
/// z axis on the sensor's z axis and the calibrated x–z plane on the sensor's x–z plane.
/// Levenberg–Marquardt on the 9 parameters, started from a linear sphere fit, in data centred
/// and scaled by that sphere so that all parameters are of order one.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace imutrace {

struct EllipsoidFit {
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  ///< M
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();        ///< in the units of `true`
  Eigen::Vector3d centre_raw = Eigen::Vector3d::Zero();  ///< M · bias: the offset in raw units (hard iron)
  double sphere_radius_raw = 0;   ///< radius of the best sphere through the raw data: the field the sensor sees
  std::vector<double> residuals;  ///< |true_i| − magnitude, per sample
  double rms_residual = 0;
  double condition = 0;  ///< of the normal equations' Jacobian, in the scaled parameters
  int iterations = 0;
  bool converged = false;
};

/// Needs at least 9 samples; fewer, or collinear data, give converged = false.
[[nodiscard]] EllipsoidFit fitEllipsoid(const std::vector<Eigen::Vector3d>& raw, double magnitude);

/// Fraction (0–1) of 100 equal-area patches of the sphere that the directions of `vectors` reach,
/// the coverage figure of MotionCal: a low fit error on poor coverage is a known trap.
[[nodiscard]] double sphereCoverage(const std::vector<Eigen::Vector3d>& vectors);

}  // namespace imutrace
