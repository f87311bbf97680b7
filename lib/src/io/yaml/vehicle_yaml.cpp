#include "qpath/io/yaml/vehicle_yaml.hpp"

#include <array>
#include <cmath>

#include <fmt/format.h>

#include "io/yaml/yaml_fields.hpp"
#include "qpath/io/yaml/script_yaml.hpp"

namespace qpath {

namespace {

// Range of one number: lo < value (or <=) ... < hi.
struct Range {
  double lo = -INFINITY, hi = INFINITY;
  bool open_lo = false, open_hi = false;
};

// One numeric field of a vehicle file: key (= member name), member, allowed range.
struct NumberField {
  const char* key;
  double Vehicle::*member;
  Range range;
};

// The upper bounds are far beyond any multirotor (a_z 1000 g, drag 1000 1/s, ...), and keep
// every requirement at up to kMaxSpeedMps a finite number.
const std::array<NumberField, 12> kNumbers = {{
    {"a_z_mps2", &Vehicle::a_z_mps2, {-1e4, 0.0, false, true}},
    {"delta_T_min", &Vehicle::delta_T_min, {0.0, 1.0, false, true}},
    {"delta_T_max", &Vehicle::delta_T_max, {0.0, 1.0, true, false}},
    {"c_d_1ps", &Vehicle::c_d_1ps, {0.0, 1e3}},
    {"gravity_mps2", &Vehicle::gravity_mps2, {0.0, 1e3, true}},
    {"body_rate_max_radps", &Vehicle::body_rate_max_radps, {0.0, 1e4, true}},
    {"thrust_rate_max_1ps", &Vehicle::thrust_rate_max_1ps, {0.0, 1e4, true}},
    {"motor_time_constant_s", &Vehicle::motor_time_constant_s, {0.0, 1e3, true}},
    {"rpm_max", &Vehicle::rpm_max, {0.0, 1e7, true}},
    {"rpm_min", &Vehicle::rpm_min, {0.0, 1e7}},
    {"rate_loop_omega_radps", &Vehicle::rate_loop_omega_radps, {0.0, 1e5, true}},
    {"rate_loop_zeta", &Vehicle::rate_loop_zeta, {0.0, 1e3, true}},
}};

// Fields a vehicle file may leave out (then the Vehicle default holds).
const std::array<NumberField, 1> kOptionalNumbers = {{
    {"wind_estimator_radps", &Vehicle::wind_estimator_radps, {0.0, 1e5}},
}};

struct PoleField {
  const char* key;
  double ErrorPoles::*member;
  Range range;
};

const std::array<PoleField, 3> kPoles = {{
    {"omega_radps", &ErrorPoles::omega_radps, {0.0, 1e5, true}},
    {"zeta", &ErrorPoles::zeta, {0.0, 1e3, true}},
    {"real_radps", &ErrorPoles::real_radps, {0.0, 1e5, true}},
}};

std::set<std::string> required_keys() {
  std::set<std::string> keys = {"name", "poles"};
  for (const NumberField& f : kNumbers) keys.insert(f.key);
  return keys;
}

std::set<std::string> top_keys() {
  std::set<std::string> keys = required_keys();
  for (const NumberField& f : kOptionalNumbers) keys.insert(f.key);
  return keys;
}

std::set<std::string> pole_keys() {
  std::set<std::string> keys;
  for (const PoleField& f : kPoles) keys.insert(f.key);
  return keys;
}

void require_all(const YamlFields& fields, const std::set<std::string>& keys,
                 const std::string& what) {
  const std::set<std::string> absent = fields.missing(keys);
  if (!absent.empty()) {
    throw InputError(fields.where(),
                     fmt::format("missing key{} {} in {}", absent.size() > 1 ? "s" : "",
                                 fmt::join(absent, ", "), what));
  }
}

}  // namespace

void validate_vehicle(const Vehicle& v) {
  const auto check = [&](const char* key, double value, const Range& r) {
    if (!std::isfinite(value) || (r.open_lo ? !(value > r.lo) : !(value >= r.lo)) ||
        (r.open_hi ? !(value < r.hi) : !(value <= r.hi))) {
      throw InputError(fmt::format("vehicle {}: {} = {} is out of range {}{}, {}{}", v.name, key,
                                   value, r.open_lo ? "(" : "[", r.lo, r.hi,
                                   r.open_hi ? ")" : "]"));
    }
  };
  for (const NumberField& f : kNumbers) check(f.key, v.*f.member, f.range);
  for (const NumberField& f : kOptionalNumbers) check(f.key, v.*f.member, f.range);
  for (const PoleField& f : kPoles) check(f.key, v.poles.*f.member, f.range);
  if (!(v.delta_T_min < v.delta_T_max)) {
    throw InputError(fmt::format("vehicle {}: expected delta_T_min < delta_T_max", v.name));
  }
  const double hover = v.gravity_mps2 / std::abs(v.a_z_mps2);
  if (hover < v.delta_T_min || hover > v.delta_T_max) {
    throw InputError(
        fmt::format("vehicle {}: cannot hover: needs delta_T = {:.4g}, outside [{}, {}]", v.name,
                    hover, v.delta_T_min, v.delta_T_max));
  }
  if (!(v.rpm_min < v.rpm_max)) {
    throw InputError(fmt::format("vehicle {}: expected rpm_min < rpm_max", v.name));
  }
}

Vehicle parse_vehicle(const std::string& yaml_text, const std::string& file_name) {
  const YAML::Node root = parse_yaml(yaml_text, file_name);
  if (!root.IsMap()) throw InputError({file_name, 1, 1}, "expected a mapping of vehicle fields");
  const YamlFields top(root, file_name, "the vehicle", top_keys());
  require_all(top, required_keys(), "the vehicle");
  Vehicle v;
  v.name = top.text("name");
  for (const NumberField& f : kNumbers) {
    const Range& r = f.range;
    v.*f.member = top.number_in(f.key, r.lo, r.hi, r.open_lo, r.open_hi);
  }
  for (const NumberField& f : kOptionalNumbers) {
    const Range& r = f.range;
    if (top.has(f.key)) v.*f.member = top.number_in(f.key, r.lo, r.hi, r.open_lo, r.open_hi);
  }
  const YamlFields poles(top.mapping("poles"), file_name, "poles", pole_keys());
  require_all(poles, pole_keys(), "poles");
  for (const PoleField& f : kPoles) {
    const Range& r = f.range;
    v.poles.*f.member = poles.number_in(f.key, r.lo, r.hi, r.open_lo, r.open_hi);
  }
  if (!(v.delta_T_min < v.delta_T_max)) {
    top.fail_at("delta_T_max",
                fmt::format("expected delta_T_max > delta_T_min = {}", v.delta_T_min));
  }
  if (!(v.rpm_min < v.rpm_max)) {
    top.fail_at("rpm_max", fmt::format("expected rpm_max > rpm_min = {}", v.rpm_min));
  }
  const double hover = v.gravity_mps2 / std::abs(v.a_z_mps2);
  if (hover < v.delta_T_min || hover > v.delta_T_max) {
    top.fail_at("a_z_mps2", fmt::format("the vehicle cannot hover: g / |a_z| = {:.4g} is outside "
                                        "[delta_T_min, delta_T_max] = [{}, {}]",
                                        hover, v.delta_T_min, v.delta_T_max));
  }
  return v;
}

Vehicle load_vehicle(const std::string& path) {
  const std::string text = read_text_file(path);
  reject_binary_input(text, path == "-" ? "<stdin>" : path);
  return parse_vehicle(text, path == "-" ? "<stdin>" : path);
}

std::string format_vehicle(const Vehicle& v) {
  std::string out = fmt::format("name: {}\n", yaml_double_quoted(v.name));
  for (const NumberField& f : kNumbers) out += fmt::format("{}: {}\n", f.key, v.*f.member);
  for (const NumberField& f : kOptionalNumbers) {
    out += fmt::format("{}: {}\n", f.key, v.*f.member);
  }
  out += "poles:\n";
  for (const PoleField& f : kPoles) out += fmt::format("  {}: {}\n", f.key, v.poles.*f.member);
  return out;
}

}  // namespace qpath
