#pragma once
/// \file measurements.hpp
/// The filter's measurements, each h(x) with its Jacobian with respect to the error state
/// (tests/core/test_measurements.cpp checks every one against finite differences).

#include <Eigen/Core>
#include <optional>

#include "imutrace/nav/filter.hpp"

namespace imutrace::nav {

/// Zero velocity: v = 0 (a static phase).
[[nodiscard]] Observation zeroVelocity(const FilterState& x, double sigma_mps);

/// Zero rate: the mean measured rate over a still stretch equals the gyroscope bias.
[[nodiscard]] Observation zeroRate(const FilterState& x, const Eigen::Vector3d& mean_rate_imu_radps,
                                   double sigma_radps);

/// How far along the path from abreast of a magnet its pass may peak, for a moment leaning by
/// up to `tilt_max_rad` (any way) from pointing at the path, `distance_m` from it. The dipole's
/// field |B| = μ₀m/4πr³ · √(1 + 3 cos²(r, m)) along a line peaks up to 0.21 θ of the distance
/// off for θ up to 68°, never beyond a quarter of it (pointing along the path it peaks abreast
/// again): the bound, which a fix takes as its σ (the peaks' shifts spread over it, and a
/// leaning moment's second lobe can be the one found).
[[nodiscard]] double magnetPeakShift_m(double tilt_max_rad, double distance_m);

/// Distance along a straight path through the origin at a time `dt_s` after the state's time:
/// dᵀ(p + v·dt) = distance (a magnet passed, the pipe's exit). The velocity term carries a fix
/// timed between two samples to the sample it is applied at.
[[nodiscard]] Observation alongPath(const FilterState& x, const Eigen::Vector3d& direction_global, double dt_s,
                                    double distance_m, double sigma_m);

/// A magnet passed, `dt_s` after the state's time: the position along the path then, dᵀp, is the
/// magnet's `distance_m`. The field peaks where the IMU comes closest to the magnet, which for
/// an IMU moving across the path as well (a rolling rail, a pipe's lateral swing) at r from the
/// magnet's line is up to r·|v⊥|/|dᵀv| before or after it is abreast; that shift, with r
/// `offset_sigma_m`, widens `sigma_m`. The shift is not modelled as a function of p⊥: the
/// magnet's own offset is unknown, and on 30-seed rolling-rail families the modelled shift
/// coupled the (poorly known) position across the path into the fix and made both worse.
/// Nothing when the IMU moves across the path faster than along it.
[[nodiscard]] std::optional<Observation> magnetPass(const FilterState& x, const Eigen::Vector3d& direction_global,
                                                    double dt_s, double distance_m, double sigma_m,
                                                    double offset_sigma_m);

/// On the path's axis: the two components of the position across the path are zero (an IMU at
/// rest on a rail).
[[nodiscard]] Observation onAxis(const FilterState& x, const Eigen::Vector3d& direction_global, double sigma_m);

/// φ(α)/Φ(α) of the standard normal, accurate from the centre to far in the lower tail (where
/// both underflow): the mean shift, in σ, of a Gaussian truncated α σ above its mean.
[[nodiscard]] double inverseMillsRatio(double alpha);

/// The pipe's wall, a bound: the distance r from the path's axis is at most `radius_m`. Applied
/// by truncating the estimate's distribution of r at the wall (Simon, "Kalman filtering with
/// state constraints: a survey of linear and nonlinear algorithms", IET CTA 2010, §2.5): the
/// observation returned moves the mean and shrinks the variance of r to those of the truncated
/// normal. Measuring r = radius instead would claim the IMU is at the wall, and put it with
/// confidence on whatever side of the axis the estimate happened to be. Nothing when the wall is
/// more than one σ away (repeated, a farther cut only shaves the variance); σ of the distance is
/// not narrowed below 0.4 of the radius (repeated at the wall, each cut would take 64 % of the
/// variance again).
[[nodiscard]] std::optional<Observation> pipeWall(const FilterState& x, const ErrorCovariance& P,
                                                  const Eigen::Vector3d& direction_global, double radius_m);

}  // namespace imutrace::nav
