#pragma once
// What the workbench's charts show, as plain data: the trial's streams and the processing's
// result turned into named lines (display units in the plot's unit), ±σ bands and labelled
// markers. No widgets: the charts draw these, and tests and exports read them.

#include <QColor>
#include <QString>
#include <vector>

#include "imutrace/nav/process.hpp"
#include "imutrace/trial.hpp"

namespace imutrace::ui {

struct PlotLine {
  QString name;
  QColor color;
  Qt::PenStyle style = Qt::SolidLine;
  std::vector<double> t_s, y;
};

struct PlotBand {  ///< a line's ±σ
  QString name;
  QColor color;
  std::vector<double> t_s, lower, upper;
};

struct PlotMarker {
  double t_s = 0, y = 0;
  QString label;
  bool accepted = true;  ///< drawn filled; else hollow
};

struct Plot {
  QString id;     ///< stable, used in exported file names: "accelerometer", "position", ...
  QString title;  ///< with the frame
  QString unit;   ///< of the y axis
  std::vector<PlotLine> lines;
  std::vector<PlotBand> bands;
  std::vector<PlotMarker> markers;
};

/// The ids of the plots every trial may have, in display order; a trial's other streams follow
/// them, by their names ("quaternion", "pressure", ...).
[[nodiscard]] const std::vector<QString>& plotIds();

/// The raw streams: accelerometer, gyroscope, magnetometer (per axis and magnitude), then every
/// other stream in its unit (the fusion's outputs, pressure, temperature, ...); and, with a
/// result, the magnets' passes on the magnetometer's magnitude, the global-frame acceleration,
/// velocity and position of the estimate (both with ±σ bands) beside the base algorithm's and
/// the board's own (device fusion), and the board's attitude against the estimate's. Plots
/// without data are left out.
[[nodiscard]] std::vector<Plot> plotsOf(const Trial& trial, const nav::ProcessResult* result);

}  // namespace imutrace::ui
