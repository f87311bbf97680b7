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
      const std::string got = part.empty() ? "nothing" : fmt::format("'{}'", part);
      const std::string in = part == text ? "" : fmt::format(" in '{}'", text);
      throw InputError(fmt::format("{}: expected a number, got {}{}", what, got, in));
    }
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

Eigen::Vector3d parse_wind_vector(const std::string& text, const std::string& what) {
  const std::vector<double> v = parse_number_list(text, ',', what);
  if (v.size() != 3) throw InputError(fmt::format("{}: expected \"N,E,D\", got '{}'", what, text));
  const Eigen::Vector3d wind(v[0], v[1], v[2]);
  if (wind.norm() > kMaxWindMps) {
    throw InputError(fmt::format("{}: expected a wind of at most {:g} m/s, got '{}' ({:.6g} m/s)",
                                 what, kMaxWindMps, text, wind.norm()));
  }
  return wind;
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
  if (!(g.duration_s > 0.0 && g.duration_s <= kMaxGustDurationS)) {
    throw InputError(fmt::format("{}: expected a duration in (0, {:g}] s, got '{}'", what,
                                 kMaxGustDurationS, text));
  }
  if (std::abs(g.start_s) > kMaxGustStartS) {
    throw InputError(fmt::format("{}: expected a start within {:g} s of t = 0, got '{}'", what,
                                 kMaxGustStartS, text));
  }
  return g;
}

namespace {

constexpr double kFootM = 0.3048;
constexpr const char* kDrydenForm =
    "\"dryden:SEVERITY[:ALTITUDE_m]\" with SEVERITY light, moderate, severe or W20 [m/s]";

// part of text as one number, or an InputError naming what it is and the whole text.
double parse_part(const std::string& part, const std::string& name, const std::string& text,
                  const std::string& what) {
  try {
    const std::vector<double> v = parse_number_list(part, ':', what);
    if (v.size() == 1) return v[0];
  } catch (const InputError&) {
  }
  throw InputError(
      fmt::format("{}: expected a number for {}, got '{}' in '{}'", what, name, part, text));
}

// "dryden:SEVERITY[:ALTITUDE_m]" without its "dryden:".
Turbulence parse_dryden(const std::string& text, const std::string& rest, std::uint64_t seed,
                        const std::string& what) {
  const std::size_t colon = rest.find(':');
  const std::string severity = rest.substr(0, colon);
  if (severity.empty() ||
      (colon != std::string::npos && rest.find(':', colon + 1) != std::string::npos)) {
    throw InputError(fmt::format("{}: expected {}, got '{}'", what, kDrydenForm, text));
  }
  Turbulence turbulence;
  turbulence.model = TurbulenceModel::dryden;
  turbulence.seed = seed;
  DrydenTurbulence& d = turbulence.dryden;
  if (severity == "light") {
    d.severity = TurbulenceSeverity::light;
  } else if (severity == "moderate") {
    d.severity = TurbulenceSeverity::moderate;
  } else if (severity == "severe") {
    d.severity = TurbulenceSeverity::severe;
  } else if (severity.find_first_not_of("0123456789+-.eE") == std::string::npos) {
    const double w20 = parse_part(severity, "W20 [m/s]", text, what);
    if (!(w20 >= 0.0 && w20 <= kMaxDrydenW20Mps)) {
      throw InputError(fmt::format("{}: W20 must be within [0, {:g}] m/s, got '{}' in '{}'", what,
                                   kMaxDrydenW20Mps, severity, text));
    }
    d.wind_at_20ft_mps = w20;
  } else {
    throw InputError(fmt::format("{}: unknown severity '{}' in '{}'; expected {}", what, severity,
                                 text, kDrydenForm));
  }
  if (colon != std::string::npos) {
    const std::string altitude = rest.substr(colon + 1);
    d.altitude_m = parse_part(altitude, "ALTITUDE_m", text, what);
    if (!(d.altitude_m >= 0.0) || d.altitude_m > kMaxDrydenAltitudeM) {
      throw InputError(fmt::format(
          "{}: the altitude must be in [0, {:g}] m (the model's table ends at 80,000 ft), got "
          "'{}' in '{}'",
          what, kMaxDrydenAltitudeM, altitude, text));
    }
  }
  if (d.wind_at_20ft_mps && d.altitude_m > 1000.0 * kFootM) {
    throw InputError(fmt::format(
        "{}: a W20 number sets the low-altitude model only (up to 304.8 m, 1000 ft); at {:g} m "
        "give light, moderate or severe, got '{}'",
        what, d.altitude_m, text));
  }
  return turbulence;
}

}  // namespace

Turbulence parse_turbulence(const std::string& text, std::uint64_t seed, const std::string& what) {
  const std::string dryden = "dryden";
  if (text.compare(0, dryden.size(), dryden) == 0) {
    if (text.size() == dryden.size() || text[dryden.size()] != ':') {
      throw InputError(fmt::format("{}: expected {}, got '{}'", what, kDrydenForm, text));
    }
    return parse_dryden(text, text.substr(dryden.size() + 1), seed, what);
  }
  const std::vector<double> t = parse_number_list(text, ':', what);
  if (t.size() > 2 || !(t[0] >= 0.0 && t[0] <= kMaxTurbulenceSigmaMps) ||
      (t.size() == 2 && !(t[1] > 0.0 && t[1] <= kMaxTurbulenceLengthM))) {
    throw InputError(
        fmt::format("{}: expected \"SIGMA[:L]\" with SIGMA in [0, {:g}] m/s and L in (0, {:g}] m, "
                    "or \"dryden:SEVERITY[:ALTITUDE_m]\", got '{}'",
                    what, kMaxTurbulenceSigmaMps, kMaxTurbulenceLengthM, text));
  }
  Turbulence turbulence;
  turbulence.sigma_mps = t[0];
  if (t.size() == 2) turbulence.length_scale_m = t[1];
  turbulence.seed = seed;
  return turbulence;
}

}  // namespace qpath::sim
