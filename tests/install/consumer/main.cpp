// Compiles a 90 deg turn (and a straight, where the curvature filter settles) with the installed
// library and prints where it heads at the end.
#include <cmath>
#include <cstdio>

#include <qpath/io/yaml/script_yaml.hpp>
#include <qpath/path/path_generator.hpp>
#include <qpath/version.hpp>

int main() {
  const qpath::Script script = qpath::parse_script(
      "commands:\n  - turn: {angle_deg: 90, radius_m: 10}\n  - straight: {length_m: 20}\n",
      "<consumer>");
  const qpath::Path path = qpath::generate_path(script);
  const Eigen::Vector3d T = path.samples.back().T();
  std::printf("qpath %s: %zu samples, end heading %.6f deg\n", qpath::kVersion, path.samples.size(),
              std::atan2(T.y(), T.x()) * 180.0 / M_PI);
  return 0;
}
