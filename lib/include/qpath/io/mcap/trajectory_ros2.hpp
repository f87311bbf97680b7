#pragma once
// The trajectory in time as a ROS 2 bag: MCAP with the ros2 profile, ros2msg schemas and CDR
// messages, which `ros2 bag play`, rviz2 and Foxglove read (pathcheck --trajectory FILE.mcap).
// ROS frames follow REP 103: `map` is east-north-up and `base_link` forward-left-up, so NED
// positions become (y, x, -z) and the FRD attitude is turned into FLU. PX4's setpoint stays NED.
//
// Topics (log time = the trajectory's time from 0):
//   /qpath/path                   nav_msgs/msg/Path, the whole flight's poses, once at t = 0
//   /qpath/trajectory             trajectory_msgs/msg/MultiDOFJointTrajectory, every sample with
//                                 its velocity and acceleration (map) and body rates, once
//   /qpath/pose                   geometry_msgs/msg/PoseStamped at every sample
//   /tf                           tf2_msgs/msg/TFMessage, map -> base_link at every sample
//   /fmu/in/trajectory_setpoint   px4_msgs/msg/TrajectorySetpoint (NED, timestamp in us from
//                                 the start: add the vehicle's boot time to fly it)

#include <vector>

#include "qpath/flight/trajectory.hpp"
#include "qpath/io/mcap/mcap_writer.hpp"
#include "qpath/io/output_file.hpp"

namespace qpath {

//! Writes the bag (options.profile is set to "ros2").
void write_trajectory_ros2_bag(const std::vector<TrajectorySample>& samples, McapOptions options,
                               OutputFile& out);

}  // namespace qpath
