#include "imutrace/stream.hpp"

#include <algorithm>

namespace imutrace {

void LineMap::append(std::size_t sample, std::uint32_t line) {
  if (!runs_.empty()) {
    const Run& last = runs_.back();
    if (last.first_line + (sample - last.first_sample) == line) return;
  }
  runs_.push_back({sample, line});
}

std::uint32_t LineMap::lineOf(std::size_t sample) const {
  const auto after = std::upper_bound(runs_.begin(), runs_.end(), sample,
                                      [](std::size_t s, const Run& r) { return s < r.first_sample; });
  if (after == runs_.begin()) return 0;
  const Run& run = *(after - 1);
  return run.first_line + static_cast<std::uint32_t>(sample - run.first_sample);
}

}  // namespace imutrace
