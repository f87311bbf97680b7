#include "qpath/io/mcap/ros2msg.hpp"

#include <cctype>
#include <cmath>
#include <stdexcept>

namespace qpath::ros2 {

std::string schema(std::string_view definition, const std::vector<MessageType>& uses) {
  std::string text(definition);
  for (const MessageType& used : uses) {
    text += std::string(80, '=');
    text += "\nMSG: ";
    text += used.name;
    text += '\n';
    text += used.definition;
  }
  return text;
}

std::uint16_t add_cdr_channel(McapWriter& mcap, std::string_view schema_name,
                              std::string_view schema_text, std::string_view topic,
                              const std::vector<std::pair<std::string, std::string>>& metadata) {
  return mcap.add_channel(mcap.add_schema(schema_name, "ros2msg", schema_text), topic, "cdr",
                          metadata);
}

std::vector<std::pair<std::string, std::string>> bag_channel_metadata(bool latched) {
  // rmw's enums: history 1 keep last, reliability 1 reliable, durability 1 transient local or 2
  // volatile, liveliness 1 automatic; an infinite duration is {2^63 - 1 ns} in seconds and
  // nanoseconds.
  constexpr const char* kInfinite = "\n    sec: 9223372036\n    nsec: 854775807";
  return {
      {"offered_qos_profiles", std::string("- history: 1\n  depth: ") + (latched ? "1" : "10") +
                                   "\n  reliability: 1\n  durability: " + (latched ? "1" : "2") +
                                   "\n  deadline:" + kInfinite + "\n  lifespan:" + kInfinite +
                                   "\n  liveliness: 1\n  liveliness_lease_duration:" + kInfinite +
                                   "\n  avoid_ros_namespace_conventions: false\n"}};
}

void write_time(CdrWriter& w, std::uint64_t t_ns) {
  w.i32(static_cast<std::int32_t>(t_ns / 1'000'000'000u));
  w.u32(static_cast<std::uint32_t>(t_ns % 1'000'000'000u));
}

void write_header(CdrWriter& w, std::uint64_t t_ns, std::string_view frame_id) {
  write_time(w, t_ns);
  w.string(frame_id);
}

void write_vector3(CdrWriter& w, const Eigen::Vector3d& v) {
  w.f64(v.x());
  w.f64(v.y());
  w.f64(v.z());
}

void write_quaternion(CdrWriter& w, const Eigen::Quaterniond& q) {
  w.f64(q.x());
  w.f64(q.y());
  w.f64(q.z());
  w.f64(q.w());
}

std::string tf_message_schema() {
  return schema("geometry_msgs/TransformStamped[] transforms\n",
                {kTransformStamped, kHeader, kTime, kTransform, kVector3, kQuaternion});
}

void write_tf_message(CdrWriter& w, std::initializer_list<StampedTransform> transforms) {
  w.sequence(transforms.size());
  for (const StampedTransform& t : transforms) {
    write_header(w, t.t_ns, t.parent);
    w.string(t.child);
    write_vector3(w, t.translation);
    write_quaternion(w, t.rotation);
  }
}

namespace {
std::string_view type_name(FieldType type) {
  switch (type) {
    case FieldType::float32:
      return "float32";
    case FieldType::float64:
      return "float64";
    case FieldType::int32:
      return "int32";
    case FieldType::boolean:
      return "bool";
    case FieldType::string:
      return "string";
  }
  return "float64";
}
}  // namespace

std::string field_name(std::string_view column) {
  std::string name(column);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

std::string flat_definition(const std::vector<Field>& fields) {
  std::string text;
  for (const Field& f : fields) {
    text += type_name(f.type);
    text += ' ';
    text += field_name(f.name);
    if (!f.comment.empty()) {
      text += "  # ";
      text += f.comment;
    }
    text += '\n';
  }
  return text;
}

void write_number(CdrWriter& w, FieldType type, double value) {
  switch (type) {
    case FieldType::float32:
      w.f32(static_cast<float>(value));
      return;
    case FieldType::float64:
      w.f64(value);
      return;
    case FieldType::int32:
      w.i32(static_cast<std::int32_t>(std::lround(value)));
      return;
    case FieldType::boolean:
      w.u8(value != 0.0 ? 1 : 0);
      return;
    case FieldType::string:
      break;
  }
  throw std::logic_error("ros2::write_number: a string field takes no number");
}

}  // namespace qpath::ros2
