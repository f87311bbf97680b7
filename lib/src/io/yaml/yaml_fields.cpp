#include "io/yaml/yaml_fields.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

namespace qpath {

namespace {

// What yaml-cpp's commonest parse errors expected instead, said the way the rest of qpath says
// it ("" for the others; yaml-cpp points at where it noticed, often the next line).
std::string expectation(const std::string& yaml_message) {
  static const std::pair<const char*, const char*> kExpected[] = {
      {"end of map flow not found", "; expected a '}' closing the { } map before here"},
      {"end of sequence flow not found", "; expected a ']' closing the [ ] list before here"},
      {"illegal map value",
       "; expected one 'key: value' here (a map inside a map goes in { } or on its own "
       "indented lines)"},
      {"end of map not found", "; expected the map's next 'key: value' at its indentation"},
      {"end of sequence not found", "; expected the list's next '- item' at its indentation"},
  };
  for (const auto& [message, expected] : kExpected) {
    if (yaml_message == message) return expected;
  }
  return "";
}

// The file:line:column of text[offset].
SourceLocation location_at(const std::string& text, const std::string& file, std::size_t offset) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {file, line, column};
}

// The offset of the first byte a YAML stream does not take (a C0 control other than tab, line
// feed and carriage return, or DEL), or npos. yaml-cpp stumbled over them further on: a NUL gave
// "bad character found while scanning hex number" a line later.
std::size_t first_control_character(const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if ((byte < 0x20 && byte != '\t' && byte != '\n' && byte != '\r') || byte == 0x7f) return i;
  }
  return std::string::npos;
}

// What a parse error at mark expected where its line's indentation holds a tab (yaml-cpp says
// "illegal map value" at the colon), else "".
std::string tab_hint(const std::string& text, const YAML::Mark& mark) {
  if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) > text.size()) return "";
  const std::size_t begin = text.rfind('\n', mark.pos == 0 ? 0 : mark.pos - 1);
  const std::size_t from = begin == std::string::npos ? 0 : begin + 1;
  for (std::size_t i = from; i < text.size() && (text[i] == ' ' || text[i] == '\t'); ++i) {
    if (text[i] == '\t')
      return "; expected spaces: its line is indented with a tab (YAML takes none)";
  }
  return "";
}

// Where flow brackets ([ and {) first nest deeper than depth: the place to name when yaml-cpp
// gives up on deep nesting (its own mark is then at the end of the text).
SourceLocation deep_nesting_place(const std::string& text, const std::string& file, int depth) {
  int open = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '[' || text[i] == '{') ++open;
    if (text[i] == ']' || text[i] == '}') --open;
    if (open > depth) return location_at(text, file, i);
  }
  return {file, 1, 1};
}

// Whether the quoted scalar opening at text[at] (a " or a ') closes on its own line. yaml-cpp 0.7
// takes one left open to the end of the text as closed there, and one closed lines later folds
// the lines between (a name's open quote swallowed the 'commands' below it): no text of a script
// or vehicle file spans lines (format_script writes a line break as \n).
bool closes_on_its_line(const std::string& text, std::size_t at) {
  const char quote = text[at];
  for (std::size_t i = at + 1; i < text.size() && text[i] != '\n'; ++i) {
    if (quote == '"' && text[i] == '\\') {
      ++i;  // (an escaped character, \" among them)
    } else if (text[i] == quote) {
      if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;  // ('' is a quote inside single quotes)
      } else {
        return true;
      }
    }
  }
  return false;
}

// Where each document of a YAML stream starts, and where its root node is (the parser's other
// events are not needed but one: a quoted scalar left open on its line, the first one's place).
class DocumentStarts : public YAML::EventHandler {
 public:
  explicit DocumentStarts(const std::string& text) : text_(text) {}
  std::vector<YAML::Mark> starts, roots;
  std::optional<YAML::Mark> open_quote;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(mark);
    const auto at = static_cast<std::size_t>(mark.pos);
    if (!open_quote && mark.pos >= 0 && at < text_.size() &&
        (text_[at] == '"' || text_[at] == '\'') && !closes_on_its_line(text_, at)) {
      open_quote = mark;
    }
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& mark) {
    if (roots.size() < starts.size()) roots.push_back(mark);
  }
  const std::string& text_;
};

}  // namespace

