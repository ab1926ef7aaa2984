// The clock model on families of simulated streams (one minute each, drift ±500 ppm): the worst
// rate error, gaps found with their place and length, invented, marked ambiguous, and samples
// given a wrong clock index. The bounds the tests hold are in tests/core/test_clock_model.cpp.
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "clock_families.hpp"

using imutrace::test::ClockFamily;

int main(int argc, char** argv) {
  const unsigned seeds = argc > 1 ? static_cast<unsigned>(std::atoi(argv[1])) : 20;
  std::vector<ClockFamily> families;
  for (const double loss : {0.0, 0.1, 0.2, 0.3}) {
    families.push_back({.name = "exact 10 ms grid, loss " + std::to_string(int(loss * 100)) + " % in runs 1-6",
                        .loss_fraction = loss,
                        .loss_run_max = 6,
                        .drift_ppm_max = 0});
    families.push_back({.name = "ms-rounded grid, loss " + std::to_string(int(loss * 100)) + " % in runs 1-6",
                        .loss_fraction = loss,
                        .loss_run_max = 6});
  }
  families.push_back({.name = "grid 1 kHz, ns stamps, 5 us noise, loss 1 %",
                      .noise_sigma_s = 5e-6,
                      .round_to_ms = false,
                      .loss_fraction = 0.01,
                      .loss_run_max = 40,
                      .rate_hz = 1000});
  families.push_back({.name = "packets of 3 on a grid (12.5 Hz), loss 5 %",
                      .packet = 3,
                      .loss_fraction = 0.05,
                      .loss_run_max = 2,
                      .rate_hz = 12.5});
  for (const std::size_t packet : {1, 2, 4}) {
    for (const double sigma : {0.5e-3, 1e-3, 2e-3}) {
      for (const double loss : {0.0, 0.1}) {
        char name[96];
        std::snprintf(name, sizeof name, "symmetric %.1f ms, packets %zu, loss %.0f %%", sigma * 1e3, packet,
                      loss * 100);
        families.push_back(
            {.name = name, .packet = packet, .noise_sigma_s = sigma, .loss_fraction = loss, .loss_run_max = 3});
      }
    }
    for (const double top : {0.018, 0.030}) {
      for (const double loss : {0.0, 0.1}) {
        char name[96];
        std::snprintf(name, sizeof name, "latency 2-%.0f ms, packets %zu, loss %.0f %%", top * 1e3, packet, loss * 100);
        families.push_back({.name = name,
                            .packet = packet,
                            .latency_max_s = top,
                            .latency_min_s = 0.002,
                            .loss_fraction = loss,
                            .loss_run_max = 3});
      }
    }
  }
  families.push_back(
      {.name = "beyond: symmetric 5 ms, loss 5 %", .noise_sigma_s = 5e-3, .loss_fraction = 0.05, .loss_run_max = 3});
  families.push_back(
      {.name = "beyond: symmetric 1 ms, loss 30 %", .noise_sigma_s = 1e-3, .loss_fraction = 0.3, .loss_run_max = 6});
  families.push_back({.name = "beyond: latency 2-30 ms, packets 1, loss 30 %",
                      .latency_max_s = 0.030,
                      .latency_min_s = 0.002,
                      .loss_fraction = 0.3,
                      .loss_run_max = 6});
  std::printf("%-46s %2s  %9s  %5s  %6s  %6s  %4s  %4s  %4s  %7s\n", "family (one minute each, drift ±500 ppm)", "n",
              "rate ppm", "gaps", "exact%", "length%", "inv", "amb", "bad", "index%");
  std::printf(
      "(exact: place and length; length: samples missing across the gap; inv: invented; amb: marked ambiguous;\n"
      " bad: wrong length, not marked; index: samples given a wrong clock index)\n");
  for (const ClockFamily& f : families)
    std::printf("%s\n", imutrace::test::describe(f, imutrace::test::runFamily(f, seeds)).c_str());
  return 0;
}
