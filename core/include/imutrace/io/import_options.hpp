#pragma once
/// \file import_options.hpp
/// Settings shared by the importers.

#include <cstddef>

#include "imutrace/timing/clock_model.hpp"

namespace imutrace {

struct ImportOptions {
  /// Epochs may step back this much (burst reordering) before a stream is refused, seconds.
  double backwards_tolerance_s = 0.1;
  /// Skipped rows whose reason is kept, per stream (all are counted).
  std::size_t reported_rows = 10;
  ClockOptions clock;
};

}  // namespace imutrace
