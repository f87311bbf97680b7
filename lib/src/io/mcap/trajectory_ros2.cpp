#include "qpath/io/mcap/trajectory_ros2.hpp"

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "qpath/io/mcap/cdr.hpp"
#include "qpath/io/mcap/ros2msg.hpp"

namespace qpath {

namespace {

using ros2::write_quaternion;
using ros2::write_vector3;

constexpr ros2::MessageType kMultiDofPoint{
    "trajectory_msgs/MultiDOFJointTrajectoryPoint",
    "geometry_msgs/Transform[] transforms\ngeometry_msgs/Twist[] velocities\n"
    "geometry_msgs/Twist[] accelerations\nbuiltin_interfaces/Duration time_from_start\n"};

// REP 103: NED -> ENU for positions and vectors, and the FLU body's attitude in ENU.
Eigen::Vector3d enu(const Eigen::Vector3d& ned) {
  return {ned.y(), ned.x(), -ned.z()};
}
Eigen::Quaterniond enu_flu(const Eigen::Quaterniond& q_NB) {
  const Eigen::Quaterniond q_EN(0.0, M_SQRT1_2, M_SQRT1_2, 0.0);  // 180 deg about (1, 1, 0)
  const Eigen::Quaterniond q_BF(0.0, 1.0, 0.0, 0.0);              // FRD <- FLU: 180 deg about x
  return (q_EN * q_NB * q_BF).normalized();
}

std::uint64_t nanoseconds(double t_s) {
  return static_cast<std::uint64_t>(std::llround(t_s * 1e9));
}

// builtin_interfaces/Time (and Duration) and std_msgs/Header at t >= 0 [s]: seconds and
// nanoseconds from one rounding (a t just below a second must not lose it).
void time(CdrWriter& w, double t_s) {
  ros2::write_time(w, nanoseconds(t_s));
}
void header(CdrWriter& w, double t_s, const char* frame) {
  ros2::write_header(w, nanoseconds(t_s), frame);
}
void pose(CdrWriter& w, const TrajectorySample& s) {
  write_vector3(w, enu(s.r_N));
  write_quaternion(w, enu_flu(s.q_NB));
}
void twist(CdrWriter& w, const Eigen::Vector3d& linear, const Eigen::Vector3d& angular) {
  write_vector3(w, linear);
  write_vector3(w, angular);
}
void floats(CdrWriter& w, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) w.f32(static_cast<float>(v[i]));
}

// Yaw rate about NED z from the body rates (ZYX Euler angles): (q sin(roll) + r cos(roll)) /
// cos(pitch) [rad/s].
double yaw_rate(const TrajectorySample& s) {
  const Eigen::Matrix3d R = s.q_NB.toRotationMatrix();
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double pitch = -std::asin(std::clamp(R(2, 0), -1.0, 1.0));
  return (s.omega_B_radps.y() * std::sin(roll) + s.omega_B_radps.z() * std::cos(roll)) /
         std::cos(pitch);
}

// Where body x is within 5.7 deg of vertical (|x_B . e_z| above this), PX4's yaw, the heading of
// x_B's horizontal part (its bodyzToAttitude builds x_B from z_B and yaw), is undefined and its
// rate unbounded (1 / cos(pitch): mixed_3d at 7 m/s asked for -56.7 rad/s): the setpoint leaves
// yaw and yawspeed NaN there, "not controlled" by PX4's TrajectorySetpoint rule.
constexpr double kNoseVertical = 0.995;

// Whether PX4's yaw of the sample's attitude is defined (body x not near vertical).
bool px4_yaw_defined(const TrajectorySample& s) {
  return std::abs((s.q_NB * Eigen::Vector3d::UnitX()).z()) <= kNoseVertical;
}

}  // namespace