namespace {

// The length of the UTF-8 sequence at text[i] and its code point; 0 when the bytes there are not
// UTF-8 (a stray continuation byte, a short or overlong sequence, a surrogate, beyond U+10FFFF).
std::size_t utf8_sequence(std::string_view text, std::size_t i, char32_t& code_point) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  const std::size_t length = lead >= 0xF0 && lead <= 0xF4   ? 4
                             : lead >= 0xE0                 ? 3
                             : lead >= 0xC2 && lead <= 0xDF ? 2
                                                            : 0;
  if (length == 0 || lead > 0xF4 || i + length > text.size()) return 0;
  char32_t cp = lead & (0x7F >> length);
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (byte(i + k) & 0x3F);
  }
  constexpr char32_t kSmallest[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kSmallest[length] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  code_point = cp;
  return length;
}

}  // namespace

std::string yaml_double_quoted(std::string_view text) {
  std::string out = "\"";
  out.reserve(text.size() + 2);
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if (c == '"' || c == '\\') {
        out += '\\';
        out += static_cast<char>(c);
      } else if (c == '\t') {
        out += "\\t";
      } else if (c == '\n') {
        out += "\\n";
      } else if (c == '\r') {
        out += "\\r";
      } else if (c < 0x20 || c == 0x7F) {
        out += fmt::format("\\x{:02X}", c);
      } else {
        out += static_cast<char>(c);
      }
      ++i;
      continue;
    }
    char32_t cp = 0;
    const std::size_t length = utf8_sequence(text, i, cp);
    if (length == 0) {  // not UTF-8: as it is (no escape stands for a raw byte)
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    if (cp <= 0x9F) {
      out += fmt::format("\\x{:02X}", static_cast<unsigned>(cp));
    } else if (cp == 0x2028 || cp == 0x2029 || cp == 0xFEFF || cp == 0xFFFE || cp == 0xFFFF) {
      out += fmt::format("\\u{:04X}", static_cast<unsigned>(cp));
    } else {
      out.append(text.substr(i, length));
    }
    i += length;
  }
  out += '"';
  return out;
}

YAML::Node parse_yaml(const std::string& yaml_text, const std::string& file_name) {
  if (const std::size_t at = first_control_character(yaml_text); at != std::string::npos) {
    throw InputError(location_at(yaml_text, file_name, at),
                     fmt::format("a control character (0x{:02X}); expected text (YAML takes tabs "
                                 "and line breaks, no other control characters)",
                                 static_cast<unsigned char>(yaml_text[at])));
  }
  DocumentStarts starts(yaml_text);
  // (Also where yaml-cpp fails further on: the lines an open quote swallowed no longer parse.)
  const auto refuse_open_quote = [&] {
    if (const auto& at = starts.open_quote) {
      throw InputError({file_name, at->line + 1, at->column + 1},
                       "a quoted text without its closing quote on its line; expected \"...\" "
                       "or '...' on one line");
    }
  };
  try {
    // The documents are counted first, two at most: yaml-cpp 0.7's LoadAll never returns (and
    // allocates without end) on a stream whose next token no document takes, such as ",": its
    // parser then reports one empty document after another at the same place.
    std::istringstream stream(yaml_text);
    YAML::Parser parser(stream);
    for (int d = 0; d < 2 && parser.HandleNextDocument(starts); ++d) {
    }
    refuse_open_quote();
    if (starts.starts.size() > 1) {
      const YAML::Mark at = starts.starts[1];
      if (at.pos == starts.starts[0].pos && at.pos >= 0 &&
          static_cast<std::size_t>(at.pos) < yaml_text.size()) {
        throw InputError({file_name, at.line + 1, at.column + 1},
                         fmt::format("invalid YAML: unexpected '{}'", yaml_text[at.pos]));
      }
      const YAML::Mark root = starts.roots.size() > 1 ? starts.roots[1] : at;
      throw InputError({file_name, root.line + 1, root.column + 1},
                       "a second YAML document; expected one per file (no '---' in between)");
    }
    return starts.starts.empty() ? YAML::Node() : YAML::Load(yaml_text);
  } catch (const YAML::DeepRecursion& e) {
    constexpr int kDepth = 100;  // far deeper than any script or vehicle file, far below 2000
    throw InputError(deep_nesting_place(yaml_text, file_name, kDepth),
                     fmt::format("nesting deeper than {} levels; expected a script or vehicle "
                                 "file's few levels",
                                 kDepth));
  } catch (const YAML::ParserException& e) {
    refuse_open_quote();
    const std::string tab = tab_hint(yaml_text, e.mark);
    throw InputError(
        {file_name, e.mark.line + 1, e.mark.column + 1},
        fmt::format("invalid YAML: {}{}", e.msg, tab.empty() ? expectation(e.msg) : tab));
  }
}

