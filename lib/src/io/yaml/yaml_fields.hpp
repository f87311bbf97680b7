#pragma once
// A checked reader for one YAML mapping, shared by the YAML readers of the library (vehicle files,
// and scripts once they switch to it). Every key must be known, values are converted with errors
// that point at the offending node as file:line:column. Internal to the library's I/O: it exposes
// yaml-cpp types.

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "qpath/path/script.hpp"
#include "qpath/source_location.hpp"

namespace qpath {

//! Parses YAML text; a syntax error becomes an InputError at its file:line:column.
YAML::Node parse_yaml(const std::string& yaml_text, const std::string& file_name);

//! Throws InputError at the '-' of the first entry of list (parsed from text) that has no value,
//! "expected <expected>, got an empty list entry" (yaml-cpp places an empty entry at the next
//! token, a later line's); nothing where every entry has one (`- ~` is placed at its '~').
void refuse_empty_entries(const YAML::Node& list, const std::string& text,
                          const std::string& file_name, const std::string& expected);

//! text as a YAML 1.2 double-quoted scalar that reads back as the same bytes: `"` and `\` are
//! escaped, and so is every character YAML does not take as is (the C0 controls, DEL, the C1
//! controls U+0080..U+009F, U+2028, U+2029, U+FEFF, U+FFFE, U+FFFF: as \t, \n, \r, \xNN or
//! \uNNNN). Bytes that are not UTF-8 are written as they are.
std::string yaml_double_quoted(std::string_view text);

//! The checked view of one YAML mapping (`what` names it in messages, e.g. "the vehicle").
class YamlFields {
 public:
  //! Throws InputError unless node is a mapping whose keys are all in `allowed` or `unlisted`,
  //! each once; the error for an unknown key offers `allowed` (`unlisted`: keys read only for a
  //! later check to refuse with its reason).
  YamlFields(const YAML::Node& node, std::string file, std::string what,
             std::set<std::string> allowed, const std::set<std::string>& unlisted = {});

  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }
  YAML::Node get(const std::string& key) const { return node_[key]; }
  //! Where the mapping itself is.
  SourceLocation where() const { return location(node_); }
  //! Where a node is (the mapping's place when the node has no mark; an empty value of the
  //! mapping is placed at its key).
  SourceLocation location(const YAML::Node& at) const;
  //! The value of key for a YamlFields of its own; an empty value is refused at the key.
  YAML::Node mapping(const std::string& key) const;

  //! A required finite number.
  double number(const std::string& key) const;
  //! A finite number, or nullopt when the key is absent.
  std::optional<double> optional_number(const std::string& key) const;
  //! A required finite number in [lo, hi] (bounds inclusive unless open_lo / open_hi).
  double number_in(const std::string& key, double lo, double hi, bool open_lo = false,
                   bool open_hi = false) const;
  //! A required number > 0.
  double positive(const std::string& key) const;
  //! A number > 0, or nullopt when the key is absent.
  std::optional<double> optional_positive(const std::string& key) const;
  //! A required finite number other than 0.
  double nonzero(const std::string& key) const;
  //! Three finite numbers [x, y, z], not all zero.
  Eigen::Vector3d direction(const std::string& key) const;
  //! Throws InputError if both keys are given.
  void exclusive(const std::string& a, const std::string& b) const;
  //! A required string scalar.
  std::string text(const std::string& key) const;
  //! An optional boolean (true/false), `fallback` when absent.
  bool boolean(const std::string& key, bool fallback) const;
  //! Three finite numbers [x, y, z].
  Eigen::Vector3d vector(const std::string& key) const;
  //! True when key holds a free value: a mapping `{free: [MIN, MAX], start: VALUE}`.
  bool is_free(const std::string& key) const { return has(key) && node_[key].IsMap(); }
  //! The free value at key: its range (MIN <= MAX, both `valid`; `expected` says what valid is,
  //! for the message) and its start value (default: the middle of the range), returned as the
  //! command's current value.
  std::pair<FreeRange, double> free_range(const std::string& key,
                                          const std::function<bool(double)>& valid,
                                          const std::string& expected) const;
  //! The names of the allowed keys that are absent (for "missing key" checks).
  std::set<std::string> missing(const std::set<std::string>& required) const;

  //! Throws InputError at `at` (or at the mapping when `at` is undefined).
  [[noreturn]] void fail(const YAML::Node& at, const std::string& message) const;
  //! Throws InputError at the value of `key`.
  [[noreturn]] void fail_at(const std::string& key, const std::string& message) const;

 private:
  double to_number(const YAML::Node& value, const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string what_;
};

}  // namespace qpath
