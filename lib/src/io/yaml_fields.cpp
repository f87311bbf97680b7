#include "qpath/io/yaml_fields.hpp"

#include <cmath>
#include <vector>

#include <fmt/format.h>

namespace qpath {

YAML::Node parse_yaml(const std::string& yaml_text, const std::string& file_name) {
  try {
    std::vector<YAML::Node> documents = YAML::LoadAll(yaml_text);
    if (documents.size() > 1) {
      const YAML::Mark at = documents[1].Mark();
      throw InputError({file_name, at.line + 1, at.column + 1},
                       "a second YAML document; expected one per file (no '---' in between)");
    }
    return documents.empty() ? YAML::Node() : documents.front();
  } catch (const YAML::ParserException& e) {
    throw InputError({file_name, e.mark.line + 1, e.mark.column + 1},
                     fmt::format("invalid YAML: {}", e.msg));
  }
}

YamlFields::YamlFields(const YAML::Node& node, std::string file, std::string what,
                       std::set<std::string> allowed)
    : node_(node), file_(std::move(file)), what_(std::move(what)) {
  if (!node_.IsMap()) fail(node_, fmt::format("expected a mapping for {}", what_));
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (allowed.count(key) == 0) {
      fail(entry.first, fmt::format("unknown key '{}' in {}; expected one of: {}", key, what_,
                                    fmt::join(allowed, ", ")));
    }
    if (!seen.insert(key).second) fail(entry.first, fmt::format("duplicate key '{}'", key));
  }
}

SourceLocation YamlFields::location(const YAML::Node& at) const {
  const YAML::Node& node = at.IsDefined() ? at : node_;
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return {file_, 0, 0};
  return {file_, mark.line + 1, mark.column + 1};
}

void YamlFields::fail(const YAML::Node& at, const std::string& message) const {
  throw InputError(location(at), message);
}

void YamlFields::fail_at(const std::string& key, const std::string& message) const {
  fail(node_[key], message);
}

double YamlFields::to_number(const YAML::Node& value, const std::string& key) const {
  double result = 0.0;
  if (!value.IsScalar() || !YAML::convert<double>::decode(value, result)) {
    fail(value, fmt::format("expected a number for {}{}", key,
                            value.IsScalar() ? fmt::format(", got '{}'", value.Scalar()) : ""));
  }
  if (!std::isfinite(result)) {
    fail(value, fmt::format("expected a finite number for {}, got '{}'", key, value.Scalar()));
  }
  return result;
}

double YamlFields::number(const std::string& key) const {
  const YAML::Node value = node_[key];
  if (!value) fail(node_, fmt::format("missing key '{}' in {}", key, what_));
  return to_number(value, key);
}

std::optional<double> YamlFields::optional_number(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return number(key);
}

double YamlFields::number_in(const std::string& key, double lo, double hi, bool open_lo,
                             bool open_hi) const {
  const double value = number(key);
  const bool above = open_lo ? value > lo : value >= lo;
  const bool below = open_hi ? value < hi : value <= hi;
  if (!above || !below) {
    fail_at(key, fmt::format("expected {} in {}{}, {}{}, got {}", key, open_lo ? "(" : "[", lo, hi,
                             open_hi ? ")" : "]", value));
  }
  return value;
}

double YamlFields::positive(const std::string& key) const {
  const double value = number(key);
  if (!(value > 0.0)) fail_at(key, fmt::format("expected {} > 0, got {}", key, value));
  return value;
}

std::optional<double> YamlFields::optional_positive(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return positive(key);
}

double YamlFields::nonzero(const std::string& key) const {
  const double value = number(key);
  if (value == 0.0) fail_at(key, fmt::format("expected a nonzero {}", key));
  return value;
}

Eigen::Vector3d YamlFields::direction(const std::string& key) const {
  const Eigen::Vector3d v = vector(key);
  if (v.norm() < 1e-12) fail_at(key, fmt::format("expected a nonzero vector for {}", key));
  return v;
}

void YamlFields::exclusive(const std::string& a, const std::string& b) const {
  if (has(a) && has(b)) fail_at(b, fmt::format("give either {} or {}, not both", a, b));
}

std::string YamlFields::text(const std::string& key) const {
  const YAML::Node value = node_[key];
  if (!value) fail(node_, fmt::format("missing key '{}' in {}", key, what_));
  if (!value.IsScalar()) fail(value, fmt::format("expected a string for {}", key));
  return value.Scalar();
}

bool YamlFields::boolean(const std::string& key, bool fallback) const {
  const YAML::Node value = node_[key];
  if (!value) return fallback;
  bool result = false;
  if (!value.IsScalar() || !YAML::convert<bool>::decode(value, result)) {
    fail(value, fmt::format("expected true or false for {}", key));
  }
  return result;
}

Eigen::Vector3d YamlFields::vector(const std::string& key) const {
  const YAML::Node value = node_[key];
  if (!value) fail(node_, fmt::format("missing key '{}' in {}", key, what_));
  if (!value.IsSequence() || value.size() != 3) {
    fail(value, fmt::format("expected a list of three numbers [x, y, z] for {}", key));
  }
  return {to_number(value[0], key), to_number(value[1], key), to_number(value[2], key)};
}

std::set<std::string> YamlFields::missing(const std::set<std::string>& required) const {
  std::set<std::string> out;
  for (const std::string& key : required) {
    if (!has(key)) out.insert(key);
  }
  return out;
}

}  // namespace qpath
