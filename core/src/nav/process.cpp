#include "imutrace/nav/process.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "imutrace/nav/axis_agreement.hpp"
#include "imutrace/nav/filter.hpp"
#include "imutrace/nav/initial_state.hpp"
#include "imutrace/nav/measurements.hpp"
#include "imutrace/nav/process_stages.hpp"
#include "imutrace/nav/rest_stillness.hpp"

namespace imutrace::nav {
using namespace stages;
namespace {

/// Index of the sample nearest to time t.
std::size_t nearestSample(const std::vector<InertialSample>& s, double t) {
  const auto it =
      std::lower_bound(s.begin(), s.end(), t, [](const InertialSample& a, double v) { return a.time_s < v; });
  if (it == s.begin()) return 0;
  if (it == s.end()) return s.size() - 1;
  const auto i = static_cast<std::size_t>(it - s.begin());
  return (t - s[i - 1].time_s < s[i].time_s - t) ? i - 1 : i;
}

/// The sensors' errors a run's start is linearised at, as one vector θ = (b_a, S_a, S_g), and
/// their places in the error state.
constexpr int kSensorErrors = 21;
using SensorErrorVector = Eigen::Matrix<double, kSensorErrors, 1>;
constexpr std::array<int, kSensorErrors> kSensorErrorRows = [] {
  std::array<int, kSensorErrors> rows{};
  for (int i = 0; i < 3; ++i) rows[i] = kAccelBias + i;
  for (int i = 0; i < 9; ++i) rows[3 + i] = kAccelMatrix + i, rows[12 + i] = kGyroMatrix + i;
  return rows;
}();

SensorErrorVector asVector(const SensorErrorEstimate& e) {
  SensorErrorVector v;
  v << e.accel_bias_mps2, e.accel_matrix_error.reshaped(), e.gyro_matrix_error.reshaped();
  return v;
}

SensorErrorEstimate asEstimate(const SensorErrorVector& v) {
  return {v.head<3>(), v.segment<9>(3).reshaped(3, 3), v.tail<9>().reshaped(3, 3)};
}

/// σ of the prior of each sensor error, in SensorErrorVector's order.
SensorErrorVector priorSigma(const InitialUncertainty& sigma) {
  SensorErrorVector out;
  out << Eigen::Vector3d::Constant(sigma.accel_bias_mps2), Eigen::Matrix<double, 9, 1>::Constant(sigma.accel_matrix),
      Eigen::Matrix<double, 9, 1>::Constant(sigma.gyro_matrix);
  return out.cwiseMax(1e-15);  // a σ of zero (a setting) moves nothing: its step is zero
}

/// The next run's linearisation point, a Gauss–Newton step from this run's (θ_k): the smoothed
/// estimate at the first sample, less what its prior, centred on θ_k rather than on the prior's
/// mean 0, pulled it by: θ̂ − P_s P₀⁻¹ θ_k (for a linear model the point the prior centred on 0
/// gives). Without that term the runs converge to what the data alone say, which the σ,
/// counting the prior, do not describe (the uncalibrated spinning rail, 30 seeds: its height
/// within 3σ on 99.4 % of the motion, at worst 4.4 σ off; with it 99.8 %, 3.3 σ). Each run's
/// own estimate keeps its prior centred on its point: it lies P_s P₀⁻¹ θ_k from that, little
/// where the data tell the sensor errors well. Only the uncalibrated sensors' errors move.
SensorErrorEstimate nextLinearisation(const SensorErrorEstimate& linearised_at, const FilterState& smoothed_start,
                                      const ErrorCovariance& smoothed_covariance, const InitialUncertainty& sigma,
                                      const CalibratedErrors& calibrated) {
  const Eigen::Matrix<double, kSensorErrors, kSensorErrors> P_s =
      smoothed_covariance(kSensorErrorRows, kSensorErrorRows);
  const SensorErrorVector theta = asVector(linearised_at);
  const SensorErrorVector pulled = P_s * theta.cwiseQuotient(priorSigma(sigma).cwiseAbs2());
  SensorErrorEstimate next = asEstimate(
      asVector({smoothed_start.accel_bias_mps2, smoothed_start.accel_matrix_error, smoothed_start.gyro_matrix_error}) -
      pulled);
  if (calibrated.accel_bias) next.accel_bias_mps2 = linearised_at.accel_bias_mps2;
  if (calibrated.accel_matrix) next.accel_matrix_error = linearised_at.accel_matrix_error;
  if (calibrated.gyro_matrix) next.gyro_matrix_error = linearised_at.gyro_matrix_error;
  return next;
}

/// How far the linearisation point moves, in σ of the prior: the largest element's step.
double relinearisationStep(const SensorErrorEstimate& from, const SensorErrorEstimate& to,
                           const InitialUncertainty& sigma) {
  return (asVector(to) - asVector(from)).cwiseAbs().cwiseQuotient(priorSigma(sigma)).maxCoeff();
}

/// The sample in [from, last] farthest from `from` across the horizontal.
std::size_t farthestSample(const std::vector<FilterState>& states, std::size_t from, std::size_t last) {
  std::size_t farthest = from;
  double farthest_m = 0;
  for (std::size_t k = from; k <= last; ++k) {
    const double distance_m = (states[k].nav.p_global_m - states[from].nav.p_global_m).head<2>().norm();
    if (distance_m > farthest_m) {
      farthest = k;
      farthest_m = distance_m;
    }
  }
  return farthest;
}

/// Why the estimate cannot be the rig's: somewhere in [first, last] it lies beyond either end
/// of the path by more than 20σ (Update::kMostInnovationSquared, as for an update), where
/// nothing lets it be; none when it stays within. Asked of the final estimate, smoothed or not:
/// on an uncalibrated spinning rail the heading rounds turned a forward run 15 m wide (within
/// its σ) into a smoothed one 1.2 m past the rail's end at σ 3 cm.
std::optional<std::string> outsideThePath(const std::vector<InertialSample>& samples, const PathSpec& path,
                                          const FilterResult& r, std::size_t first, std::size_t last) {
  const Eigen::Vector3d& d = path.direction_global;
  for (std::size_t k = first; k <= last && k < r.states.size(); ++k) {
    const double along_m = d.dot(r.states[k].nav.p_global_m);
    const double beyond_m = std::max(along_m - path.length_m, -along_m);
    const double variance_m2 = d.dot(r.position_covariance[k] * d);
    if (beyond_m <= 0 || beyond_m * beyond_m <= Update::kMostInnovationSquared * variance_m2) continue;
    std::ostringstream why;
    why.precision(3);
    why << "the estimate lay " << beyond_m << " m beyond " << (along_m > 0 ? "the path's end" : "the path's start")
        << " (length_m " << path.length_m << ") at " << samples[k].time_s << " s, " << beyond_m / std::sqrt(variance_m2)
        << " σ: the filter no longer describes its own error, or the path's length is not the rig's";
    return why.str();
  }
  return std::nullopt;
}

/// The samples of a static phase to use as still: one detection window less at each end but the
/// recording's start (the recording's end loses it too, 0.2 s of rest). Detected boundaries are
/// known to a window, and those set by hand are often detected ones kept (editing one boundary
/// marks every phase manual): a rest's last update reaching into the motion after it was 20 σ
/// from its prediction.
std::optional<SampleRange> stillSamples(const std::vector<InertialSample>& s, const Phase& phase) {
  const double margin = PhaseOptions{}.window_s;
  const double from = phase.start_s + (phase.kind == PhaseKind::PriorStatic ? 0.0 : margin);
  const double to = phase.end_s - margin;
  if (to <= from) return std::nullopt;
  return SampleRange{nearestSample(s, from), nearestSample(s, to)};
}

/// Whether a magnet peak at `time_s` was seen standing still beside a magnet, not passing it:
/// within a still stretch (inertially; a steady cruise is one too) the magnetometer's own
/// reading stays within its noise for up to a second either side. Stopped beside a magnet, the
/// magnets' field stands on a plateau, which the Earth field's removal at a drifting attitude
/// breaks into runs with maxima of their own (eleven in a 2 s stop on a rail, one fixed to the
/// magnet 5 cm away); a pass changes the reading by its peak within that second.
bool standingBesideAMagnet(const SensorStream& mag, double reading_noise_T,
                           const std::vector<std::pair<double, double>>& still_stretches, double time_s) {
  constexpr double kReach_s = 1.0;
  for (const auto& [from, to] : still_stretches) {
    if (time_s < from || time_s > to) continue;
    return magnetometerStandsStill(mag, reading_noise_T, std::max(from, time_s - kReach_s),
                                   std::min(to, time_s + kReach_s));
  }
  return false;
}

/// What a user reads of a static phase that moved (rest_stillness.hpp).
std::string movedRestNote(const Phase& phase, const RestStillness& rest) {
  std::string kind(phaseKindName(phase.kind));
  std::replace(kind.begin(), kind.end(), '_', ' ');
  std::ostringstream note;
  note << std::fixed << std::setprecision(2) << "the " << kind << " phase (" << phase.start_s << "–" << phase.end_s
       << " s) is not still: " << std::defaultfloat;
  note << "its rates spread by " << rest.rate_spread_radps << " rad/s and its specific force by "
       << rest.force_spread_mps2 << " m/s², beyond " << RestStillness::kMovedAbove << " times the sensors' noise ("
       << rest.rate_noise_radps << " rad/s, " << rest.force_noise_mps2
       << " m/s²); its zero-velocity and zero-rate updates are widened to that. Set the IMU down for a second or "
          "more, or give phases where it is, for narrower σ";
  return note.str();
}

/// When the accelerometer's magnitude first falls through half of gravity within `window_s` of
/// `around_s`: the exit of the pipe (the free fall's start), interpolated between samples; none
/// when it does not.
std::optional<double> freeFallStart(const std::vector<InertialSample>& s, double around_s, double gravity,
                                    double window_s) {
  const std::size_t from = nearestSample(s, around_s - window_s), to = nearestSample(s, around_s + window_s);
  for (std::size_t k = std::max<std::size_t>(from, 1); k <= to; ++k) {
    const double a = s[k - 1].specific_force_imu_mps2.norm(), b = s[k].specific_force_imu_mps2.norm();
    if (a >= 0.5 * gravity && b < 0.5 * gravity) {
      return s[k - 1].time_s + (s[k].time_s - s[k - 1].time_s) * (a - 0.5 * gravity) / (a - b);
    }
  }
  return std::nullopt;
}

Estimate3 estimate3(const Eigen::Vector3d& value, const Eigen::Matrix3d& covariance) {
  return {value, covariance.diagonal().cwiseMax(0.0).cwiseSqrt(), covariance};
}

class TrialObserver {
 public:
  TrialObserver(const std::vector<InertialSample>& samples, const std::optional<PathSpec>& path,
                const FilterSettings& settings, const MeasurementPlan& plan, std::vector<LandmarkFix>& fixes,
                double exit_time_s)
      : s_(samples), path_(path), settings_(settings), plan_(plan), fixes_(fixes), exit_time_s_(exit_time_s) {}

