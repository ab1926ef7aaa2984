#include "imutrace/ui/chart_data.hpp"

#include <algorithm>
#include <cmath>

#include "imutrace/conventions.hpp"

namespace imutrace::ui {
namespace {

const QColor kAxisColors[3] = {QColor(214, 39, 40), QColor(44, 160, 44), QColor(31, 119, 180)};
const QColor kMagnitudeColor(30, 30, 30);
const char* const kAxisNames[3] = {"x", "y", "z"};

/// Lines x, y, z (and the magnitude) of a three-axis stream, values times `scale`.
std::vector<PlotLine> streamLines(const SensorStream& s, double scale, bool magnitude) {
  std::vector<PlotLine> lines(magnitude ? 4 : 3);
  for (int a = 0; a < 3; ++a) lines[a] = {kAxisNames[a], kAxisColors[a], Qt::SolidLine, s.time_s, {}};
  if (magnitude) lines[3] = {"|·|", kMagnitudeColor, Qt::SolidLine, s.time_s, {}};
  for (PlotLine& l : lines) l.y.reserve(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Eigen::Vector3d v = s.vector3(k) * scale;
    for (int a = 0; a < 3; ++a) lines[a].y.push_back(v[a]);
    if (magnitude) lines[3].y.push_back(v.norm());
  }
  return lines;
}

/// The times of a trajectory's samples up to `last`: what follows the trial's end (handling)
/// is not estimated, and its drift must not set a chart's scale.
std::vector<double> timesUpTo(const nav::Trajectory& tr, std::size_t last) {
  return {tr.time_s.begin(), tr.time_s.begin() + static_cast<std::ptrdiff_t>(std::min(last + 1, tr.size()))};
}

/// Lines of a trajectory's vectors (picked by `of`) per axis up to sample `last`, with a name
/// suffix and style.
template <typename Of>
std::vector<PlotLine> trajectoryLines(const nav::Trajectory& tr, std::size_t last, Of&& of, const QString& suffix,
                                      Qt::PenStyle style, int alpha) {
  std::vector<PlotLine> lines(3);
  for (int a = 0; a < 3; ++a) {
    QColor c = kAxisColors[a];
    c.setAlpha(alpha);
    lines[a] = {QString(kAxisNames[a]) + suffix, c, style, timesUpTo(tr, last), {}};
    lines[a].y.reserve(lines[a].t_s.size());
  }
  for (std::size_t k = 0; k < lines[0].t_s.size(); ++k) {
    const Eigen::Vector3d v = of(k);
    for (int a = 0; a < 3; ++a) lines[a].y.push_back(v[a]);
  }
  return lines;
}

double interpolate(const std::vector<double>& t, const std::vector<double>& y, double at) {
  const auto it = std::lower_bound(t.begin(), t.end(), at);
  if (it == t.begin()) return y.front();
  if (it == t.end()) return y.back();
  const std::size_t k = static_cast<std::size_t>(it - t.begin());
  const double u = (at - t[k - 1]) / (t[k] - t[k - 1]);
  return y[k - 1] + u * (y[k] - y[k - 1]);
}

/// ±σ bands per axis around the estimate's `of` (velocity or position).
template <typename Of>
void addBands(Plot& plot, const nav::Trajectory& estimate, std::size_t last, const std::vector<Eigen::Vector3d>& sigma,
              Of&& of) {
  for (int a = 0; a < 3; ++a) {
    QColor c = kAxisColors[a];
    c.setAlpha(50);
    PlotBand band{QString("%1 ±σ").arg(kAxisNames[a]), c, timesUpTo(estimate, last), {}, {}};
    for (std::size_t k = 0; k < band.t_s.size(); ++k) {
      const double v = of(estimate.states[k])[a], s = sigma[k][a];
      band.lower.push_back(v - s);
      band.upper.push_back(v + s);
    }
    plot.bands.push_back(std::move(band));
  }
}

void append(std::vector<PlotLine>& to, std::vector<PlotLine> lines) {
  for (PlotLine& l : lines) to.push_back(std::move(l));
}

const QColor kFourthColor(148, 103, 189);

/// How a stream other than the three raw sensors is shown: its title and the unit its values
/// are drawn in (SI, but angles in degrees, pressure in hPa, temperature in °C).
struct StreamView {
  QString title, unit;
  double scale = 1, offset = 0;
};

StreamView viewOf(const SensorStream& s) {
  const QString name = QString::fromStdString(s.name);
  switch (s.kind) {
    case SensorKind::OrientationQuaternion:
      return {"Board's orientation quaternion (fusion)", "", 1};
    case SensorKind::EulerAngles:
      return {"Board's Euler angles (fusion)", "°", 1 / kDegree_rad};
    case SensorKind::LinearAcceleration:
      return {"Board's linear acceleration (fusion, IMU frame)", "m/s²", 1};
    case SensorKind::Gravity:
      return {"Board's gravity (fusion, IMU frame)", "m/s²", 1};
    case SensorKind::CorrectedAcceleration:
      return {"Corrected acceleration (fusion, IMU frame)", "m/s²", 1};
    case SensorKind::CorrectedAngularVelocity:
      return {"Corrected angular velocity (fusion, IMU frame)", "rad/s", 1};
    case SensorKind::CorrectedMagneticField:
      return {"Corrected magnetic field (fusion, IMU frame)", "µT", 1e6};
    case SensorKind::Pressure:
      return {"Pressure", "hPa", 1e-2};
    case SensorKind::Temperature:
      return {"Temperature", "°C", 1, -273.15};
    default:
      return {name, QString::fromStdString(s.unit), 1};
  }
}

/// A line per channel of any stream, in its view's unit.
Plot streamPlot(const SensorStream& s) {
  const StreamView view = viewOf(s);
  Plot p{QString::fromStdString(s.name), view.title, view.unit};
  const std::size_t channels = s.channels();
  for (std::size_t c = 0; c < channels; ++c) {
    const QColor color = channels == 1 ? kMagnitudeColor
                         : c < 3       ? kAxisColors[channels == 4 && c > 0 ? c - 1 : c]
                                       : kFourthColor;
    PlotLine line{QString::fromStdString(s.channel_names[c]),
                  channels == 4 && c == 0 ? kMagnitudeColor : color,
                  Qt::SolidLine,
                  s.time_s,
                  {}};
    line.y.reserve(s.size());
    for (std::size_t k = 0; k < s.size(); ++k) line.y.push_back(view.scale * s.value(k, c) + view.offset);
    p.lines.push_back(std::move(line));
  }
  return p;
}

}  // namespace

const std::vector<QString>& plotIds() {
  static const std::vector<QString> ids{"accelerometer", "gyroscope", "magnetometer", "magnets",
                                        "acceleration",  "velocity",  "position",     "attitude-difference"};
  return ids;
}

std::vector<Plot> plotsOf(const Trial& trial, const nav::ProcessResult* result) {
  std::vector<Plot> plots;
  const SensorStream* accel = trial.find(SensorKind::Accelerometer);
  const SensorStream* gyro = trial.find(SensorKind::Gyroscope);
  const SensorStream* mag = trial.find(SensorKind::Magnetometer);
  if (accel) plots.push_back({"accelerometer", "Accelerometer (IMU frame)", "m/s²", streamLines(*accel, 1, true)});
  if (gyro) plots.push_back({"gyroscope", "Gyroscope (IMU frame)", "rad/s", streamLines(*gyro, 1, false)});
  if (mag) plots.push_back({"magnetometer", "Magnetometer (IMU frame)", "µT", streamLines(*mag, 1e6, true)});
  // Every other stream in its own unit: the fusion's outputs, pressure, temperature, ...
  for (const SensorStream& s : trial.streams) {
    if (&s != accel && &s != gyro && &s != mag && s.size() > 0) plots.push_back(streamPlot(s));
  }
  if (result == nullptr) return plots;

  if (mag && !result->landmarks.empty()) {
    Plot magnets{"magnets", "Magnet passes on the magnetometer's magnitude", "µT"};
    magnets.lines.push_back(std::move(streamLines(*mag, 1e6, true)[3]));
    const PlotLine& magnitude = magnets.lines.front();
    for (const nav::LandmarkFix& fix : result->landmarks) {
      PlotMarker m{fix.peak.time_s, interpolate(magnitude.t_s, magnitude.y, fix.peak.time_s), {}, fix.used};
      m.label = fix.distance_m ? QString::number(*fix.distance_m, 'f', 3) + " m" : QString("–");
      magnets.markers.push_back(m);
    }
    plots.push_back(std::move(magnets));
  }

  const nav::Trajectory* estimate = result->estimate ? &*result->estimate : nullptr;
  const nav::Trajectory& base = result->baseline;
  const nav::Trajectory* fusion = result->device_fusion && result->device_fusion->trajectory.size() > 0
                                      ? &result->device_fusion->trajectory
                                      : nullptr;
  const std::size_t last = result->final_sample;
  const auto add = [&](const QString& id, const QString& title, const QString& unit, auto&& of) {
    Plot p{id, title, unit};
    if (estimate)
      append(p.lines, trajectoryLines(
                          *estimate, last, [&](std::size_t k) { return of(*estimate, k); }, "", Qt::SolidLine, 255));
    append(p.lines, trajectoryLines(
                        base, last, [&](std::size_t k) { return of(base, k); }, " base",
                        estimate ? Qt::DashLine : Qt::SolidLine, estimate ? 150 : 255));
    if (fusion)
      append(p.lines, trajectoryLines(
                          *fusion, last, [&](std::size_t k) { return of(*fusion, k); }, " fusion", Qt::DotLine, 200));
    plots.push_back(std::move(p));
  };
  add("acceleration", "Acceleration (global frame, gravity removed)", "m/s²",
      [](const nav::Trajectory& tr, std::size_t k) { return tr.accel_global_mps2[k]; });
  add("velocity", "Velocity (global frame)", "m/s",
      [](const nav::Trajectory& tr, std::size_t k) { return tr.states[k].v_global_mps; });
  add("position", "Position (global frame)", "m",
      [](const nav::Trajectory& tr, std::size_t k) { return tr.states[k].p_global_m; });
  if (estimate && !estimate->sigma_position_m.empty()) {
    addBands(plots[plots.size() - 2], *estimate, last, estimate->sigma_velocity_mps,
             [](const nav::NavState& s) { return s.v_global_mps; });
    addBands(plots.back(), *estimate, last, estimate->sigma_position_m,
             [](const nav::NavState& s) { return s.p_global_m; });
  }
  if (result->device_fusion) {
    // The board's attitude against the estimate's (device_fusion.hpp).
    const nav::DeviceFusion& f = *result->device_fusion;
    Plot p{"attitude-difference",
           "Board's attitude against the estimate's (heading relative to the motion's first second)", "°"};
    PlotLine tilt{"tilt", kAxisColors[0], Qt::SolidLine, f.time_s, {}},
        heading{"heading", kAxisColors[2], Qt::SolidLine, f.time_s, {}};
    for (std::size_t k = 0; k < f.time_s.size(); ++k) {
      tilt.y.push_back(f.tilt_difference_rad[k] / kDegree_rad);
      heading.y.push_back(f.heading_difference_rad[k] / kDegree_rad);
    }
    p.lines = {std::move(tilt), std::move(heading)};
    plots.push_back(std::move(p));
  }
  return plots;
}

}  // namespace imutrace::ui
