#include "imutrace/calib/calibration.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "../statistics.hpp"
#include "imutrace/calib/ellipsoid_fit.hpp"
#include "imutrace/conventions.hpp"

namespace imutrace {
namespace {

/// Above this the normal equations cannot separate the nine parameters.
constexpr double kMaxCondition = 1e4;
/// Below this share of the sphere a magnetometer fit is not to be trusted, however low its error.
constexpr double kMinMagCoverage = 0.5;

std::string describe(const char* pattern, auto... values) {
  char text[256];
  std::snprintf(text, sizeof text, pattern, values...);
  return text;
}

/// Smallest eigenvalue of the scatter of unit directions: 1/3 when spread evenly, 0 when they
/// all lie in a plane.
double directionSpread(const std::vector<Eigen::Vector3d>& vectors) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& v : vectors) scatter += v.normalized() * v.normalized().transpose();
  scatter /= static_cast<double>(vectors.size());
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues().minCoeff();
}

SensorCalibration fromFit(const EllipsoidFit& fit, double magnitude) {
  SensorCalibration c;
  c.matrix = fit.matrix;
  c.bias = fit.bias;
  c.fitted = c.matrix_fitted = true;
  c.verdict = "ok";
  c.quality["rms_residual"] = fit.rms_residual;
  c.quality["rms_residual_percent"] = 100 * fit.rms_residual / magnitude;
  c.quality["condition"] = fit.condition;
  c.quality["iterations"] = fit.iterations;
  return c;
}

SensorCalibration calibrateAccelerometer(const std::vector<StaticPose>& poses, double gravity) {
  SensorCalibration c;
  std::vector<Eigen::Vector3d> means;
  for (const auto& p : poses) means.push_back(p.accel_mean);
  if (poses.size() < 9) {
    c.verdict =
        describe("%zu static poses: at least 9, well spread, are needed for a bias and a 3x3 matrix", poses.size());
    return c;
  }
  const EllipsoidFit fit = fitEllipsoid(means, gravity);
  std::vector<Eigen::Vector3d> centred;  // the offset removed: raw counts may sit far from zero
  for (const auto& m : means) centred.push_back(m - fit.centre_raw);
  const double spread = directionSpread(centred);
  if (!fit.converged || fit.condition > kMaxCondition || spread < 0.05) {
    c.verdict = describe("the poses do not determine the model (direction spread %.3f of 0.333, condition %.3g)",
                         spread, fit.condition);
    return c;
  }
  c = fromFit(fit, gravity);
  c.quality["poses"] = poses.size();
  c.quality["direction_spread"] = spread;
  c.quality["pose_residuals_mps2"] = fit.residuals;
  return c;
}

/// The rotation the gyroscope reports from time t_from to t_to, for ω = G · (raw − raw_at_rest):
/// q_from_to, mapping vectors of the body at t_to into the body at t_from.
Quaternion integrateRotation(const SensorStream& gyro, double t_from, double t_to, const Eigen::Matrix3d& g,
                             const Eigen::Vector3d& raw_at_rest) {
  Quaternion q = Quaternion::Identity();
  const auto first = std::lower_bound(gyro.time_s.begin(), gyro.time_s.end(), t_from);
  for (auto it = first; it != gyro.time_s.end() && *it <= t_to; ++it) {
    const auto j = static_cast<std::size_t>(it - gyro.time_s.begin());
    if (j == 0) continue;
    const Eigen::Vector3d angle = g * (gyro.vector3(j) - raw_at_rest) * (gyro.time_s[j] - gyro.time_s[j - 1]);
    if (angle.norm() > 0) q = q * Quaternion(Eigen::AngleAxisd(angle.norm(), angle.normalized()));
  }
  return q.normalized();
}