  void operator()(std::size_t k, Update& u) {
    stillUpdates(k, u);
    if (plan_.in_pipe && plan_.in_pipe->contains(k)) wallUpdate(k, u);
    for (; next_magnet_ < plan_.magnet_at.size() && plan_.magnet_at[next_magnet_].first == k; ++next_magnet_) {
      magnetUpdate(k, plan_.magnet_at[next_magnet_].second, u);
    }
    if (plan_.exit_at && *plan_.exit_at == k) exitUpdate(k, u);
    if (plan_.rests_on_axis_at && *plan_.rests_on_axis_at == k) {
      u.apply(onAxis(u.state(), path_->direction_global, settings_.rest_on_axis_sigma_m));
    }
  }

 private:
  void stillUpdates(std::size_t k, Update& u) {
    const auto range = std::find_if(plan_.still.begin(), plan_.still.end(),
                                    [&](const StillRange& r) { return r.samples.contains(k); });
    if (range == plan_.still.end()) {
      rate_sum_.setZero();
      rate_count_ = 0;
      return;
    }
    if (rate_count_ == 0) since_s_ = s_[k].time_s;
    rate_sum_ += s_[k].rate_imu_radps;
    ++rate_count_;
    const double span = s_[k].time_s - since_s_;
    if (span + 1e-9 < settings_.zero_velocity_interval_s && k != range->samples.last) return;
    const RestStillness& rest = range->stillness;
    u.apply(zeroVelocity(u.state(), std::hypot(settings_.zero_velocity_sigma_mps,
                                               rest.velocitySigma(settings_.zero_velocity_interval_s))));
    // The mean of n rate samples spaced h apart averages white noise over n·h seconds.
    const double averaged_s = std::max(span, 1e-3) * static_cast<double>(rate_count_) /
                              std::max<double>(1.0, static_cast<double>(rate_count_ - 1));
    u.apply(zeroRate(u.state(), rate_sum_ / static_cast<double>(rate_count_),
                     std::hypot(settings_.gyro_noise_density_radps_per_rthz / std::sqrt(averaged_s),
                                rest.rateSigma(settings_.zero_velocity_interval_s))));
    rate_sum_.setZero();
    rate_count_ = 0;
  }

  /// Once per zero-velocity interval: the truncation is repeated as the estimate moves, not at
  /// every sample.
  void wallUpdate(std::size_t k, Update& u) {
    const PathSpec& path = *path_;
    const Eigen::Vector3d& d = path.direction_global;
    if (s_[k].time_s < next_wall_s_ || d.dot(u.state().nav.p_global_m) > path.length_m) return;
    next_wall_s_ = s_[k].time_s + settings_.zero_velocity_interval_s;
    if (auto o = pipeWall(u.state(), u.covariance(), d, plan_.axis_limit_m)) u.apply(*o);
  }

