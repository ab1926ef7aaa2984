#include "imutrace/phases/phase_edits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace imutrace {
namespace {

/// Edges closer than this are the same boundary (times come from a GUI and from JSON).
constexpr double kSameEdge_s = 1e-6;

bool same(double a, double b) {
  return std::abs(a - b) < kSameEdge_s;
}

Expected<std::vector<Phase>> finished(const Trial& trial, std::vector<Phase> phases) {
  for (Phase& p : phases) {
    p.manual = true;
    measurePhase(trial, p);
  }
  return phases;
}

Diagnostic refused(const Trial& trial, const std::string& why) {
  return Diagnostic{trial.name, 0, why};
}

}  // namespace

std::pair<double, double> trialTimeSpan(const Trial& trial) {
  double first = std::numeric_limits<double>::infinity(), last = -first;
  for (const SensorStream& s : trial.streams) {
    if (s.time_s.empty()) continue;
    first = std::min(first, s.time_s.front());
    last = std::max(last, s.time_s.back());
  }
  return first <= last ? std::pair{first, last} : std::pair{0.0, 0.0};
}

Expected<std::vector<Phase>> moveBoundary(const Trial& trial, std::vector<Phase> phases, double from_s, double to_s) {
  // The moved edge may go as far as the nearest other edge of the phases it bounds allows.
  const auto [span_start, span_end] = trialTimeSpan(trial);
  double lowest = span_start, highest = span_end;
  bool found = false;
  for (const Phase& p : phases) {
    if (same(p.end_s, from_s)) {
      lowest = std::max(lowest, p.start_s + kShortestPhase_s);
      found = true;
    }
    if (same(p.start_s, from_s)) {
      highest = std::min(highest, p.end_s - kShortestPhase_s);
      found = true;
    }
    // A phase wholly before or after the edge stops it at its own edge.
    if (p.end_s < from_s - kSameEdge_s) lowest = std::max(lowest, p.end_s);
    if (p.start_s > from_s + kSameEdge_s) highest = std::min(highest, p.start_s);
  }
  if (!found) {
    std::ostringstream why;
    why << "no phase starts or ends at " << from_s << " s";
    return refused(trial, why.str());
  }
  const double to = std::clamp(to_s, lowest, std::max(lowest, highest));
  for (Phase& p : phases) {
    if (same(p.end_s, from_s)) p.end_s = to;
    if (same(p.start_s, from_s)) p.start_s = to;
  }
  return finished(trial, std::move(phases));
}

Expected<std::vector<Phase>> splitPhase(const Trial& trial, std::vector<Phase> phases, double at_s) {
  if (phases.empty()) {
    const auto [start_s, end_s] = trialTimeSpan(trial);
    phases.push_back(Phase{.kind = PhaseKind::Dynamic, .start_s = start_s, .end_s = end_s});
  }
  const auto it = std::find_if(phases.begin(), phases.end(), [&](const Phase& p) {
    return at_s >= p.start_s + kShortestPhase_s && at_s <= p.end_s - kShortestPhase_s;
  });
  if (it == phases.end()) {
    std::ostringstream why;
    why << "no phase to split at " << at_s << " s (it must lie inside one, " << kShortestPhase_s
        << " s or more from its ends)";
    return refused(trial, why.str());
  }
  Phase second = *it;
  second.start_s = at_s;
  it->end_s = at_s;
  phases.insert(it + 1, second);
  return finished(trial, std::move(phases));
}

Expected<std::vector<Phase>> removePhase(const Trial& trial, std::vector<Phase> phases, std::size_t index) {
  if (index >= phases.size()) return refused(trial, "no such phase to remove");
  const Phase gone = phases[index];
  if (index > 0 && same(phases[index - 1].end_s, gone.start_s)) {
    phases[index - 1].end_s = gone.end_s;
  } else if (index + 1 < phases.size() && same(phases[index + 1].start_s, gone.end_s)) {
    phases[index + 1].start_s = gone.start_s;
  }
  phases.erase(phases.begin() + static_cast<std::ptrdiff_t>(index));
  return finished(trial, std::move(phases));
}

Expected<std::vector<Phase>> setPhaseKind(const Trial& trial, std::vector<Phase> phases, std::size_t index,
                                          PhaseKind kind) {
  if (index >= phases.size()) return refused(trial, "no such phase");
  phases[index].kind = kind;
  return finished(trial, std::move(phases));
}

}  // namespace imutrace
