#pragma once
// Helpers shared by the path tests: compile a script given as YAML text, angles, file paths,
// thinned profiles.

#include <cmath>
#include <string>

#include "qpath/feasibility/speed_profile.hpp"
#include "qpath/io/yaml/script_yaml.hpp"
#include "qpath/path/path_generator.hpp"

namespace qpath::test {

inline Path compile(const std::string& yaml, std::optional<double> step_m = std::nullopt) {
  GenerateOptions options;
  options.step_m = step_m;
  return generate_path(parse_script(yaml, "test.yaml"), options);
}

inline std::string source_path(const std::string& relative) {
  return std::string(QPATH_SOURCE_DIR) + "/" + relative;
}

inline double heading_rad(const PathSample& s) {
  return std::atan2(s.T().y(), s.T().x());
}
inline double climb_rad(const PathSample& s) {
  return std::asin(-s.T().z());
}

//! Every n-th point of a profile (from the first), its planned columns with it.
inline SpeedProfile every_nth_point(const SpeedProfile& p, std::size_t n) {
  SpeedProfile out;
  for (std::size_t i = 0; i < p.l_m.size(); i += n) {
    out.l_m.push_back(p.l_m[i]);
    out.speed_mps.push_back(p.speed_mps[i]);
    if (p.planned()) {
      out.accel_mps2.push_back(p.accel_mps2[i]);
      out.jerk_mps3.push_back(p.jerk_mps3[i]);
    }
  }
  return out;
}

}  // namespace qpath::test