  void magnetUpdate(std::size_t k, std::size_t index, Update& u) {
    LandmarkFix& fix = fixes_[index];
    const Eigen::Vector3d& d = path_->direction_global;
    const double dt = fix.peak.time_s - s_[k].time_s;
    const FilterState& x = u.state();
    const double along_mps = std::abs(d.dot(x.nav.v_global_mps));
    fix.timing_sigma_s = passTimingSigma_s(fix.peak, along_mps, settings_.magnet_offset_m);
    const double timing_s = std::hypot(fix.timing_sigma_s, plan_.pass_timing_sigma_s);
    const double sigma = std::hypot(plan_.pass_sigma_m, along_mps * timing_s);
    const auto pass = [&](double distance) { return magnetPass(x, d, dt, distance, sigma, settings_.magnet_offset_m); };
    const std::optional<Observation> probe = pass(0.0);
    if (!probe) {
      fix.reason = "moving across the path faster than along it";
      return;
    }
    const double predicted = probe->predicted[0];
    const double innovation_sigma = std::sqrt(u.innovationCovariance(*probe)(0, 0));
    fix.sigma_m = probe->sigma[0];
    if (const std::optional<double> placed = plan_.assigned[index]) {
      // A place given by an earlier run is checked against this run's prediction like any fix:
      // that run's estimate may have been pulled by a pass placed wrongly, and a place far from
      // what this run knows would be applied with the confidence of a good one.
      if (std::abs(*placed - predicted) > settings_.magnet_gate_sigmas * innovation_sigma) {
        std::ostringstream why;
        why << "placed at " << *placed << " m by an earlier run, but "
            << std::abs(*placed - predicted) / innovation_sigma << " σ from this run's predicted " << predicted << " m";
        fix.reason = why.str();
        return;
      }
      fix.distance_m = placed;
    } else {
      const Association a = associate(plan_.landmarks, predicted, innovation_sigma, settings_.magnet_gate_sigmas);
      fix.distance_m = a.distance_m;
      fix.reason = a.reason;
    }
    if (!fix.distance_m) return;
    fix.innovation_m = *fix.distance_m - predicted;
    u.apply(*pass(*fix.distance_m));
    fix.used = true;
  }

  void exitUpdate(std::size_t k, Update& u) {
    const Eigen::Vector3d& d = path_->direction_global;
    const double dt = exit_time_s_ - s_[k].time_s;
    const double h = k + 1 < s_.size() ? s_[k + 1].time_s - s_[k].time_s : s_[k].time_s - s_[k - 1].time_s;
    const double speed = std::abs(d.dot(u.state().nav.v_global_mps));
    const double sigma = std::hypot(settings_.exit_sigma_m, speed * kWithinIntervalSigma * h);
    u.apply(alongPath(u.state(), d, dt, path_->length_m, sigma));
  }

  const std::vector<InertialSample>& s_;
  const std::optional<PathSpec>& path_;
  const FilterSettings& settings_;
  const MeasurementPlan& plan_;
  std::vector<LandmarkFix>& fixes_;
  double exit_time_s_;
  std::size_t next_magnet_ = 0;
  Eigen::Vector3d rate_sum_ = Eigen::Vector3d::Zero();
  std::size_t rate_count_ = 0;
  double since_s_ = 0;
  double next_wall_s_ = -INFINITY;
};

/// The filter's start's σ: for each sensor error, a calibration's, or the device's as it comes.
InitialUncertainty initialUncertainty(const FilterSettings& s, const CalibratedErrors& calibrated) {
  InitialUncertainty sigma;
  sigma.position_m = s.initial_position_sigma_m;
  sigma.velocity_mps = s.zero_velocity_sigma_mps;
  sigma.accel_bias_mps2 =
      calibrated.accel_bias ? s.initial_accel_bias_sigma_mps2 : s.uncalibrated_accel_bias_sigma_mps2;
  sigma.gyro_bias_radps = s.initial_gyro_bias_sigma_radps;
  sigma.accel_matrix = calibrated.accel_matrix ? s.initial_accel_matrix_sigma : s.uncalibrated_accel_matrix_sigma;
  sigma.gyro_matrix = calibrated.gyro_matrix ? s.initial_gyro_matrix_sigma : s.uncalibrated_gyro_matrix_sigma;
  sigma.yaw_rad = s.initial_yaw_sigma_rad;
  return sigma;
}

/// What a user reads when the gyroscope's axes are not the accelerometer's (axis_agreement.hpp).
std::string axesNote(const AxisAgreement& axes) {
  std::ostringstream note;
  note.precision(2);
  note << std::fixed << "the gyroscope's axes are not the accelerometer's: the accelerometer's readings turned as they "
       << "would if the gyroscope's x, y and z were its " << axes.describe() << " (misfit " << axes.misfit_best_mps2
       << " m/s² over " << AxisAgreement::kSpan_s << " s, against " << axes.misfit_as_read_mps2
       << " with the axes as read, over " << axes.spans
       << " turns): every attitude, and the trajectory, would be wrong; give the axes in the calibration's gyroscope "
          "matrix (raw = M · true: its M times ";
  // raw = Sᵀ · true for the rates in the accelerometer's axes: Sᵀ, row-major.
  const Eigen::Matrix3d m = axes.gyroscope_to_accelerometer.transpose();
  note.precision(0);
  for (int i = 0; i < 9; ++i) note << (i == 0 ? "[" : ", ") << m(i / 3, i % 3);
  note << "]; imutrace-cli calibrate finds it from a calibration recording), or map the file's columns";
  return note.str();
}

/// What a user reads of a trial whose inertial sensors' errors a calibration did not all measure:
/// which, and the σ the filter gives them instead.
std::string uncalibratedNote(const CalibratedErrors& calibrated, double gravity_mps2, const InitialUncertainty& sigma) {
  std::vector<std::string> missing;
  std::ostringstream part;
  const auto add = [&](bool measured, const char* what, double sigma_shown, const char* unit) {
    if (measured) return;
    part.str("");
    part << what << " (σ " << sigma_shown << unit << ")";
    missing.push_back(part.str());
  };
  add(calibrated.accel_bias, "the accelerometer's bias", sigma.accel_bias_mps2, " m/s²");
  add(calibrated.accel_matrix, "the accelerometer's scale and misalignment", 100 * sigma.accel_matrix, " %");
  add(calibrated.gyro_matrix, "the gyroscope's scale and misalignment", 100 * sigma.gyro_matrix, " %");
  std::ostringstream note;
  note << "no calibration measured ";
  for (std::size_t i = 0; i < missing.size(); ++i) {
    note << (i == 0 ? "" : i + 1 == missing.size() ? " or " : ", ") << missing[i];
  }
  if (calibrated.gyro_bias && !calibrated.gyro_matrix) note << "; the gyroscope's calibration measured its bias only";
  note << " (the static phases read " << gravity_mps2
       << " m/s² of gravity): the filter allows the device's own errors there, so its σ are wide; calibrate the "
          "sensors (imutrace-cli calibrate, with turns between the poses for the gyroscope's) to narrow them";
  return note.str();
}

/// The estimates a result reports besides the trajectory, from the filter's last run: the final
/// position, the sensors' biases and scale errors at the final sample, the exit, and each fix's
/// residual.
void addEstimates(const std::vector<InertialSample>& samples, const std::optional<PathSpec>& path,
                  const FilterResult& filtered, ProcessResult& result) {
  const FilterState& final_state = filtered.states[result.final_sample];
  const ErrorCovariance& final_cov = filtered.full_covariance[0];
  result.final_position_m = estimate3(final_state.nav.p_global_m, final_cov.block<3, 3>(kPos, kPos));
  result.accel_bias_mps2 = estimate3(final_state.accel_bias_mps2, final_cov.block<3, 3>(kAccelBias, kAccelBias));
  result.gyro_bias_radps = estimate3(final_state.gyro_bias_radps, final_cov.block<3, 3>(kGyroBias, kGyroBias));
  // The scale errors: the matrices' diagonals (elements 0, 4 and 8 of each, column by column).
  const auto diagonalOf = [&](const Eigen::Matrix3d& m, int block) {
    Eigen::Matrix3d covariance;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) covariance(i, j) = final_cov(block + 4 * i, block + 4 * j);
    }
    return estimate3(m.diagonal(), covariance);
  };
  result.gyro_scale = diagonalOf(final_state.gyro_matrix_error, kGyroMatrix);
  result.accel_scale = diagonalOf(final_state.accel_matrix_error, kAccelMatrix);
  if (result.exit_sample) {
    const FilterState& at_exit = filtered.states[*result.exit_sample];
    const double dt = *result.exit_time_s - samples[*result.exit_sample].time_s;
    result.exit_position_m = estimate3(at_exit.nav.p_global_m + dt * at_exit.nav.v_global_mps,
                                       filtered.full_covariance[1].block<3, 3>(kPos, kPos));
  }
  if (!path) return;
  for (LandmarkFix& fix : result.landmarks) {
    if (!fix.distance_m) continue;
    const std::size_t k = nearestSample(samples, fix.peak.time_s);
    const auto at_peak =
        magnetPass(filtered.states[k], path->direction_global, fix.peak.time_s - samples[k].time_s, 0.0, 0.0, 0.0);
    if (at_peak) fix.residual_m = at_peak->predicted[0] - *fix.distance_m;
  }
}

