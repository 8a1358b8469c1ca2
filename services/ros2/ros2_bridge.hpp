// echelon ros2-bridge: a fleet as ROS 2 sees it (docs/ros2.md). Joins a running fleet's domain
// as an observer and publishes, with ROS 2's topic names, types and QoS: rt/robot_N/odom
// (nav_msgs/Odometry), rt/tf (tf2_msgs/TFMessage), rt/clock (rosgraph_msgs/Clock, for
// use_sim_time) and rt/formation/markers (visualization_msgs/MarkerArray); it takes formation
// switches on rt/formation/request (echelon_msgs/FormationRequest), passes them to the
// formation manager as `echelon formation set` does, and answers on rt/formation/status.
#pragma once

#include <cstdint>
#include <string>

namespace echelon::ros2 {

struct Options {
  std::uint32_t domain = 0;  // the fleet's
  int ros_domain = -1;       // ROS 2's (ROS_DOMAIN_ID); -1: the fleet's
  bool ros_plain = false;    // the ROS 2 side without DDS Security (on a domain of its own)
  std::string qos;
  std::string scenario;     // optional: outlines, the leader's path, the checks of samples
  double max_rate_hz = 50;  // odometry, transforms and clock at most this often (wall clock)
  double markers_hz = 10;
  double timeout_s = 5.0;  // how long a forwarded request waits for the manager's answer
  std::string fixed_frame = "world";
};

int run(const Options& o);

}  // namespace echelon::ros2
