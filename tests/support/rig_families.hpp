#pragma once
// The simulated rig families the benchmarks judge the estimator on: each rail as a round trip
// (A→B→A with a stop at B; the straight one also with magnets at any depth and moments any way),
// the pipe with 19 magnets and without, and the pipe with software stamps and lost packets.

#include <vector>

#include "imutrace/sim/simulator.hpp"

namespace imutrace::test {

struct RigFamily {
  const char* label;
  const char* scenario;
  sim::Parameters overrides;
};

inline std::vector<RigFamily> rigFamilies() {
  return {
      {"rail straight A-B-A", "rail-straight", {}},
      // Magnets as a lab might place them: 1-10 cm below the rail, their moments any way.
      {"rail straight A-B-A, magnets 1-10 cm, any way",
       "rail-straight",
       {{"magnet_depth_m", 0.01}, {"magnet_depth_max_m", 0.10}, {"magnet_tilt_max_deg", 180}}},
      {"rail roll A-B-A", "rail-roll", {}},
      {"rail spin A-B-A", "rail-spin", {}},
      {"pipe, 19 magnets", "pipe", {{"magnet_count", 19}}},
      {"pipe, no magnets", "pipe", {}},
      // Software stamps (symmetric noise σ 2 ms, one sample a packet) and 2 % of the packets lost.
      {"pipe, 19 magnets, lossy, symmetric stamps",
       "pipe",
       {{"magnet_count", 19},
        {"packet_samples", 1},
        {"latency_min_ms", 0},
        {"latency_max_ms", 0},
        {"timestamp_noise_ms", 2},
        {"lost_fraction", 0.02}}},
  };
}

}  // namespace imutrace::test