/// A trajectory with a value that is not a finite number is no answer: said, with where.
std::optional<Diagnostic> nonFinite(const Trial& trial, const char* what, const Trajectory& t) {
  const auto at = t.firstNonFinite();
  if (!at) return std::nullopt;
  std::ostringstream why;
  why << "the " << what << " is not a finite number from " << *at
      << " s (a corrupt sample, or a value beyond the sensor's range?); no result is given";
  return Diagnostic{trial.name, 0, why.str()};
}

Trajectory trajectoryOf(const std::vector<InertialSample>& samples, const FilterResult& r) {
  Trajectory t;
  const std::size_t n = samples.size();
  t.time_s.resize(n);
  t.states.resize(n);
  t.accel_global_mps2.resize(n);
  t.sigma_position_m.resize(n);
  t.sigma_velocity_mps.resize(n);
  t.sigma_attitude_rad.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const FilterState& x = r.states[k];
    t.time_s[k] = samples[k].time_s;
    t.states[k] = x.nav;
    t.accel_global_mps2[k] = x.nav.q_global_imu * ((Eigen::Matrix3d::Identity() + x.accel_matrix_error) *
                                                   (samples[k].specific_force_imu_mps2 - x.accel_bias_mps2)) +
                             gravity_global_mps2(x.gravity_mps2);
    t.sigma_position_m[k] = r.position_covariance[k].diagonal().cwiseMax(0.0).cwiseSqrt();
    t.sigma_velocity_mps[k] = r.velocity_variance[k].cwiseMax(0.0).cwiseSqrt();
    t.sigma_attitude_rad[k] = r.attitude_variance[k].cwiseMax(0.0).cwiseSqrt();
  }
  return t;
}

/// The board's own solution beside the one it is compared with, and a note saying what it is.
void addDeviceFusion(const Trial& trial, const Trajectory& reference, ProcessResult& result) {
  result.device_fusion = deviceFusion(trial, reference, result.motion_start_sample);
  if (!result.device_fusion) return;
  result.notes.push_back(
      result.device_fusion->trajectory.size() > 0
          ? "device fusion: the board's attitude and its linear acceleration integrated twice, its frame turned onto "
            "the estimate's at the start of the motion; the board gives no uncertainty, so it has none"
          : "device fusion: the board's attitude only (no linear acceleration in the recording); no uncertainty");
}

/// The collisions the trajectory shows (kinetics.hpp), at the settings' threshold.
void addCollisions(const Trial& trial, const Trajectory& t, const std::optional<PathSpec>& path,
                   ProcessResult& result) {
  const SensorStream* accel = trial.specificForce();
  result.collisions =
      collisionsOf(t, result.gravity_mps2, result.settings.collision_threshold_g * kStandardGravity_mps2,
                   accel ? accel->saturated : std::vector<std::size_t>{}, result.phases, path);
}

}  // namespace