void write_trajectory_ros2_bag(const std::vector<TrajectorySample>& samples, McapOptions options,
                               OutputFile& out) {
  options.profile = "ros2";
  McapWriter mcap(out, options);
  // The whole flight's topics are sent once: latched (transient local).
  const auto channel = [&mcap](const char* type, const std::string& text, const char* topic,
                               bool latched = false) {
    return ros2::add_cdr_channel(mcap, type, text, topic, ros2::bag_channel_metadata(latched));
  };
  using namespace ros2;
  const std::uint16_t path_channel =
      channel("nav_msgs/msg/Path",
              schema("std_msgs/Header header\ngeometry_msgs/PoseStamped[] poses\n",
                     {kHeader, kTime, kPoseStamped, kPose, kPoint, kQuaternion}),
              "/qpath/path", true);
  const std::uint16_t trajectory_channel = channel(
      "trajectory_msgs/msg/MultiDOFJointTrajectory",
      schema(
          "std_msgs/Header header\nstring[] joint_names\n"
          "trajectory_msgs/MultiDOFJointTrajectoryPoint[] points\n",
          {kHeader, kTime, kMultiDofPoint, kTransform, kVector3, kQuaternion, kTwist, kDuration}),
      "/qpath/trajectory", true);
  const std::uint16_t pose_channel = channel(
      "geometry_msgs/msg/PoseStamped",
      schema(kPoseStamped.definition, {kHeader, kTime, kPose, kPoint, kQuaternion}), "/qpath/pose");
  const std::uint16_t tf_channel = channel(kTfMessage.data(), tf_message_schema(), "/tf");
  const std::uint16_t px4_channel = channel(
      "px4_msgs/msg/TrajectorySetpoint",
      "uint64 timestamp\nfloat32[3] position\nfloat32[3] velocity\nfloat32[3] acceleration\n"
      "float32[3] jerk\nfloat32 yaw\nfloat32 yawspeed\n",
      "/fmu/in/trajectory_setpoint");

  {  // The whole flight, once.
    CdrWriter path;
    header(path, 0.0, "map");
    path.sequence(samples.size());
    for (const TrajectorySample& s : samples) {
      header(path, s.t_s, "map");
      pose(path, s);
    }
    mcap.write_message(path_channel, 0, path.bytes());
    CdrWriter trajectory;
    header(trajectory, 0.0, "map");
    trajectory.sequence(1);
    trajectory.string("base_link");
    trajectory.sequence(samples.size());
    for (const TrajectorySample& s : samples) {
      trajectory.sequence(1);
      pose(trajectory, s);
      const Eigen::Vector3d rates_flu(s.omega_B_radps.x(), -s.omega_B_radps.y(),
                                      -s.omega_B_radps.z());
      trajectory.sequence(1);
      twist(trajectory, enu(s.v_N), rates_flu);
      trajectory.sequence(1);
      twist(trajectory, enu(s.a_N), Eigen::Vector3d::Zero());
      time(trajectory, s.t_s);
    }
    mcap.write_message(trajectory_channel, 0, trajectory.bytes());
  }
  for (const TrajectorySample& s : samples) {
    const std::uint64_t t_ns = nanoseconds(s.t_s);
    CdrWriter p;
    header(p, s.t_s, "map");
    pose(p, s);
    mcap.write_message(pose_channel, t_ns, p.bytes());
    CdrWriter tf;
    tf.sequence(1);
    header(tf, s.t_s, "map");
    tf.string("base_link");
    pose(tf, s);  // (a Transform is laid out as a Pose: a vector and a quaternion)
    mcap.write_message(tf_channel, t_ns, tf.bytes());
    CdrWriter px4;
    px4.u64(static_cast<std::uint64_t>(std::llround(s.t_s * 1e6)));
    floats(px4, s.r_N);
    floats(px4, s.v_N);
    floats(px4, s.a_N);
    floats(px4, s.j_N);
    const bool yaw_defined = px4_yaw_defined(s);
    px4.f32(yaw_defined ? static_cast<float>(s.yaw_rad) : NAN);
    px4.f32(yaw_defined ? static_cast<float>(yaw_rate(s)) : NAN);
    mcap.write_message(px4_channel, t_ns, px4.bytes());
  }
  mcap.finish();
}

}  // namespace qpath
