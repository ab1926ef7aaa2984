#include "imutrace/nav/kinetics.hpp"

#include <algorithm>
#include <cmath>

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
  // The run open at sample k, if one is, and its peak's sample (no std::optional: GCC's -O3
  // takes one held across the loop for maybe uninitialized).
  bool open = false;
  std::size_t peak = 0;
  const auto close = [&] {
    Collision& c = out.back();
    c.time_s = t.time_s[peak];
    if (path) c.along_path_m = path->direction_global.dot(t.states[peak].p_global_m);
    const auto in = std::find_if(phases.begin(), phases.end(),
                                 [&](const Phase& p) { return p.start_s <= c.time_s && c.time_s <= p.end_s; });
    if (in != phases.end()) c.phase = in->kind;
    open = false;
  };
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double contact = (t.accel_global_mps2[k] - g).norm();
    if (contact <= threshold_mps2) {
      if (open) close();
      continue;
    }
    if (!open) out.push_back({.start_s = t.time_s[k]});
    Collision& c = out.back();
    c.end_s = t.time_s[k];
    c.clipped = c.clipped || clipped[k];
    if (!open || contact > c.peak_mps2) {
      peak = k;
      c.peak_mps2 = contact;
    }
    open = true;
  }
  if (open) close();  // a run to the last sample
  return out;
}

const Collision* strongestCollision(const std::vector<Collision>& collisions) {
  const auto it = std::max_element(collisions.begin(), collisions.end(),
                                   [](const Collision& a, const Collision& b) { return a.peak_mps2 < b.peak_mps2; });
  return it == collisions.end() ? nullptr : &*it;
}

std::vector<double> forwardSpeedProfile(const Trajectory& t, const PathSpec& path, double from_s, double to_s) {
  std::vector<double> sum, count;
  const Eigen::Vector3d& d = path.direction_global;
  // A path without a length ends where the samples do; a trajectory far beyond its end (a base
  // algorithm's drift) gives no bins there.
  const double last_m = path.length_m > 0 ? path.length_m + kSpeedProfileBin_m : 1e4;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double along_mps = d.dot(t.states[k].v_global_mps), s_m = d.dot(t.states[k].p_global_m);
    if (t.time_s[k] < from_s || t.time_s[k] > to_s || !(along_mps > 0) || !(s_m >= 0 && s_m < last_m)) continue;
    const auto bin = static_cast<std::size_t>(s_m / kSpeedProfileBin_m);
    if (bin >= sum.size()) sum.resize(bin + 1, 0.0), count.resize(bin + 1, 0.0);
    sum[bin] += along_mps;
    count[bin] += 1;
  }
  for (std::size_t i = 0; i < sum.size(); ++i) sum[i] = count[i] > 0 ? sum[i] / count[i] : NAN;
  return sum;
}

}  // namespace imutrace::nav