namespace stages {

Expected<ProcessPhases> processPhases(const std::vector<Phase>& phases, const std::string& trial_name) {
  const auto phaseOf = [&](PhaseKind kind) -> const Phase* {
    const auto it = std::find_if(phases.begin(), phases.end(), [&](const Phase& p) { return p.kind == kind; });
    return it == phases.end() ? nullptr : &*it;
  };
  ProcessPhases out{phaseOf(PhaseKind::PriorStatic), phaseOf(PhaseKind::Dynamic), phaseOf(PhaseKind::PosteriorStatic),
                    phaseOf(PhaseKind::FreeFall)};
  if (out.prior == nullptr || out.prior->end_s - out.prior->start_s < 0.5) {
    return Diagnostic{trial_name, 0,
                      "no prior static phase of 0.5 s or more to initialise from: the IMU must rest before it moves "
                      "(or give the phases in the trial file)"};
  }
  if (out.dynamic == nullptr) return Diagnostic{trial_name, 0, "no motion found after the prior static phase"};
  return out;
}

StillRange stillRangeOf(const std::vector<InertialSample>& samples, const SampleRange& r,
                        const FilterSettings& settings) {
  return StillRange{r, restStillness(samples, r.first, r.last, settings.accel_noise_density_mps2_per_rthz,
                                     settings.gyro_noise_density_radps_per_rthz)};
}

Rests restsOf(const std::vector<InertialSample>& samples, const ProcessPhases& phases, ProcessResult& result) {
  Rests rests;
  rests.prior_range = SampleRange{0, nearestSample(samples, phases.prior->end_s - PhaseOptions{}.window_s)};
  rests.prior_stillness = stillRangeOf(samples, rests.prior_range, result.settings).stillness;
  for (const Phase& p : result.phases) {
    if (p.kind != PhaseKind::PriorStatic && p.kind != PhaseKind::PosteriorStatic) continue;
    if (auto r = stillSamples(samples, p)) {
      rests.still.push_back(stillRangeOf(samples, *r, result.settings));
      if (rests.still.back().stillness.moved()) result.notes.push_back(movedRestNote(p, rests.still.back().stillness));
    } else {
      // (A prior static phase under 0.5 s is refused before: this is a posterior one.)
      std::ostringstream note;
      note << "the posterior static phase (" << p.start_s << "–" << p.end_s
           << " s) is too short to be a rest once its ends are left out (" << PhaseOptions{}.window_s
           << " s each, as detected boundaries are known to a window): no zero-velocity updates there";
      result.notes.push_back(note.str());
    }
  }
  return rests;
}

double gravityOf(const std::vector<InertialSample>& samples, const Rests& rests, const FilterSettings& settings) {
  if (settings.gravity_mps2 > 0) return settings.gravity_mps2;
  double sum = 0;
  std::size_t count = 0;
  for (const StillRange& r : rests.still) {
    for (std::size_t k = r.samples.first; k <= r.samples.last; ++k, ++count)
      sum += samples[k].specific_force_imu_mps2.norm();
  }
  return sum / static_cast<double>(count);
}

std::optional<Diagnostic> checkAxes(const std::vector<InertialSample>& samples, const TrialSetup& setup,
                                    const RestStillness& prior, ProcessResult& result) {
  const AxisAgreement axes = gyroscopeAxesAgainstAccelerometer(samples, result.gravity_mps2, prior.mean_rate_imu_radps);
  if (!axes.disagrees()) return std::nullopt;
  if (result.settings.check_axes)
    return Diagnostic{setup.source, 0, axesNote(axes) + " (to process it as read: check_axes=0)"};
  result.notes.push_back(axesNote(axes));
  return std::nullopt;
}

double exitAndMotionEnd(const std::vector<InertialSample>& samples, const std::optional<PathSpec>& path,
                        const ProcessPhases& phases, ProcessResult& result) {
  const Phase* free_fall = phases.free_fall;
  if (!path || !path->exit_at_end || free_fall == nullptr) return phases.dynamic->end_s;
  // The exit is the crossing within two windows of the fall's start; of a start set by hand,
  // within two and a half samples of it, or else the start as set (moving it moved nothing: the
  // exit snapped back to a crossing up to 0.4 s away). Any edit marks every phase manual, so a
  // note tells only of a start that moved the exit.
  const double detected_window_s = 2 * PhaseOptions{}.window_s;
  const auto crossing = freeFallStart(samples, free_fall->start_s, result.gravity_mps2, detected_window_s);
  result.exit_time_s = crossing.value_or(free_fall->start_s);
  if (free_fall->manual) {
    const std::size_t k = std::min(nearestSample(samples, free_fall->start_s), samples.size() - 2);
    const double h = samples[k + 1].time_s - samples[k].time_s;
    const auto near = freeFallStart(samples, free_fall->start_s, result.gravity_mps2, 2.5 * h);
    const double by_hand = near.value_or(free_fall->start_s);
    if (!crossing || std::abs(by_hand - *crossing) > 1e-9) {
      std::ostringstream note;
      note << "the exit is at " << by_hand
           << " s, the free fall's start set by hand (the specific force's fall through half of gravity "
           << (near ? "next to it" : "is not within 2.5 samples of it") << ")";
      if (crossing) note << ", not the crossing at " << *crossing << " s";
      result.notes.push_back(note.str());
    }
    result.exit_time_s = by_hand;
  }
  result.exit_sample = nearestSample(samples, *result.exit_time_s);
  return *result.exit_time_s;
}

double motionOnset(const std::vector<std::pair<double, double>>& still_stretches, const Phase& dynamic,
                   double motion_end_s, double yaw_alignment_s) {
  for (const auto& [from, to] : still_stretches) {
    if (from <= dynamic.start_s && dynamic.start_s < to)
      return to + 0.5 * yaw_alignment_s <= motion_end_s ? to : dynamic.start_s;
  }
  return dynamic.start_s;
}

std::optional<std::size_t> baselineAndHeading(const std::vector<InertialSample>& samples, const Phase& dynamic,
                                              double onset_s, double motion_end_s, const std::optional<PathSpec>& path,
                                              const Eigen::Vector3d& mean_force, const Eigen::Vector3d& mean_rate,
                                              ProcessResult& result) {
  const FilterSettings& settings = result.settings;
  // Integrated from two detection windows before the detected start: a smooth start looks still
  // for a while, and the speed gained then would be missed.
  result.baseline = integrateBaseline(samples, nearestSample(samples, dynamic.start_s - 2 * PhaseOptions{}.window_s),
                                      levelAttitude(mean_force, 0.0), mean_rate, result.gravity_mps2);
  std::optional<std::size_t> heading_from;
  if (path) {
    const std::size_t from = nearestSample(samples, onset_s),
                      to = nearestSample(samples, std::min(onset_s + settings.yaw_alignment_s, motion_end_s));
    heading_from = from;
    if (to > from) {
      result.heading_correction_rad = headingCorrection(
          result.baseline.states[to].p_global_m - result.baseline.states[from].p_global_m, path->direction_global);
    }
  }
  std::ostringstream note;
  if (result.heading_correction_rad) {
    turnHeading(result.baseline, *result.heading_correction_rad);
    note << "heading turned by " << *result.heading_correction_rad / kDegree_rad << "° so that the motion's first "
         << settings.yaw_alignment_s << " s runs along the path";
  } else {
    note << "heading: the IMU's own at the start ("
         << (path ? "the first motion gives no horizontal direction" : "no path in the trial file") << ")";
  }
  result.notes.push_back(note.str());
  return heading_from;
}

bool calibrated(const Trial& trial, const SensorStream* s) {
  return trial.usesCorrectedStreams() || (s && s->calibrated);
}

bool matrixCalibrated(const Trial& trial, const SensorStream* s) {
  return trial.usesCorrectedStreams() || (s && s->calibrated && s->matrix_calibrated);
}

MagnetEvidence magnetEvidence(const Trial& trial, const std::optional<PathSpec>& path, const Phase& prior,
                              const Trajectory& baseline) {
  // An uncalibrated magnetometer's hard-iron offset: tens of µT on a BMM150.
  constexpr double kUncalibratedOffsetSigma_T = 50e-6;
  MagnetEvidence out;
  out.magnetometer = path ? trial.magneticField() : nullptr;
  if (out.magnetometer == nullptr) return out;
  out.field = magnetsField(*out.magnetometer, baseline, prior.end_s - PhaseOptions{}.window_s,
                           calibrated(trial, out.magnetometer) ? 0.0 : kUncalibratedOffsetSigma_T);
  if (out.field) out.peaks = detectMagnetPeaks(out.magnetometer->time_s, out.field->field_T, out.field->threshold_T);
  return out;
}

MeasurementPlan measurementSchedule(const std::vector<InertialSample>& samples, const Trial& trial,
                                    const TrialSetup& setup, const ProcessPhases& phases, const Rests& rests,
                                    const MagnetEvidence& magnets,
                                    const std::vector<std::pair<double, double>>& still_stretches, double motion_end_s,
                                    ProcessResult& result) {
  const FilterSettings& settings = result.settings;
  const std::optional<PathSpec>& path = setup.path;
  const SensorStream* mag = magnets.magnetometer;
  MeasurementPlan plan;
  plan.still = rests.still;
  plan.landmarks = setup.landmark_distances_m;
  if (mag != nullptr) {
    const double alignment_s = std::hypot(mag->clock.offset_sigma_s, trial.specificForce()->clock.offset_sigma_s);
    // An uncalibrated magnetometer's hard iron turns with the IMU while the Earth's field, removed
    // as if it did not, stays: a turning IMU's pass peaks anywhere within its sample.
    const double peak_s = calibrated(trial, mag) ? 0.0 : 0.5 * mag->clock.period_s;
    plan.pass_timing_sigma_s = std::hypot(settings.magnet_timing_sigma_s, alignment_s, peak_s);
  }
  plan.pass_sigma_m = std::hypot(
      settings.magnet_sigma_m, magnetPeakShift_m(settings.magnet_tilt_max_deg * kDegree_rad, settings.magnet_offset_m));
  if (!plan.landmarks.empty() && path && mag == nullptr) {
    result.notes.push_back("landmarks given but no magnetometer: no magnet fixes");
  }
  if (!settings.use_zero_velocity) plan.still.clear();
  plan.axis_limit_m = path ? (path->inner_diameter_m > 0 ? 0.5 * path->inner_diameter_m : path->axis_tolerance_m) : 0;
  const Phase& dynamic = *phases.dynamic;
  if (path && settings.use_pipe && plan.axis_limit_m > 0) {
    plan.in_pipe = SampleRange{result.motion_start_sample,
                               result.exit_sample ? *result.exit_sample : nearestSample(samples, dynamic.end_s)};
  }
  // Stops within the motion. In a pipe or on a rail a steady cruise feels as still as a stop, so
  // only the magnetometer near a magnet can confirm one; without a path (an IMU worn or carried)
  // a still stretch is a stop, as a foot-mounted navigator takes it.
  const double window = PhaseOptions{}.window_s;
  if (settings.use_zero_velocity && (magnets.field || !path)) {
    for (const auto& [from, to] : still_stretches) {
      if (from < dynamic.start_s + window || to > motion_end_s - window) continue;
      if (path && !magnetometerConfirmsStill(*mag, *magnets.field, from + window, to - window)) continue;
      StillRange stop =
          stillRangeOf(samples, {nearestSample(samples, from + window), nearestSample(samples, to - window)}, settings);
      // A stop held by hand is found reaching into the turns either side: only the part where
      // its attitude holds is used.
      const bool held_by_hand = stop.stillness.moved();
      if (held_by_hand) {
        const auto [first, last] =
            unturnedPart(samples, stop.samples.first, stop.samples.last, settings.gyro_noise_density_radps_per_rthz);
        stop = stillRangeOf(samples, {first, last}, settings);
      }
      plan.still.push_back(stop);
      std::ostringstream note;
      note << "still from " << from << " to " << to << " s within the motion ("
           << (path ? "the magnetometer confirms it" : "no path: taken for a stop") << "): zero velocity used";
      if (held_by_hand) {
        note << " from " << samples[stop.samples.first].time_s << " to " << samples[stop.samples.last].time_s
             << " s, where its attitude holds";
      }
      if (stop.stillness.moved()) {
        note << ", widened as it moved (rates spread by " << stop.stillness.rate_spread_radps
             << " rad/s, the specific force by " << stop.stillness.force_spread_mps2 << " m/s²)";
      }
      result.notes.push_back(note.str());
    }
  }
  for (const MagnetPeak& peak : magnets.peaks) {
    LandmarkFix fix;
    fix.peak = peak;
    if (plan.landmarks.empty()) {
      fix.reason = "no landmarks in the trial file";
    } else if (!settings.use_magnets) {
      fix.reason = "magnet fixes switched off";
    } else if (peak.time_s < dynamic.start_s || peak.time_s > motion_end_s) {
      fix.reason = "outside the motion along the path";
    } else if (standingBesideAMagnet(*mag, magnets.field->reading_noise_T, still_stretches, peak.time_s)) {
      fix.reason = "the magnetometer's reading stands still around it: stopped near a magnet, not passing one";
    } else {
      plan.magnet_at.emplace_back(nearestSample(samples, peak.time_s), result.landmarks.size());
    }
    result.landmarks.push_back(fix);
  }
  if (result.exit_sample && settings.use_exit) plan.exit_at = result.exit_sample;
  if (path && !path->exit_at_end && phases.posterior && settings.use_rest_on_axis) {
    if (auto still = stillSamples(samples, *phases.posterior)) plan.rests_on_axis_at = still->first;
  }
  return plan;
}

FilterStart filterStart(const std::vector<InertialSample>& samples, const Trial& trial, const Rests& rests,
                        ProcessResult& result) {
  FilterStart start;
  start.calibrated_errors = {calibrated(trial, trial.specificForce()), matrixCalibrated(trial, trial.specificForce()),
                             calibrated(trial, trial.angularRate()), matrixCalibrated(trial, trial.angularRate())};
  start.sigma = initialUncertainty(result.settings, start.calibrated_errors);
  if (!start.calibrated_errors.all()) {
    result.notes.push_back(uncalibratedNote(start.calibrated_errors, result.gravity_mps2, start.sigma));
  }
  // The gyroscope's bias starts as the prior rest's mean rate. A rest that moved tells it only to
  // its rate's spread: a calibrated gyroscope keeps its calibration's bias, an uncalibrated one
  // the mean rate with that spread as σ.
  start.gyro_bias_imu_radps = rests.prior_stillness.mean_rate_imu_radps;
  // The start is levelled on the prior rest's mean reading; for a rest that moved, on its readings
  // in its first sample's frame (FirstFrameRest), and the first sample is not still.
  start.level_force_imu_mps2 = rests.prior_stillness.mean_force_imu_mps2;
  if (rests.prior_stillness.moved()) {
    if (start.calibrated_errors.gyro_bias) {
      start.gyro_bias_imu_radps.setZero();
      result.notes.push_back(
          "the gyroscope's bias is its calibration's: the prior static phase moved too much to tell it");
    } else {
      start.sigma.gyro_bias_radps = std::hypot(start.sigma.gyro_bias_radps, rests.prior_stillness.rate_spread_radps);
    }
    const FirstFrameRest held =
        firstFrameRest(samples, rests.prior_range.first, rests.prior_range.last, start.gyro_bias_imu_radps);
    start.level_force_imu_mps2 = held.level_force_imu_mps2;
    start.sigma.rest_turned_for_s = held.mean_time_s;
    start.sigma.velocity_mps = std::hypot(start.sigma.velocity_mps, held.velocity_spread_mps);
  }
  return start;
}

FilterProblem filterProblem(const std::vector<InertialSample>& samples, const Rests& rests,
                            const std::vector<bool>& clipped, const ProcessResult& result) {
  const FilterSettings& settings = result.settings;
  FilterProblem problem;
  problem.samples = &samples;
  const ProcessNoise noise{settings.accel_noise_density_mps2_per_rthz, settings.gyro_noise_density_radps_per_rthz,
                           settings.accel_bias_walk_mps2_per_s_rthz, settings.gyro_bias_walk_radps_per_s_rthz};
  ProcessNoise clipped_noise = noise;
  clipped_noise.accel_noise_density = settings.clipped_accel_noise_density_mps2_per_rthz;
  problem.noise = [&clipped, noise, clipped_noise](std::size_t k) {
    return clipped[k] || clipped[k + 1] ? clipped_noise : noise;
  };
  problem.smooth = settings.smoother;
  // A prior rest that moved turned the IMU: its mean reading is not where the motion was.
  if (!rests.prior_stillness.moved()) {
    problem.initial_rest =
        RestSpan{rests.prior_range.first, rests.prior_range.last, rests.prior_stillness.mean_force_imu_mps2,
                 rests.prior_stillness.mean_rate_imu_radps};
  }
  problem.full_covariance_at = {result.final_sample};
  if (result.exit_sample) problem.full_covariance_at.push_back(*result.exit_sample);
  return problem;
}

Expected<FilterResult> runFilters(const std::vector<InertialSample>& samples, const Trial& trial,
                                  const std::optional<PathSpec>& path, const FilterStart& start, FilterProblem& problem,
                                  MeasurementPlan& plan, std::optional<std::size_t> heading_from,
                                  std::size_t motion_end_sample, const ProcessOptions& options, ProcessResult& result) {
  const FilterSettings& settings = result.settings;
  const KnownGravity gravity = settings.gravity_mps2 > 0
                                   ? KnownGravity{settings.gravity_mps2, settings.gravity_sigma_mps2}
                                   : KnownGravity{kEarthGravity_mps2, kEarthGravitySigma_mps2};
  const std::vector<LandmarkFix> detected = result.landmarks;
  const auto run = [&] {
    result.landmarks = detected;
    TrialObserver observer(samples, path, settings, plan, result.landmarks, result.exit_time_s.value_or(0.0));
    problem.observer = [&observer](std::size_t k, Update& u) { observer(k, u); };
    ++result.filter_runs;
    FilterResult r = runFilter(problem);
    problem.observer = nullptr;  // the observer ends with this run
    return r;
  };
  problem.cancelled = options.cancelled;
  const auto stopped = [&] { return Diagnostic{trial.name, 0, std::string(kCancelled), true}; };
  // A run that was cancelled or diverged gives no estimate at all.
  const auto unusable = [&](const FilterResult& r) -> std::optional<Diagnostic> {
    if (r.cancelled) return stopped();
    if (!r.diverged) return std::nullopt;
    std::ostringstream why;
    why << "the filter diverged at " << samples[r.diverged->sample].time_s << " s: " << r.diverged->cause
        << "; no estimate is given (check the calibration, the phases and the filter settings)";
    return Diagnostic{trial.name, 0, why.str()};
  };
  if (options.cancelled && options.cancelled()) return stopped();
  // The heading from the base algorithm's first motion is off by about σ_b/|a| when an
  // uncalibrated IMU turns as it starts (its bias, levelled into the tilt at rest, then shows as
  // an acceleration). The smoothed estimate has learnt the biases: its own motion, to its
  // farthest point, gives the heading again, and the filter runs again from it while that turns
  // it by more than its σ.
  // An uncalibrated IMU's first run is linearised at no sensor errors, tenths of a m/s² and of a
  // percent from the truth: a spinning rail's forward run ends metres off, and its smoothed
  // estimate is not what a run linearised near the truth gives (its height within 3σ on 79 % of
  // the motion). Later runs start from what the smoothed estimate learnt of them (a Gauss–Newton
  // step, nextLinearisation) while that moves them by more than kRelinearise_sigmas of their
  // prior. A calibrated IMU's first run is near already, and later runs, whose prior is centred
  // on the earlier run's estimate, count some of the data twice (spinning rail: 99.1 → 97.9 %
  // along it within 3σ): it keeps its first. A recording without a path runs again too: turned
  // twice in the hand about the vertical, uncalibrated, its first run had 86 % of the motion
  // within 3σ (the simulator's hand-turns, 30 seeds; 100 % run again). (Measured before the rests
  // were levelled at their first sample, and while the gyroscope's matrix was taken as
  // calibrated, running sunsided's hand-held turns again took them from within 3σ to 3.5-6.4 σ.)
  constexpr int kRounds = 4;
  constexpr double kRelinearise_sigmas = 0.3;
  const bool relinearise = !start.calibrated_errors.all();
  if (relinearise) problem.full_covariance_at.push_back(0);  // last: the start, for nextLinearisation
  double heading_rad = result.heading_correction_rad.value_or(0.0);
  SensorErrorEstimate sensor_errors;
  FilterResult filtered;
  for (int round = 1;; ++round) {
    const InitialState initial = initialState(start.level_force_imu_mps2, start.gyro_bias_imu_radps, heading_rad,
                                              start.sigma, gravity, sensor_errors);
    problem.initial = initial.state;
    problem.initial_covariance = initial.covariance;
    plan.assigned.assign(detected.size(), std::nullopt);
    filtered = run();
    // A first run of an uncalibrated IMU whose linearisation at no sensor errors breaks (the
    // spinning rail's stop at B 24-28 σ from its prediction) runs again accepting every update,
    // only to say where the next run is linearised; that run, and every one after, is held to
    // its predictions again, and the seed's estimate is never a result.
    bool seed = false;
    if (round == 1 && relinearise && settings.smoother && filtered.diverged && filtered.diverged->beyond_prediction) {
      const FilterResult refused = std::move(filtered);
      problem.refuse_inconsistent_updates = false;
      filtered = run();
      problem.refuse_inconsistent_updates = true;
      if (filtered.cancelled) return stopped();
      if (filtered.diverged) return *unusable(refused);
      seed = true;
      std::ostringstream why;
      why << "the first run, linearised at no sensor errors, broke at " << samples[refused.diverged->sample].time_s
          << " s: run again accepting every update, as a seed";
      result.notes.push_back(why.str());
    }
    if (auto failure = unusable(filtered)) return *failure;
    // Passes the forward prediction could not place are placed again from the smoothed estimate,
    // which also knows what came after them; then the filter runs again, while that places more.
    constexpr int kAssociationRuns = 4;
    for (int again = 1; settings.smoother && !seed && again < kAssociationRuns; ++again) {
      bool placed_more = false;
      for (const auto& [k, i] : plan.magnet_at) {
        const LandmarkFix& fix = result.landmarks[i];
        if (fix.used) {
          plan.assigned[i] = fix.distance_m;
          continue;
        }
        // fix.sigma_m holds the pass's own σ (the magnet's offset included) from the forward run,
        // when that got so far.
        const double fix_sigma = fix.sigma_m > 0 ? fix.sigma_m : plan.pass_sigma_m;
        const auto probe = magnetPass(filtered.states[k], path->direction_global, fix.peak.time_s - samples[k].time_s,
                                      0.0, fix_sigma, 0.0);
        if (!probe) continue;
        const Eigen::Vector3d h_p = probe->H.block<1, 3>(0, kPos).transpose();
        const double sigma = std::sqrt(h_p.dot(filtered.position_covariance[k] * h_p) + fix_sigma * fix_sigma);
        // A pass placed before and not usable in the run since (its place gated off, or its
        // motion across the path) is placed again only where the newer estimate puts it elsewhere.
        if (auto a = associate(plan.landmarks, probe->predicted[0], sigma, settings.magnet_gate_sigmas);
            a.distance_m && a.distance_m != plan.assigned[i]) {
          plan.assigned[i] = a.distance_m;
          placed_more = true;
        }
      }
      if (!placed_more) break;
      filtered = run();
      if (auto failure = unusable(filtered)) return *failure;
    }
    if (round == kRounds || !settings.smoother) break;
    bool again = seed;
    if (result.heading_correction_rad) {
      // From the onset to the farthest point of the motion, not over the alignment's first part:
      // the smoothed estimate keeps its whole motion, and a carriage that rolls as it starts moves
      // across the path by a tenth of its way along it in that part (0.09 rad on a rolling rail).
      const std::size_t from = *heading_from;
      const auto turn =
          headingCorrection(filtered.states[farthestSample(filtered.states, from, motion_end_sample)].nav.p_global_m -
                                filtered.states[from].nav.p_global_m,
                            path->direction_global);
      if (turn && std::abs(*turn) > settings.initial_yaw_sigma_rad) {
        heading_rad += *turn;
        again = true;
        std::ostringstream refined;
        refined << "heading refined by " << *turn / kDegree_rad
                << "° from the estimate's own motion to its farthest point";
        result.notes.push_back(refined.str());
      }
    }
    if (relinearise) {
      const SensorErrorEstimate learnt =
          nextLinearisation(sensor_errors, filtered.states.front(), filtered.full_covariance.back(), start.sigma,
                            start.calibrated_errors);
      if (const double moved = relinearisationStep(sensor_errors, learnt, start.sigma);
          seed || moved > kRelinearise_sigmas) {
        sensor_errors = learnt;
        again = true;
        std::ostringstream relinearised;
        relinearised << "run again, linearised at the sensor errors the smoothed estimate learnt (a step of " << moved
                     << " σ of their prior)";
        result.notes.push_back(relinearised.str());
      }
    }
    if (!again) break;
  }
  return filtered;
}

}  // namespace stages

