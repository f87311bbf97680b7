#include "qpath/io/mcap/foxglove.hpp"

#include <cmath>
#include <initializer_list>
#include <utility>

namespace qpath::foxglove {

namespace {

// Pieces of jsonschema text, written with the JsonWriter. Each writes one member `key`.

void required(JsonWriter& w, std::initializer_list<std::string_view> names) {
  w.begin_array("required");
  for (std::string_view n : names) w.string(n);
  w.end_array();
}

void typed(JsonWriter& w, std::string_view key, std::string_view type,
           std::string_view description) {
  w.begin_object(key).string("type", type);
  if (!description.empty()) w.string("description", description);
  w.end_object();
}

void time_schema(JsonWriter& w, std::string_view key, bool duration, std::string_view description) {
  w.begin_object(key).string("type", "object").string("title", duration ? "duration" : "time");
  w.begin_object("properties");
  w.begin_object("sec").string("type", "integer");
  if (!duration) w.integer("minimum", 0);
  w.end_object();
  w.begin_object("nsec").string("type", "integer").integer("minimum", 0);
  w.integer("maximum", 999'999'999).end_object();
  w.end_object();
  required(w, {"sec", "nsec"});
  w.string("description", description).end_object();
}

// An object schema whose properties are all numbers, each (name, description), all required.
void number_object_schema(JsonWriter& w, std::string_view key, std::string_view title,
                          std::string_view description,
                          std::initializer_list<std::pair<const char*, const char*>> fields) {
  w.begin_object(key).string("title", title).string("description", description);
  w.string("type", "object").begin_object("properties");
  for (const auto& [name, text] : fields) typed(w, name, "number", text);
  w.end_object();
  w.begin_array("required");
  for (const auto& field : fields) w.string(field.first);
  w.end_array();
  w.end_object();
}

void vector3_schema(JsonWriter& w, std::string_view key, std::string_view title,
                    std::string_view description) {
  number_object_schema(w, key, title, description,
                       {{"x", "x coordinate"}, {"y", "y coordinate"}, {"z", "z coordinate"}});
}

void quaternion_schema(JsonWriter& w, std::string_view key, std::string_view description) {
  number_object_schema(w, key, "foxglove.Quaternion", description,
                       {{"x", "x value"}, {"y", "y value"}, {"z", "z value"}, {"w", "w value"}});
}

void pose_schema(JsonWriter& w, std::string_view key, std::string_view description) {
  w.begin_object(key).string("title", "foxglove.Pose").string("description", description);
  w.string("type", "object").begin_object("properties");
  vector3_schema(w, "position", "foxglove.Vector3", "Position in the frame [m]");
  quaternion_schema(w, "orientation", "Orientation in the frame");
  w.end_object();
  required(w, {"position", "orientation"});
  w.end_object();
}

void color_schema(JsonWriter& w, std::string_view key, std::string_view description) {
  number_object_schema(w, key, "foxglove.Color", description,
                       {{"r", "red in [0, 1]"},
                        {"g", "green in [0, 1]"},
                        {"b", "blue in [0, 1]"},
                        {"a", "alpha in [0, 1]"}});
}

// An array of objects of a type qpath never writes (kept loose: items are objects).
void object_array_schema(JsonWriter& w, std::string_view key, std::string_view item_title,
                         std::string_view description) {
  w.begin_object(key).string("type", "array").string("description", description);
  w.begin_object("items").string("title", item_title).string("type", "object").end_object();
  w.end_object();
}

void line_primitive_schema(JsonWriter& w) {
  w.begin_object("items").string("title", "foxglove.LinePrimitive");
  w.string("description", "Points joined by lines").string("type", "object");
  w.begin_object("properties");
  w.begin_object("type").string("title", "foxglove.LineType").begin_array("oneOf");
  w.begin_object().string("title", "LINE_STRIP").integer("const", 0).end_object();
  w.begin_object().string("title", "LINE_LOOP").integer("const", 1).end_object();
  w.begin_object().string("title", "LINE_LIST").integer("const", 2).end_object();
  w.end_array().end_object();
  pose_schema(w, "pose", "Origin of the points in the entity's frame");
  typed(w, "thickness", "number", "Line thickness");
  typed(w, "scale_invariant", "boolean", "thickness in screen pixels (true) or metres (false)");
  w.begin_object("points").string("type", "array").string("description", "Points of the line");
  vector3_schema(w, "items", "foxglove.Point3", "A point [m]");
  w.end_object();
  color_schema(w, "color", "Colour of the whole line (unless colors is non-empty)");
  w.begin_object("colors").string("type", "array").string("description", "Per-point colours");
  color_schema(w, "items", "A colour");
  w.end_object();
  w.begin_object("indices").string("type", "array").string("description", "Indices into points");
  w.begin_object("items").string("type", "integer").integer("minimum", 0).end_object();
  w.end_object();
  w.end_object();  // properties
  required(
      w, {"type", "pose", "thickness", "scale_invariant", "points", "color", "colors", "indices"});
  w.end_object();
}

void write_vector3(JsonWriter& w, std::string_view key, const Eigen::Vector3d& v) {
  w.begin_object(key).number("x", v.x()).number("y", v.y()).number("z", v.z()).end_object();
}

void write_quaternion(JsonWriter& w, std::string_view key, const Eigen::Quaterniond& q) {
  w.begin_object(key).number("x", q.x()).number("y", q.y()).number("z", q.z());
  w.number("w", q.w()).end_object();
}

void write_pose(JsonWriter& w, std::string_view key, const Eigen::Vector3d& position,
                const Eigen::Quaterniond& orientation) {
  w.begin_object(key);
  write_vector3(w, "position", position);
  write_quaternion(w, "orientation", orientation);
  w.end_object();
}

void write_color(JsonWriter& w, std::string_view key, const Color& c) {
  w.begin_object(key).number("r", c.r).number("g", c.g).number("b", c.b).number("a", c.a);
  w.end_object();
}

}  // namespace

std::string pose_in_frame_schema() {
  JsonWriter w;
  w.begin_object().string("title", kPoseInFrame);
  w.string("description", "A timestamped pose in a frame").string("type", "object");
  w.begin_object("properties");
  time_schema(w, "timestamp", false, "Time of the pose");
  typed(w, "frame_id", "string", "Frame of the position and orientation");
  pose_schema(w, "pose", "Pose in the frame");
  w.end_object();
  required(w, {"timestamp", "frame_id", "pose"});
  w.end_object();
  return std::string(w.view());
}

std::string frame_transform_schema() {
  JsonWriter w;
  w.begin_object().string("title", kFrameTransform);
  w.string("description", "Position and orientation of a child frame in a parent frame");
  w.string("type", "object").begin_object("properties");
  time_schema(w, "timestamp", false, "Time of the transform");
  typed(w, "parent_frame_id", "string", "Parent frame");
  typed(w, "child_frame_id", "string", "Child frame");
  vector3_schema(w, "translation", "foxglove.Vector3", "Child origin in the parent frame [m]");
  quaternion_schema(w, "rotation", "Child orientation in the parent frame");
  w.end_object();
  required(w, {"timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"});
  w.end_object();
  return std::string(w.view());
}

std::string scene_update_schema() {
  JsonWriter w;
  w.begin_object().string("title", kSceneUpdate);
  w.string("description", "Entities to add to or remove from a 3D scene");
  w.string("type", "object").begin_object("properties");

  w.begin_object("deletions").string("type", "array").string("description", "Entities to remove");
  w.begin_object("items").string("title", "foxglove.SceneEntityDeletion").string("type", "object");
  w.begin_object("properties");
  time_schema(w, "timestamp", false, "Only matching entities older than this are deleted");
  w.begin_object("type").string("title", "foxglove.SceneEntityDeletionType").begin_array("oneOf");
  w.begin_object().string("title", "MATCHING_ID").integer("const", 0).end_object();
  w.begin_object().string("title", "ALL").integer("const", 1).end_object();
  w.end_array().end_object();
  typed(w, "id", "string", "Entity to delete (type MATCHING_ID)");
  w.end_object();
  required(w, {"timestamp", "type", "id"});
  w.end_object();  // items
  w.end_object();  // deletions

  w.begin_object("entities").string("type", "array").string("description", "Entities to add");
  w.begin_object("items").string("title", "foxglove.SceneEntity").string("type", "object");
  w.begin_object("properties");
  time_schema(w, "timestamp", false, "Time of the entity");
  typed(w, "frame_id", "string", "Frame of the entity");
  typed(w, "id", "string", "Replaces any earlier entity with this id on the topic");
  time_schema(w, "lifetime", true, "Removed after this long; zero: kept until replaced");
  typed(w, "frame_locked", "boolean", "Follow frame_id as it moves");
  w.begin_object("metadata").string("type", "array").string("description", "Key-value pairs");
  w.begin_object("items").string("title", "foxglove.KeyValuePair").string("type", "object");
  w.begin_object("properties");
  typed(w, "key", "string", "");
  typed(w, "value", "string", "");
  w.end_object();
  required(w, {"key", "value"});
  w.end_object().end_object();
  object_array_schema(w, "arrows", "foxglove.ArrowPrimitive", "Arrows");
  object_array_schema(w, "cubes", "foxglove.CubePrimitive", "Cubes");
  object_array_schema(w, "spheres", "foxglove.SpherePrimitive", "Spheres");
  object_array_schema(w, "cylinders", "foxglove.CylinderPrimitive", "Cylinders");
  w.begin_object("lines").string("type", "array").string("description", "Lines");
  line_primitive_schema(w);
  w.end_object();
  object_array_schema(w, "triangles", "foxglove.TriangleListPrimitive", "Triangles");
  object_array_schema(w, "texts", "foxglove.TextPrimitive", "Texts");
  object_array_schema(w, "models", "foxglove.ModelPrimitive", "Models");
  w.end_object();  // properties
  required(w, {"timestamp", "frame_id", "id", "lifetime", "frame_locked", "metadata", "arrows",
               "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"});
  w.end_object();  // items
  w.end_object();  // entities

  w.end_object();  // properties
  required(w, {"deletions", "entities"});
  w.end_object();
  return std::string(w.view());
}

void write_time(JsonWriter& w, std::string_view key, std::uint64_t time_ns) {
  w.begin_object(key);
  w.integer("sec", static_cast<std::int64_t>(time_ns / 1'000'000'000u));
  w.integer("nsec", static_cast<std::int64_t>(time_ns % 1'000'000'000u));
  w.end_object();
}

void write_pose_in_frame(JsonWriter& w, std::uint64_t timestamp_ns, std::string_view frame_id,
                         const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation) {
  w.begin_object();
  write_time(w, "timestamp", timestamp_ns);
  w.string("frame_id", frame_id);
  write_pose(w, "pose", position, orientation);
  w.end_object();
}

void write_frame_transform(JsonWriter& w, std::uint64_t timestamp_ns,
                           std::string_view parent_frame_id, std::string_view child_frame_id,
                           const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation) {
  w.begin_object();
  write_time(w, "timestamp", timestamp_ns);
  w.string("parent_frame_id", parent_frame_id).string("child_frame_id", child_frame_id);
  write_vector3(w, "translation", translation);
  write_quaternion(w, "rotation", rotation);
  w.end_object();
}

Eigen::Quaterniond ned_in_enu_rotation() {
  // x_enu = y_ned, y_enu = x_ned, z_enu = -z_ned.
  const double h = std::sqrt(0.5);
  return {0.0, h, h, 0.0};
}

void write_ned_in_enu(JsonWriter& w, std::uint64_t timestamp_ns) {
  write_frame_transform(w, timestamp_ns, kEnuFrame, kNedFrame, Eigen::Vector3d::Zero(),
                        ned_in_enu_rotation());
}

void write_scene_update(JsonWriter& w, const std::vector<SceneEntity>& entities) {
  w.begin_object();
  w.begin_array("deletions").end_array();
  w.begin_array("entities");
  for (const SceneEntity& e : entities) {
    w.begin_object();
    write_time(w, "timestamp", e.timestamp_ns);
    w.string("frame_id", e.frame_id).string("id", e.id);
    w.begin_object("lifetime");
    w.integer("sec", static_cast<std::int64_t>(e.lifetime_ns / 1'000'000'000u));
    w.integer("nsec", static_cast<std::int64_t>(e.lifetime_ns % 1'000'000'000u));
    w.end_object();
    w.boolean("frame_locked", e.frame_locked);
    w.begin_array("metadata").end_array();
    for (const char* empty : {"arrows", "cubes", "spheres", "cylinders"}) {
      w.begin_array(empty).end_array();
    }
    w.begin_array("lines");
    for (const Line& line : e.lines) {
      w.begin_object().integer("type", static_cast<int>(line.type));
      write_pose(w, "pose", Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity());
      w.number("thickness", line.thickness).boolean("scale_invariant", line.scale_invariant);
      w.begin_array("points");
      for (const Eigen::Vector3d& p : line.points) {
        w.begin_object().number("x", p.x()).number("y", p.y()).number("z", p.z()).end_object();
      }
      w.end_array();
      write_color(w, "color", line.color);
      w.begin_array("colors").end_array().begin_array("indices").end_array();
      w.end_object();
    }
    w.end_array();
    for (const char* empty : {"triangles", "texts", "models"}) w.begin_array(empty).end_array();
    w.end_object();
  }
  w.end_array();
  w.end_object();
}

}  // namespace qpath::foxglove
