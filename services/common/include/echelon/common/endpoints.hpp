// Every endpoint of the project in one table: its topic, its type (the name the generated type
// support registers) and the QoS profile (deploy/qos/loopback.xml, docs/qos.md) its writers and
// readers take in each mode. A profile name stands for a data_writer and a data_reader profile
// alike. No profile name is spelled anywhere else in services/ or bench/ (tests/structure/
// check_endpoints.py checks that, and that the table and the XML name the same profiles).
#pragma once

#include <cstddef>
#include <string_view>

namespace echelon::dds {

struct Endpoint {
  const char* topic;
  const char* type;
  const char* lockstep;  // in a lockstep run: every sample reaches every reader
  const char* realtime;  // in a real-time run
  const char* observer;  // a reader that draws the newest, holds no writer back (monitor)
};

// How a service takes part: in a lockstep or a real-time run, or as an observer.
enum class Mode { kLockstep, kRealtime, kObserver };

constexpr const char* profile(const Endpoint& e, Mode m) {
  switch (m) {
    case Mode::kLockstep:
      return e.lockstep;
    case Mode::kRealtime:
      return e.realtime;
    case Mode::kObserver:
      return e.observer;
  }
  return e.realtime;
}

// The profile of an endpoint that has one for every mode; for one whose profile depends on the
// mode, the call does not compile (the throw is reached at compile time).
consteval const char* profile(const Endpoint& e) {
  const std::string_view one = e.realtime;
  if (one != e.lockstep || one != e.observer) throw "this endpoint's profile depends on the mode";
  return e.realtime;
}

// The fleet's bus: topic, type; lockstep, realtime and observer profile.
inline constexpr Endpoint kWorld{"echelon/world_state", "echelon::msg::WorldState",
                                 "echelon.world.lockstep", "echelon.world.realtime",
                                 "echelon.world.realtime"};
inline constexpr Endpoint kTorque{"echelon/wheel_torque", "echelon::msg::WheelTorque",
                                  "echelon.torque", "echelon.torque", "echelon.torque.observer"};
inline constexpr Endpoint kPose{"echelon/robot_pose", "echelon::msg::RobotPose",
                                "echelon.pose.lockstep", "echelon.pose.realtime",
                                "echelon.pose.realtime"};
inline constexpr Endpoint kPlan{"echelon/formation_plan", "echelon::msg::FormationPlan",
                                "echelon.plan", "echelon.plan", "echelon.plan"};
inline constexpr Endpoint kRequest{"echelon/formation_request", "echelon::msg::FormationRequest",
                                   "echelon.request", "echelon.request", "echelon.request"};
inline constexpr Endpoint kStatus{"echelon/formation_status", "echelon::msg::FormationStatus",
                                  "echelon.request", "echelon.request", "echelon.request"};
inline constexpr Endpoint kReady{"echelon/service_ready", "echelon::msg::ServiceReady",
                                 "echelon.ready", "echelon.ready", "echelon.ready"};
inline constexpr Endpoint kLinks{"echelon/link_status", "echelon::msg::LinkStatus", "echelon.link",
                                 "echelon.link", "echelon.link"};
inline constexpr Endpoint kNetRequest{"echelon/net_request", "echelon::msg::NetRequest",
                                      "echelon.request", "echelon.request", "echelon.request"};
inline constexpr Endpoint kNetStatus{"echelon/net_status", "echelon::msg::NetStatus",
                                     "echelon.request", "echelon.request", "echelon.request"};

// The ROS 2 bridge's ROS side ("rt/" is how ROS 2 names its topics on DDS; one odometry topic
// per robot, ros2::odom_topic).
inline constexpr Endpoint kRos2Odom{"rt/robot_N/odom", "nav_msgs::msg::dds_::Odometry_",
                                    "echelon.ros2", "echelon.ros2", "echelon.ros2"};
inline constexpr Endpoint kRos2Tf{"rt/tf", "tf2_msgs::msg::dds_::TFMessage_", "echelon.ros2.tf",
                                  "echelon.ros2.tf", "echelon.ros2.tf"};
inline constexpr Endpoint kRos2Clock{"rt/clock", "rosgraph_msgs::msg::dds_::Clock_", "echelon.ros2",
                                     "echelon.ros2", "echelon.ros2"};
inline constexpr Endpoint kRos2Markers{"rt/formation/markers",
                                       "visualization_msgs::msg::dds_::MarkerArray_",
                                       "echelon.ros2", "echelon.ros2", "echelon.ros2"};
inline constexpr Endpoint kRos2Request{"rt/formation/request",
                                       "echelon_msgs::msg::dds_::FormationRequest_", "echelon.ros2",
                                       "echelon.ros2", "echelon.ros2"};
inline constexpr Endpoint kRos2Status{"rt/formation/status",
                                      "echelon_msgs::msg::dds_::FormationStatus_", "echelon.ros2",
                                      "echelon.ros2", "echelon.ros2"};

// The bounds of idl/echelon.idl that limit a fleet over DDS (tests/structure/check_endpoints.py
// checks they are the IDL's): robots in one world sample, assignments in one plan. In process
// there is no such bound. too_large_for_dds (scenario.hpp) refuses a larger fleet up front.
inline constexpr std::size_t kMaxWorldRobots = 128;
inline constexpr std::size_t kMaxPlanAssignments = 64;

inline constexpr const Endpoint* kEndpoints[] = {
    &kWorld,     &kTorque,      &kPose,        &kPlan,      &kRequest,  &kStatus,
    &kReady,     &kLinks,       &kNetRequest,  &kNetStatus, &kRos2Odom, &kRos2Tf,
    &kRos2Clock, &kRos2Markers, &kRos2Request, &kRos2Status};

}  // namespace echelon::dds
