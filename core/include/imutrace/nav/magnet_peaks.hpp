#pragma once
/// \file magnet_peaks.hpp
/// Passes of the magnets along the path, found on the magnetometer's own samples (never
/// resampled).
///
/// The magnets' field is the calibrated reading minus the Earth's field turned into the IMU
/// frame by the attitude at that instant. Its magnitude peaks where the IMU passes closest to a
/// magnet; the magnitude of the raw reading would not: there the magnet's field adds to the
/// Earth's, and its horizontal part shifts the peak (3 mm for the thesis's magnets 30 mm below a
/// path along the Earth's horizontal field). A pass is a maximum above the threshold that stands
/// out of its run of samples above it by the threshold again (two passes of one magnet, with a
/// stop near it between them, make one run with two such maxima); its
/// time is the vertex of the parabola through the largest sample and its neighbours, and a pass
/// seen in fewer than three samples is timed with the σ of a uniform position in its sample.
/// The vertex is as good as the samples resolve the peak: a pass at 3 m/s, sampled every 12 cm,
/// of a magnet 3 cm from the track is timed to a fifth of a sample, at 0.5 m/s to a twentieth
/// (passTimingSigma_s).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "imutrace/conventions.hpp"
#include "imutrace/nav/baseline.hpp"
#include "imutrace/stream.hpp"

namespace imutrace::nav {

/// σ of an instant known only to lie within one sample interval, in intervals: 1/√12.
inline constexpr double kWithinIntervalSigma = 0.28867513459;

struct MagnetPeak {
  double time_s = 0;             ///< trial time of the peak
  double excess_T = 0;           ///< the magnets' field at the peak
  std::size_t samples = 0;       ///< magnetometer samples in the run above the threshold
  double sample_interval_s = 0;  ///< the magnetometer's sample spacing about the peak
  bool interpolated = false;     ///< the time is a parabola's vertex (three samples or more)
};

/// σ of a pass's time: within its sample (1/√12 of it) when not interpolated; else the RMS error,
/// over every phase of the samples, of the vertex of a parabola through three samples of a
/// dipole's field (|B| ∝ (a² + x²)^(−3/2)) passing at `offset_m` from the track at
/// `along_speed_mps` (the parabola is exact only where the samples resolve the peak).
[[nodiscard]] double passTimingSigma_s(const MagnetPeak& peak, double along_speed_mps, double offset_m);

/// The passes: runs of `field_T` above `threshold_T`.
[[nodiscard]] std::vector<MagnetPeak> detectMagnetPeaks(const std::vector<double>& time_s,
                                                        const std::vector<double>& field_T, double threshold_T);

/// The magnets' field along a trial, with the noise measured while the IMU rests before
/// `rest_until_s` and the attitude from `attitude` (the base algorithm). The Earth's field
/// (global frame) is the rest's reading; with `offset_sigma_T` > 0 (an uncalibrated
/// magnetometer: the prior σ of its hard-iron offset per axis) a constant offset is fitted over
/// the whole trial and the Earth's field is the rest's reading less it. The threshold is ten
/// noise σ, or a tenth of the field the rest reads (offset included) if larger (calibration
/// residuals turn with the IMU).
struct MagnetsField {
  std::vector<double> field_T;  ///< per magnetometer sample
  double threshold_T = 0;
  double reading_noise_T = 0;                          ///< σ of one component of a reading at rest
  Eigen::Vector3d offset_T = Eigen::Vector3d::Zero();  ///< the fitted hard-iron offset, IMU frame
};
[[nodiscard]] std::optional<MagnetsField> magnetsField(const SensorStream& magnetometer, const Trajectory& attitude,
                                                       double rest_until_s, double offset_sigma_T = 0);

/// Whether the magnetometer's reading (its own, not the magnets' field, which the attitude's
/// drift moves) stays within its noise over [from, to], in five samples or more.
[[nodiscard]] bool magnetometerStandsStill(const SensorStream& magnetometer, double reading_noise_T, double from_s,
                                           double to_s);

/// Whether the IMU stands still over [from, to] by the magnetometer: near a magnet (its field
/// above the threshold) moving would change the reading, so a reading that stays within its
/// noise there tells a stop from a steady cruise, which the inertial sensors cannot.
[[nodiscard]] bool magnetometerConfirmsStill(const SensorStream& magnetometer, const MagnetsField& field, double from_s,
                                             double to_s);

/// The landmark given to a pass, or why there is none.
struct Association {
  std::optional<double> distance_m;
  std::string reason;
};

/// The landmark of a pass predicted at `predicted_m` along the path with σ `sigma_m` (its own
/// included): the nearest, unless it lies beyond `gate` σ, or a second one lies within the gate
/// and is not at least a hundred times less likely than the nearest.
[[nodiscard]] Association associate(const std::vector<double>& landmarks_m, double predicted_m, double sigma_m,
                                    double gate);

}  // namespace imutrace::nav