namespace {

// Where the '-' of an empty list entry is, given where yaml-cpp marks it (the next token, what
// follows its value): the nearest text before that, over blank and comment lines, if it is a
// lone '-'; nullopt otherwise.
std::optional<std::size_t> empty_entry_dash(const std::string& text, std::size_t mark) {
  std::size_t end = std::min(mark, text.size());
  while (true) {
    const std::size_t start = end == 0 ? 0 : text.rfind('\n', end - 1) + 1;  // (npos + 1 = 0)
    std::string_view line(text.data() + start, end - start);
    line = line.substr(0, line.find('#'));
    const std::size_t first = line.find_first_not_of(" \r");
    if (first != std::string_view::npos) {
      const std::size_t last = line.find_last_not_of(" \r");
      if (first == last && line[first] == '-') return start + first;
      return std::nullopt;
    }
    if (start == 0) return std::nullopt;
    end = start - 1;
  }
}

// Whether text at offset is a null of its own ('~', 'null'), not what follows an empty value.
bool explicit_null_at(const std::string& text, std::size_t offset) {
  if (offset >= text.size()) return false;
  for (const char* null : {"~", "null", "Null", "NULL"}) {
    if (text.compare(offset, std::strlen(null), null) == 0) return true;
  }
  return false;
}

}  // namespace

void refuse_empty_entries(const YAML::Node& list, const std::string& text,
                          const std::string& file_name, const std::string& expected) {
  for (const YAML::Node& item : list) {
    const auto mark = static_cast<std::size_t>(std::max(item.Mark().pos, 0));
    if (!item.IsNull() || explicit_null_at(text, mark)) continue;
    const auto dash = empty_entry_dash(text, mark);
    if (dash) {
      throw InputError(location_at(text, file_name, *dash),
                       fmt::format("expected {}, got an empty list entry", expected));
    }
  }
}

YamlFields::YamlFields(const YAML::Node& node, std::string file, std::string what,
                       std::set<std::string> allowed, const std::set<std::string>& unlisted)
    : node_(node), file_(std::move(file)), what_(std::move(what)) {
  if (!node_.IsMap()) fail(node_, fmt::format("expected a mapping for {}", what_));
  std::set<std::string> seen;
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (allowed.count(key) == 0 && unlisted.count(key) == 0) {
      // (A no-break space after the colon makes "key:\u00a0value" one key that looks right.)
      const bool no_break_space = key.find("\xC2\xA0") != std::string::npos;
      fail(entry.first,
           fmt::format("unknown key '{}' in {}{}; expected one of: {}", key, what_,
                       no_break_space ? " (it holds a no-break space, U+00A0: after a colon "
                                        "YAML takes a plain space)"
                                      : "",
                       fmt::join(allowed, ", ")));
    }
    if (!seen.insert(key).second) fail(entry.first, fmt::format("duplicate key '{}'", key));
  }
}

