#pragma once
/// \file import_options.hpp
/// Settings shared by the importers.

#include <cstddef>
#include <filesystem>

#include "imutrace/timing/clock_model.hpp"

namespace imutrace {

struct ImportOptions {
  /// Epochs may step back this much (burst reordering) before a stream is refused, seconds.
  double backwards_tolerance_s = 0.1;
  /// Skipped rows whose reason is kept, per stream (all are counted).
  std::size_t reported_rows = 10;
  ClockOptions clock;
  /// A folder of calibration files searched for the recording's board (by its MAC) when the
  /// recording names no calibration of its own; empty: none.
  std::filesystem::path calibrations_folder;
};

}  // namespace imutrace
