// The endpoints table: its types are the ones the generated type supports register, and its
// profiles by mode are the ones the services took before the table (tests/structure/
// check_endpoints.py checks them against the QoS file).
#include <gtest/gtest.h>

#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "echelon/common/endpoints.hpp"
#include "echelonPubSubTypes.h"
#include "ros2_interfacesPubSubTypes.h"

namespace echelon::dds {
namespace {

TEST(Endpoints, TypesAreTheGeneratedOnes) {
  const std::vector<std::pair<const Endpoint*, std::string>> types = {
      {&kWorld, msg::WorldStatePubSubType().getName()},
      {&kTorque, msg::WheelTorquePubSubType().getName()},
      {&kPose, msg::RobotPosePubSubType().getName()},
      {&kPlan, msg::FormationPlanPubSubType().getName()},
      {&kRequest, msg::FormationRequestPubSubType().getName()},
      {&kStatus, msg::FormationStatusPubSubType().getName()},
      {&kReady, msg::ServiceReadyPubSubType().getName()},
      {&kLinks, msg::LinkStatusPubSubType().getName()},
      {&kNetRequest, msg::NetRequestPubSubType().getName()},
      {&kNetStatus, msg::NetStatusPubSubType().getName()},
      {&kRos2Odom, nav_msgs::msg::OdometryPubSubType().getName()},
      {&kRos2Tf, tf2_msgs::msg::TFMessagePubSubType().getName()},
      {&kRos2Clock, rosgraph_msgs::msg::ClockPubSubType().getName()},
      {&kRos2Markers, visualization_msgs::msg::MarkerArrayPubSubType().getName()},
      {&kRos2Request, echelon_msgs::msg::FormationRequestPubSubType().getName()},
      {&kRos2Status, echelon_msgs::msg::FormationStatusPubSubType().getName()}};
  ASSERT_EQ(types.size(), std::size(kEndpoints));
  for (const auto& [endpoint, type] : types) EXPECT_EQ(endpoint->type, type) << endpoint->topic;
}

TEST(Endpoints, ProfilesByMode) {
  EXPECT_STREQ(profile(kWorld, Mode::kLockstep), "echelon.world.lockstep");
  EXPECT_STREQ(profile(kWorld, Mode::kRealtime), "echelon.world.realtime");
  EXPECT_STREQ(profile(kWorld, Mode::kObserver), "echelon.world.realtime");
  EXPECT_STREQ(profile(kPose, Mode::kLockstep), "echelon.pose.lockstep");
  EXPECT_STREQ(profile(kPose, Mode::kRealtime), "echelon.pose.realtime");
  EXPECT_STREQ(profile(kTorque, Mode::kLockstep), "echelon.torque");
  EXPECT_STREQ(profile(kTorque, Mode::kRealtime), "echelon.torque");
  EXPECT_STREQ(profile(kTorque, Mode::kObserver), "echelon.torque.observer");
  EXPECT_STREQ(profile(kPlan), "echelon.plan");
  EXPECT_STREQ(profile(kReady), "echelon.ready");
  EXPECT_STREQ(profile(kLinks), "echelon.link");
  for (const Endpoint* e : {&kRequest, &kStatus, &kNetRequest, &kNetStatus})
    EXPECT_STREQ(profile(*e, Mode::kRealtime), "echelon.request") << e->topic;
  EXPECT_STREQ(profile(kRos2Tf), "echelon.ros2.tf");
  for (const Endpoint* e : {&kRos2Odom, &kRos2Clock, &kRos2Markers, &kRos2Request, &kRos2Status})
    EXPECT_STREQ(profile(*e, Mode::kObserver), "echelon.ros2") << e->topic;
}

}  // namespace
}  // namespace echelon::dds
