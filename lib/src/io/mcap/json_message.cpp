#include "qpath/io/mcap/json_message.hpp"

#include <cmath>

#include <fmt/compile.h>
#include <fmt/format.h>

#include "qpath/rounding.hpp"

namespace qpath {

void JsonWriter::write_key(std::string_view key) {
  separate();
  write_string(key);
  text_.push_back(':');
  need_comma_ = false;
}

void JsonWriter::write_string(std::string_view s) {
  text_.push_back('"');
  // Fast path: most strings (keys, frame names) need no escaping.
  std::size_t plain = 0;
  while (plain < s.size()) {
    const auto c = static_cast<unsigned char>(s[plain]);
    if (c < 0x20 || c == '"' || c == '\\') break;
    ++plain;
  }
  text_.append(s.data(), plain);
  s.remove_prefix(plain);
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"':
        text_.append("\\\"");
        break;
      case '\\':
        text_.append("\\\\");
        break;
      case '\n':
        text_.append("\\n");
        break;
      case '\r':
        text_.append("\\r");
        break;
      case '\t':
        text_.append("\\t");
        break;
      case '\b':
        text_.append("\\b");
        break;
      case '\f':
        text_.append("\\f");
        break;
      default:
        if (c < 0x20) {
          fmt::format_to(std::back_inserter(text_), "\\u{:04x}", c);
        } else {
          text_.push_back(ch);
        }
    }
  }
  text_.push_back('"');
}

void JsonWriter::write_number(double value) {
  if (!std::isfinite(value)) {
    text_.append("null");
    return;
  }
  char buffer[32];  // the shortest round-trip form of a double has at most 24 characters
  char* const end = fmt::format_to(buffer, FMT_COMPILE("{}"), unsigned_zero(value));
  text_.append(buffer, end);
}

JsonWriter& JsonWriter::begin_object() {
  separate();
  text_.push_back('{');
  need_comma_ = false;
  return *this;
}

JsonWriter& JsonWriter::begin_object(std::string_view key) {
  write_key(key);
  return begin_object();
}

JsonWriter& JsonWriter::end_object() {
  text_.push_back('}');
  need_comma_ = true;
  return *this;
}

JsonWriter& JsonWriter::begin_array() {
  separate();
  text_.push_back('[');
  need_comma_ = false;
  return *this;
}

JsonWriter& JsonWriter::begin_array(std::string_view key) {
  write_key(key);
  return begin_array();
}

JsonWriter& JsonWriter::end_array() {
  text_.push_back(']');
  need_comma_ = true;
  return *this;
}

JsonWriter& JsonWriter::number(double value) {
  separate();
  write_number(value);
  need_comma_ = true;
  return *this;
}

JsonWriter& JsonWriter::number(std::string_view key, double value) {
  write_key(key);
  return number(value);
}

JsonWriter& JsonWriter::integer(std::int64_t value) {
  separate();
  char buffer[24];
  char* const end = fmt::format_to(buffer, FMT_COMPILE("{}"), value);
  text_.append(buffer, end);
  need_comma_ = true;
  return *this;
}

JsonWriter& JsonWriter::integer(std::string_view key, std::int64_t value) {
  write_key(key);
  return integer(value);
}

JsonWriter& JsonWriter::boolean(bool value) {
  separate();
  text_.append(value ? "true" : "false");
  need_comma_ = true;
  return *this;
}

JsonWriter& JsonWriter::boolean(std::string_view key, bool value) {
  write_key(key);
  return boolean(value);
}

JsonWriter& JsonWriter::string(std::string_view value) {
  separate();
  write_string(value);
  need_comma_ = true;
  return *this;
}

JsonWriter& JsonWriter::string(std::string_view key, std::string_view value) {
  write_key(key);
  return string(value);
}

JsonWriter& JsonWriter::raw(std::string_view key, std::string_view json) {
  write_key(key);
  text_.append(json);
  need_comma_ = true;
  return *this;
}

namespace {
std::string_view type_name(JsonType type) {
  switch (type) {
    case JsonType::number:
      return "number";
    case JsonType::integer:
      return "integer";
    case JsonType::boolean:
      return "boolean";
    case JsonType::string:
      return "string";
    case JsonType::number_or_null:
      break;  // (two types: written by flat_record_schema)
  }
  return "number";
}
}  // namespace

std::string flat_record_schema(std::string_view title, const std::vector<JsonSchemaField>& fields) {
  JsonWriter w;
  w.begin_object().string("title", title).string("type", "object").begin_object("properties");
  for (const JsonSchemaField& f : fields) {
    w.begin_object(f.name);
    if (f.type == JsonType::number_or_null) {
      w.begin_array("type").string("number").string("null").end_array();
      w.string("description", f.description + (f.description.empty() ? "" : "; ") +
                                  "null: inf, -inf or NaN (JSON has no such numbers)");
    } else {
      w.string("type", type_name(f.type));
      if (!f.description.empty()) w.string("description", f.description);
    }
    w.end_object();
  }
  w.end_object().begin_array("required");
  for (const JsonSchemaField& f : fields) w.string(f.name);
  w.end_array().end_object();
  return std::string(w.view());
}

std::string flat_number_schema(std::string_view title, const std::vector<std::string>& names) {
  std::vector<JsonSchemaField> fields;
  fields.reserve(names.size());
  for (const std::string& n : names) fields.push_back({n, JsonType::number, ""});
  return flat_record_schema(title, fields);
}

}  // namespace qpath