/// Scale and misalignment from the turns between static poses (Tedaldi, Pretto and Menegatti,
/// ICRA 2014, as imu_tk does): the rotation the calibrated gyroscope reports between two poses
/// must carry the gravity direction measured in the first pose onto the one measured in the
/// next. Levenberg–Marquardt over G = M⁻¹ (9 entries) with the rest rate fixed.
bool fitGyroscopeMatrix(const std::vector<StaticPose>& poses, const SensorCalibration& accel, const SensorStream& gyro,
                        const Eigen::Vector3d& raw_at_rest, SensorCalibration& out) {
  if (poses.size() < 6) return false;
  std::vector<Eigen::Vector3d> up;  // calibrated gravity direction per pose, body frame
  for (const auto& p : poses) up.push_back(accel.apply(p.accel_mean).normalized());
  using Vector9 = Eigen::Matrix<double, 9, 1>;
  const auto residuals = [&](const Vector9& x) {
    const Eigen::Matrix3d g = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(x.data());
    Eigen::VectorXd r(static_cast<Eigen::Index>(3 * (poses.size() - 1)));
    for (std::size_t k = 0; k + 1 < poses.size(); ++k) {
      const Quaternion q = integrateRotation(gyro, poses[k].end_s, poses[k + 1].start_s, g, raw_at_rest);
      r.segment<3>(static_cast<Eigen::Index>(3 * k)) = q.conjugate() * up[k] - up[k + 1];
    }
    return r;
  };
  // A first, isotropic scale: each turn is at least the angle between the two gravity directions.
  std::vector<double> ratios;
  for (std::size_t k = 0; k + 1 < poses.size(); ++k) {
    const double angle = std::acos(std::clamp(up[k].dot(up[k + 1]), -1.0, 1.0));
    // The summed rate vector: for a turn about one axis its length is the turn in raw units.
    Eigen::Vector3d raw_sum = Eigen::Vector3d::Zero();
    const auto first = std::lower_bound(gyro.time_s.begin(), gyro.time_s.end(), poses[k].end_s);
    for (auto it = first; it != gyro.time_s.end() && *it <= poses[k + 1].start_s; ++it) {
      const auto j = static_cast<std::size_t>(it - gyro.time_s.begin());
      if (j > 0) raw_sum += (gyro.vector3(j) - raw_at_rest) * (gyro.time_s[j] - gyro.time_s[j - 1]);
    }
    const double raw_angle = raw_sum.norm();
    if (angle > 0.3 && raw_angle > 0) ratios.push_back(angle / raw_angle);
  }
  if (ratios.size() < 3) return false;
  const double scale = detail::median(ratios);
  Vector9 x;
  x << scale, 0, 0, 0, scale, 0, 0, 0, scale;
  Eigen::VectorXd r = residuals(x);
  double lambda = 1e-3;
  Eigen::MatrixXd j(r.size(), 9);
  for (int iteration = 0; iteration < 50; ++iteration) {
    for (int c = 0; c < 9; ++c) {  // forward differences: the residuals are smooth in G
      Vector9 step = x;
      step[c] += 1e-6 * scale;
      j.col(c) = (residuals(step) - r) / (1e-6 * scale);
    }
    const Eigen::Matrix<double, 9, 9> h = j.transpose() * j;
    Eigen::Matrix<double, 9, 9> damped = h;
    damped.diagonal() *= 1 + lambda;
    const Vector9 delta = damped.ldlt().solve(-j.transpose() * r);
    const Eigen::VectorXd r_new = residuals(x + delta);
    if (r_new.squaredNorm() < r.squaredNorm()) {
      x += delta;
      const bool done = r.squaredNorm() - r_new.squaredNorm() < 1e-14 * r.squaredNorm();
      r = r_new;
      lambda /= 10;
      if (done) break;
    } else {
      lambda *= 10;
      if (lambda > 1e10) break;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eigen(j.transpose() * j);
  const double condition = std::sqrt(eigen.eigenvalues().maxCoeff() / std::max(eigen.eigenvalues().minCoeff(), 1e-300));
  const Eigen::Matrix3d g = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(x.data());
  out.quality["rotation_condition"] = condition;
  out.quality["rotation_rms_residual"] = std::sqrt(r.squaredNorm() / static_cast<double>(r.size()));
  if (condition > kMaxCondition || !g.allFinite()) return false;
  out.matrix = g.inverse();
  out.bias = g * raw_at_rest;
  return true;
}

SensorCalibration calibrateGyroscope(const std::vector<StaticPose>& poses, const SensorCalibration& accel,
                                     const SensorStream& gyro) {
  SensorCalibration c;
  if (poses.empty()) {
    c.verdict = "no static pose: the bias cannot be measured";
    return c;
  }
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t samples = 0;
  for (const auto& p : poses) sum += p.gyro_mean * static_cast<double>(p.samples), samples += p.samples;
  const Eigen::Vector3d raw_at_rest = sum / static_cast<double>(samples);
  Eigen::Vector3d wander = Eigen::Vector3d::Zero();
  for (const auto& p : poses) wander = wander.cwiseMax((p.gyro_mean - raw_at_rest).cwiseAbs());
  c.fitted = true;
  c.bias = raw_at_rest;
  c.quality["poses"] = poses.size();
  c.quality["largest_pose_deviation_radps"] = {wander.x(), wander.y(), wander.z()};
  if (!accel.fitted) {
    c.verdict = "ok: bias only; scale and misalignment need a calibrated accelerometer, identity kept";
  } else if (fitGyroscopeMatrix(poses, accel, gyro, raw_at_rest, c)) {
    c.matrix_fitted = true;
    c.verdict = "ok";
  } else {
    c.verdict = describe(
        "ok: bias only; the %zu turns between poses do not determine scale and misalignment, "
        "identity kept",
        poses.size() - 1);
  }
  return c;
}

SensorCalibration calibrateMagnetometer(const SensorStream& mag, double field) {
  SensorCalibration c;
  std::vector<Eigen::Vector3d> samples;
  const std::size_t stride = std::max<std::size_t>(1, mag.size() / 5000);
  for (std::size_t i = 0; i < mag.size(); i += stride) samples.push_back(mag.vector3(i));
  const EllipsoidFit fit = fitEllipsoid(samples, field);
  if (!fit.converged) {
    c.verdict = describe("the ellipsoid fit did not converge on %zu samples", samples.size());
    return c;
  }
  std::vector<Eigen::Vector3d> calibrated;
  for (const auto& s : samples) calibrated.push_back(fit.matrix.inverse() * s - fit.bias);
  const double coverage = sphereCoverage(calibrated);
  SensorCalibration fitted = fromFit(fit, field);
  fitted.quality["samples"] = samples.size();
  fitted.quality["coverage"] = coverage;
  fitted.quality["hard_iron_T"] = {fit.centre_raw.x(), fit.centre_raw.y(), fit.centre_raw.z()};
  fitted.quality["raw_field_radius_T"] = fit.sphere_radius_raw;
  if (fit.condition > kMaxCondition || coverage < kMinMagCoverage) {
    c.verdict = describe(
        "poor coverage (%.0f %% of the sphere, condition %.3g): the fit is not trustworthy, however "
        "low its error (%.2f %%); turn the sensor through every direction",
        100 * coverage, fit.condition, 100 * fit.rms_residual / field);
    c.quality = fitted.quality;  // kept for the record, not applied
    return c;
  }
  return fitted;
}

}  // namespace

Expected<Calibration> calibrate(const Trial& recording, const CalibrationOptions& options) {
  const SensorStream* accel = recording.find(SensorKind::Accelerometer);
  if (accel == nullptr) return Diagnostic{recording.name, 0, "no accelerometer: nothing to find static poses in"};
  const SensorStream* gyro = recording.find(SensorKind::Gyroscope);
  const SensorStream* mag = recording.find(SensorKind::Magnetometer);
  Calibration c;
  c.source = recording.name;
  c.device_address = accel->provenance.device_address;
  c.recorded_epoch_s = recording.origin_epoch_s;
  c.inputs = options;
  const StaticDetection detection = detectStaticPoses(*accel, gyro, options.min_pose_s);
  c.poses = detection.poses;
  c.accelerometer = calibrateAccelerometer(c.poses, options.gravity_mps2);
  if (gyro) {
    c.gyroscope = calibrateGyroscope(c.poses, c.accelerometer, *gyro);
  } else {
    c.gyroscope.verdict = "no gyroscope in the recording";
  }
  if (mag) {
    c.magnetometer = calibrateMagnetometer(*mag, options.field_T);
  } else {
    c.magnetometer.verdict = "no magnetometer in the recording";
  }
  return c;
}

void applyCalibration(const Calibration& calibration, Trial& trial) {
  for (SensorStream& s : trial.streams) {
    const SensorCalibration* c = s.kind == SensorKind::Accelerometer  ? &calibration.accelerometer
                                 : s.kind == SensorKind::Gyroscope    ? &calibration.gyroscope
                                 : s.kind == SensorKind::Magnetometer ? &calibration.magnetometer
                                                                      : nullptr;
    if (c == nullptr || s.channels() != 3) continue;
    s.calibrated = c->fitted;
    s.matrix_calibrated = c->matrix_fitted;
    const Eigen::Matrix3d m_inverse = c->matrix.inverse();
    for (std::size_t i = 0; i < s.size(); ++i) {
      Eigen::Vector3d::Map(&s.values[i * 3]) = m_inverse * s.vector3(i) - c->bias;
    }
  }
}

}  // namespace imutrace