Expected<ProcessResult> processTrial(const Trial& trial, const TrialSetup& setup, const FilterSettings& settings,
                                     const ProcessOptions& options) {
  auto samples_or = inertialSamples(trial);
  if (!samples_or) return samples_or.error();
  const std::vector<InertialSample>& samples = *samples_or;
  auto trial_phases = trialPhases(trial, setup.phases_by_hand);
  if (!trial_phases) return trial_phases.error();
  ProcessResult result;
  result.settings = settings;
  result.phases = *trial_phases;
  const auto phases = processPhases(result.phases, trial.name);
  if (!phases) return phases.error();
  const std::optional<PathSpec>& path = setup.path;

  // Gravity and the rests.
  const Rests rests = restsOf(samples, *phases, result);
  result.gravity_mps2 = gravityOf(samples, rests, settings);
  if (trial.usesCorrectedStreams()) {
    result.notes.push_back(
        "processed from the board's corrected acceleration and angular velocity (a fusion recording: the board's own "
        "calibration is applied already)");
  }
  if (auto refused = checkAxes(samples, setup, rests.prior_stillness, result)) return *refused;

  // The motion's span, to the exit.
  result.motion_start_sample = nearestSample(samples, phases->dynamic->start_s);
  result.final_sample = phases->posterior ? nearestSample(samples, phases->posterior->end_s) : samples.size() - 1;
  if (phases->posterior == nullptr) {
    result.notes.push_back(
        "no posterior static phase (the recording ends in motion, or the phases set by hand leave it out): the "
        "final position is the last sample's");
  }
  const double motion_end_s = exitAndMotionEnd(samples, path, *phases, result);
  const std::size_t motion_end_sample = nearestSample(samples, motion_end_s);

  // The base algorithm, and the heading of both solutions from its first part of the motion.
  const std::vector<std::pair<double, double>> still_stretches = stillStretches(trial);
  const double onset_s = motionOnset(still_stretches, *phases->dynamic, motion_end_s, settings.yaw_alignment_s);
  const auto heading_from =
      baselineAndHeading(samples, *phases->dynamic, onset_s, motion_end_s, path,
                         rests.prior_stillness.mean_force_imu_mps2, rests.prior_stillness.mean_rate_imu_radps, result);
  if (auto failure = nonFinite(trial, "base algorithm", result.baseline)) return *failure;

  // The magnet passes (on a path), what the trial says they are, and the measurements' schedule.
  const MagnetEvidence magnets = magnetEvidence(trial, path, *phases->prior, result.baseline);
  if (options.baseline_only) {
    for (const MagnetPeak& peak : magnets.peaks)
      result.landmarks.push_back({.peak = peak, .reason = "base algorithm only"});
    addDeviceFusion(trial, result.baseline, result);
    addCollisions(trial, result.baseline, path, result);
    return result;
  }
  if (!setup.landmarks_origin.empty()) result.notes.push_back(setup.landmarks_origin);
  MeasurementPlan plan =
      measurementSchedule(samples, trial, setup, *phases, rests, magnets, still_stretches, motion_end_s, result);

  // The filter's runs, from the prior static phase.
  const FilterStart start = filterStart(samples, trial, rests, result);
  std::vector<bool> clipped(samples.size(), false);
  if (const SensorStream* accel = trial.specificForce()) {
    for (const std::size_t k : accel->saturated) clipped[k] = true;
  }
  FilterProblem problem = filterProblem(samples, rests, clipped, result);
  auto filtered =
      runFilters(samples, trial, path, start, problem, plan, heading_from, motion_end_sample, options, result);
  if (!filtered) return filtered.error();

  // The outputs.
  if (path && path->length_m > 0) {
    if (auto why = outsideThePath(samples, *path, *filtered, result.motion_start_sample, motion_end_sample))
      return Diagnostic{trial.name, 0,
                        *why + "; no estimate is given (check the calibration, the phases and the path)"};
  }
  result.updates = filtered->updates;
  result.estimate = trajectoryOf(samples, *filtered);
  if (auto failure = nonFinite(trial, "estimate", *result.estimate)) return *failure;
  addDeviceFusion(trial, *result.estimate, result);
  addEstimates(samples, path, *filtered, result);
  addCollisions(trial, *result.estimate, path, result);
  return result;
}

Expected<ProcessResult> processTrial(const Trial& trial, const TrialFile& file, const FilterSettings& settings,
                                     const ProcessOptions& options) {
  // The base algorithm alone gives the passes no landmark: no reference run to process for it.
  const std::vector<double> no_landmarks;
  auto setup = trialSetup(file, options.cancelled, options.baseline_only ? &no_landmarks : nullptr);
  if (!setup) return setup.error();
  return processTrial(trial, *setup, settings, options);
}

}  // namespace imutrace::nav
