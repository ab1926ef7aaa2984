#include "imutrace/nav/kinetics.hpp"

#include <algorithm>

#include "imutrace/conventions.hpp"

namespace imutrace::nav {

std::vector<Collision> collisionsOf(const Trajectory& t, double gravity_mps2, double threshold_mps2,
                                    const std::vector<std::size_t>& clipped_samples, const std::vector<Phase>& phases,
                                    const std::optional<PathSpec>& path) {
  const Eigen::Vector3d g = gravity_global_mps2(gravity_mps2);
  std::vector<bool> clipped(t.size(), false);
  for (const std::size_t k : clipped_samples) {
    if (k < clipped.size()) clipped[k] = true;
  }
  std::vector<Collision> out;
  std::optional<std::size_t> peak;
  for (std::size_t k = 0; k <= t.size(); ++k) {
    const double contact = k < t.size() ? (t.accel_global_mps2[k] - g).norm() : 0.0;
    if (contact > threshold_mps2) {
      if (!peak) out.push_back({.start_s = t.time_s[k]});
      Collision& c = out.back();
      c.end_s = t.time_s[k];
      c.clipped = c.clipped || clipped[k];
      if (!peak || contact > c.peak_mps2) {
        peak = k;
        c.peak_mps2 = contact;
      }
      continue;
    }
    if (!peak) continue;
    Collision& c = out.back();
    c.time_s = t.time_s[*peak];
    if (path) c.along_path_m = path->direction_global.dot(t.states[*peak].p_global_m);
    const auto in = std::find_if(phases.begin(), phases.end(),
                                 [&](const Phase& p) { return p.start_s <= c.time_s && c.time_s <= p.end_s; });
    if (in != phases.end()) c.phase = in->kind;
    peak.reset();
  }
  return out;
}

}  // namespace imutrace::nav
