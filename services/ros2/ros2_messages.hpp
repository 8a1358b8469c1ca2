// What the ROS 2 bridge publishes, made from what it hears on echelon's bus: odometry and
// transforms per robot, the clock, and the formation as RViz markers. No DDS entities here (the
// types are the generated ROS 2 messages, idl/ros2/ros2_interfaces.idl), so tests can check
// them directly.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "echelon/controllers/paths.hpp"
#include "echelon/formation/footprint.hpp"
#include "echelon/formation/plan.hpp"
#include "ros2_interfaces.h"

namespace echelon::ros2 {

// The frames of REP 105, for a simulator's ground truth: one fixed frame for the world (the
// scenario's coordinates) and a base_link per robot, namespaced like its topics.
struct Frames {
  std::string fixed = "world";
  std::string robot(std::uint32_t id) const { return "robot_" + std::to_string(id) + "/base_link"; }
};

// A robot's odometry topic, rt/robot_N/odom (the other ROS 2 topics: dds::kRos2Tf and the rest,
// echelon/common/endpoints.hpp).
std::string odom_topic(std::uint32_t id);

struct RobotState {
  std::uint32_t id = 0;
  double x = 0, y = 0, phi = 0, speed = 0, yaw_rate = 0;
};

// A sim time (s from the run's start) as a ROS 2 time stamp; t < 0 gives 0.
builtin_interfaces::msg::Time stamp(double t);

// The robot's pose in the fixed frame and its twist in its own frame (forward speed, yaw rate),
// as nav_msgs/Odometry has them. The covariances are 0: this is the simulator's ground truth.
nav_msgs::msg::Odometry odometry(const RobotState& r, double t, const Frames& f);

// One transform per robot, fixed frame to its base_link.
tf2_msgs::msg::TFMessage transforms(const std::vector<RobotState>& robots, double t,
                                    const Frames& f);

// What a robot's agent last said of itself (its torque sample), for the markers.
struct RobotRole {
  std::uint32_t id = 0;
  int role = 2;  // 0 leader, 1 follower, 2 unassigned, -1 not heard
  std::uint32_t reference = 0;
  bool alive = false;
};

// The formation for RViz (namespaces: outline, heading, label, desired, links): each robot's
// outline and heading in its own frame (frame-locked, so they ride on /tf), its id and role,
// the followers' (and, with the path, the leader's) desired positions, and a line from each
// follower to the robot it keeps station on. `plan` may be null (no plan in force yet).
visualization_msgs::msg::MarkerArray markers(const std::vector<RobotState>& robots,
                                             const std::vector<RobotRole>& roles, double t,
                                             const formation::Plan* plan, std::uint32_t leader_id,
                                             const control::ReferencePath* path,
                                             const formation::Footprint& footprint,
                                             const Frames& f);

}  // namespace echelon::ros2
