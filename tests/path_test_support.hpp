#pragma once
// Helpers shared by the path tests: compile a script given as YAML text, angles, file paths.

#include <cmath>
#include <string>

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

}  // namespace qpath::test
