#pragma once
// A small, fast JSON writer for MCAP messages (message encoding "json") and helpers that build
// the "jsonschema" schemas of flat records, so that every numeric field plots in Foxglove and
// PlotJuggler. Numbers are written in their shortest round-trip form (fmt "{}"); NaN and
// infinities, which JSON cannot hold, are written as null.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace qpath {

//! Builds one JSON text by appending values. The calls must nest properly (begin_object ...
//! end_object); keys are given with the value. Reuse one writer with clear() to avoid
//! allocations.
class JsonWriter {
 public:
  //! Forgets the text written so far (keeps the memory).
  void clear() {
    text_.clear();
    need_comma_ = false;
  }
  //! The JSON text so far.
  std::string_view view() const { return text_; }

  //! Starts an object as an array element or the top-level value.
  JsonWriter& begin_object();
  //! Starts an object as the member key of the enclosing object.
  JsonWriter& begin_object(std::string_view key);
  //! Ends the innermost object.
  JsonWriter& end_object();
  //! Starts an array as an array element or the top-level value.
  JsonWriter& begin_array();
  //! Starts an array as the member key of the enclosing object.
  JsonWriter& begin_array(std::string_view key);
  //! Ends the innermost array.
  JsonWriter& end_array();

  //! A number element (null if not finite).
  JsonWriter& number(double value);
  //! A number member (null if not finite).
  JsonWriter& number(std::string_view key, double value);
  //! An integer element.
  JsonWriter& integer(std::int64_t value);
  //! An integer member.
  JsonWriter& integer(std::string_view key, std::int64_t value);
  //! A true/false element.
  JsonWriter& boolean(bool value);
  //! A true/false member.
  JsonWriter& boolean(std::string_view key, bool value);
  //! A string element (escaped as JSON requires).
  JsonWriter& string(std::string_view value);
  //! A string member (escaped as JSON requires).
  JsonWriter& string(std::string_view key, std::string_view value);
  //! A member whose value is JSON text written elsewhere (not checked).
  JsonWriter& raw(std::string_view key, std::string_view json);

 private:
  void separate() {
    if (need_comma_) text_.push_back(',');
  }
  void write_key(std::string_view key);
  void write_string(std::string_view s);
  void write_number(double value);

  std::string text_;
  bool need_comma_ = false;  // a value was written at this level: the next one needs a comma
};

//! JSON types of a flat record's fields; number_or_null: a number that may be non-finite, which
//! JSON cannot hold and the writer writes as null ("type": ["number", "null"], the description
//! says so).
enum class JsonType { number, integer, boolean, string, number_or_null };

//! One field of a flat record.
struct JsonSchemaField {
  std::string name;                  //!< property name
  JsonType type = JsonType::number;  //!< JSON type
  std::string description;           //!< free text, e.g. with the unit; "" = none
};

//! A jsonschema {"type":"object","title":...,"properties":{...},"required":[...]} for a flat
//! record with the given fields (all required).
std::string flat_record_schema(std::string_view title, const std::vector<JsonSchemaField>& fields);

//! flat_record_schema for fields that are all numbers, without descriptions.
std::string flat_number_schema(std::string_view title, const std::vector<std::string>& names);

}  // namespace qpath