SourceLocation YamlFields::location(const YAML::Node& at) const {
  const YAML::Node& node = at.IsDefined() ? at : node_;
  YAML::Mark mark = node.Mark();
  // An empty value's mark is the next token's, often on a later line: its key's instead.
  if (node.IsNull() && node_.IsMap()) {
    for (const auto& entry : node_) {
      if (entry.second.is(node)) {
        mark = entry.first.Mark();
        break;
      }
    }
  }
  if (mark.is_null()) return {file_, 0, 0};
  return {file_, mark.line + 1, mark.column + 1};
}

YAML::Node YamlFields::mapping(const std::string& key) const {
  const YAML::Node value = node_[key];
  if (value.IsNull())
    fail(value, fmt::format("expected a mapping for {}, got an empty value", key));
  return value;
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
                            value.IsScalar() ? fmt::format(", got '{}'", value.Scalar())
                            : value.IsNull() ? std::string(", got an empty value")
                                             : std::string()));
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
    // An unbounded side reads as a comparison ("expected x >= 0"), never as "inf".
    const char* lo_op = open_lo ? ">" : ">=";
    const char* hi_op = open_hi ? "<" : "<=";
    const std::string range = std::isinf(hi) ? fmt::format("{} {} {:g}", key, lo_op, lo)
                              : std::isinf(lo)
                                  ? fmt::format("{} {} {:g}", key, hi_op, hi)
                                  : fmt::format("{} in {}{:g}, {:g}{}", key, open_lo ? "(" : "[",
                                                lo, hi, open_hi ? ")" : "]");
    fail_at(key, fmt::format("expected {}, got {:g}", range, value));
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
  if (!value.IsScalar()) {
    fail(value, fmt::format("expected a string for {}{}", key,
                            value.IsNull() ? ", got an empty value" : ""));
  }
  // Texts are echoed in reports and on terminals: one short line without control characters.
  constexpr std::size_t kMaxLength = 200;
  const std::string& text = value.Scalar();
  if (text.size() > kMaxLength) {
    fail(value, fmt::format("expected at most {} characters for {}, got {}", kMaxLength, key,
                            text.size()));
  }
  for (const char c : text) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      fail(value, fmt::format("expected {} on one line without control characters", key));
    }
  }
  return text;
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

std::pair<FreeRange, double> YamlFields::free_range(const std::string& key,
                                                    const std::function<bool(double)>& valid,
                                                    const std::string& expected) const {
  const YAML::Node node = node_[key];
  const YamlFields f(node, file_, "a free value (" + key + ")", {"free", "start"});
  const YAML::Node range = f.get("free");
  if (!range) f.fail(node, fmt::format("missing key 'free' in the free value {}", key));
  if (!range.IsSequence() || range.size() != 2) {
    f.fail(range, fmt::format("expected [MIN, MAX] for the free {}", key));
  }
  FreeRange out;
  out.key = key;
  out.where = location(node);
  out.min = to_number(range[0], key);
  out.max = to_number(range[1], key);
  for (const auto& [value, at] : {std::pair{out.min, range[0]}, std::pair{out.max, range[1]}}) {
    if (!valid(value)) {
      f.fail(at, fmt::format("expected {} for the free {}, got {:g}", expected, key, value));
    }
  }
  if (out.min > out.max) {
    f.fail(range, fmt::format("expected MIN <= MAX for the free {}, got [{:g}, {:g}]", key, out.min,
                              out.max));
  }
  double start = 0.5 * (out.min + out.max);
  if (f.has("start")) {
    start = f.number("start");
    if (start < out.min || start > out.max) {
      f.fail_at("start", fmt::format("expected start within [{:g}, {:g}], got {:g}", out.min,
                                     out.max, start));
    }
  }
  return {out, start};
}

std::set<std::string> YamlFields::missing(const std::set<std::string>& required) const {
  std::set<std::string> out;
  for (const std::string& key : required) {
    if (!has(key)) out.insert(key);
  }
  return out;
}

}  // namespace qpath
