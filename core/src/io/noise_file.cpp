#include "imutrace/io/noise_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "imutrace/io/json_access.hpp"

namespace imutrace {

nlohmann::json toJson(const NoiseReport& r) {
  nlohmann::json j{{"format", "imutrace-noise"},
                   {"version", 1},
                   {"source", r.source},
                   {"record_s", r.record_s},
                   {"warnings", r.warnings}};
  nlohmann::json settings = nlohmann::json::object();
  for (const auto& s : r.sensors) {
    nlohmann::json sensor{{"unit", s.unit}};
    double n_sq = 0, k_sq = 0;
    for (int a = 0; a < 3; ++a) {
      const AllanTerms& t = s.terms[a];
      sensor["white_noise_density_per_rthz"].push_back(t.white_noise_density);
      sensor["bias_instability"].push_back(t.bias_instability);
      sensor["bias_instability_tau_s"].push_back(t.bias_instability_tau_s);
      sensor["rate_random_walk_per_s_rthz"].push_back(t.rate_random_walk);
      sensor["rate_random_walk_bound_per_s_rthz"].push_back(t.rate_random_walk_bound);
      for (const auto& w : t.warnings) sensor["warnings"].push_back(std::string("xyz").substr(a, 1) + ": " + w);
      n_sq += t.white_noise_density * t.white_noise_density / 3;
      const double walk = t.rate_random_walk > 0 ? t.rate_random_walk : t.rate_random_walk_bound;
      k_sq += walk * walk / 3;
    }
    j[s.name] = sensor;
    const bool accel = s.name == "accelerometer";
    // A term the curve gives as 0 (a reading flat within its quantisation) leaves the default.
    if (n_sq > 0)
      settings[accel ? "accel_noise_density_mps2_per_rthz" : "gyro_noise_density_radps_per_rthz"] = std::sqrt(n_sq);
    if (k_sq > 0)
      settings[accel ? "accel_bias_walk_mps2_per_s_rthz" : "gyro_bias_walk_radps_per_s_rthz"] = std::sqrt(k_sq);
  }
  j["filter_settings"] = settings;
  return j;
}

std::string curvesCsv(const NoiseReport& r) {
  std::string out = "tau_s";
  std::size_t rows = 0;
  for (const auto& s : r.sensors) {
    const std::string unit = s.unit == "m/s^2" ? "mps2" : s.unit == "rad/s" ? "radps" : s.unit;
    for (const char* axis : {"x", "y", "z"}) out += "," + s.name + "_" + axis + "_" + unit;
    rows = std::max(rows, s.curves[0].tau_s.size());
  }
  out += "\n";
  const auto longest = std::max_element(r.sensors.begin(), r.sensors.end(), [](const auto& a, const auto& b) {
    return a.curves[0].tau_s.size() < b.curves[0].tau_s.size();
  });
  char cell[64];
  for (std::size_t i = 0; i < rows; ++i) {
    std::snprintf(cell, sizeof cell, "%.6g", longest->curves[0].tau_s[i]);
    out += cell;
    for (const auto& s : r.sensors) {
      for (const auto& c : s.curves) {
        out += ",";
        // Streams of another rate have other cluster times: only matching τ are written.
        if (i < c.tau_s.size() && std::abs(c.tau_s[i] / longest->curves[0].tau_s[i] - 1) < 1e-6) {
          std::snprintf(cell, sizeof cell, "%.9g", c.deviation[i]);
          out += cell;
        }
      }
    }
    out += "\n";
  }
  return out;
}

}  // namespace imutrace

namespace imutrace::nav {

std::optional<Diagnostic> applyNoiseFile(FilterSettings& s, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Diagnostic{path, 0, "cannot open the noise file"};
  const auto parsed = parseJson({std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()}, path);
  if (!parsed) return parsed.error();
  const nlohmann::json& doc = *parsed;
  if (!doc.is_object() || memberOr<std::string>(doc, "format", "") != "imutrace-noise") {
    return Diagnostic{path, 0, "expected an imutrace-noise document (from imutrace-cli allan)"};
  }
  if (!doc.contains("filter_settings")) return Diagnostic{path, 0, "the noise file has no \"filter_settings\""};
  return applyJson(s, doc["filter_settings"], path);
}

}  // namespace imutrace::nav
