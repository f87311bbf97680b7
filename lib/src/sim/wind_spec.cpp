#include "qpath/sim/wind_spec.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "qpath/source_location.hpp"

namespace qpath::sim {

std::vector<double> parse_number_list(const std::string& text, char sep, const std::string& what) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(sep, start);
    const std::string part = text.substr(start, end == std::string::npos ? end : end - start);
    try {
      std::size_t used = 0;
      if (part.find_first_not_of("0123456789+-.eE") != std::string::npos) {
        throw std::invalid_argument(part);  // (std::stod would read hexadecimal too)
      }
      out.push_back(std::stod(part, &used));
      if (used != part.size() || !std::isfinite(out.back())) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw InputError(fmt::format("{}: expected a number, got '{}' in '{}'", what, part, text));
    }
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

Eigen::Vector3d parse_wind_vector(const std::string& text, const std::string& what) {
  const std::vector<double> v = parse_number_list(text, ',', what);
  if (v.size() != 3) throw InputError(fmt::format("{}: expected \"N,E,D\", got '{}'", what, text));
  return {v[0], v[1], v[2]};
}

Gust parse_gust(const std::string& text, const std::string& what) {
  const std::size_t a = text.find(':');
  const std::size_t b = a == std::string::npos ? a : text.find(':', a + 1);
  if (b == std::string::npos) {
    throw InputError(fmt::format("{}: expected \"t0:duration:N,E,D\", got '{}'", what, text));
  }
  Gust g;
  g.start_s = parse_number_list(text.substr(0, a), ':', what + " start").at(0);
  g.duration_s = parse_number_list(text.substr(a + 1, b - a - 1), ':', what + " duration").at(0);
  g.amplitude_N_mps = parse_wind_vector(text.substr(b + 1), what + " amplitude");
  if (!(g.duration_s > 0.0)) throw InputError(what + ": duration must be > 0 s");
  return g;
}

Turbulence parse_turbulence(const std::string& text, std::uint64_t seed, const std::string& what) {
  const std::vector<double> t = parse_number_list(text, ':', what);
  if (t.size() > 2 || t[0] < 0.0 || (t.size() == 2 && !(t[1] > 0.0))) {
    throw InputError(fmt::format(
        "{}: expected \"SIGMA[:L]\" with SIGMA >= 0 m/s and L > 0 m, got '{}'", what, text));
  }
  Turbulence turbulence;
  turbulence.sigma_mps = t[0];
  if (t.size() == 2) turbulence.length_scale_m = t[1];
  turbulence.seed = seed;
  return turbulence;
}

}  // namespace qpath::sim
