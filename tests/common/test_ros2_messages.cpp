// What the ROS 2 bridge publishes (services/ros2/ros2_messages.hpp), checked as ROS 2 reads it:
// a heading is a unit quaternion about z, a pose and its transform agree, stamps are the ticks'
// sim times to the nanosecond, and the markers draw the formation where it is.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ros2_messages.hpp"

namespace {

using namespace echelon::ros2;

// The yaw a quaternion about z stands for.
double yaw_of(const geometry_msgs::msg::Quaternion& q) {
  return std::atan2(2 * (q.w() * q.z() + q.x() * q.y()), 1 - 2 * (q.y() * q.y() + q.z() * q.z()));
}

TEST(Ros2Messages, StampsAreTheTicksSimTimesToTheNanosecond) {
  for (int k : {0, 1, 49, 50, 1121, 4'320'000}) {
    const auto s = stamp(k * 0.02);
    EXPECT_EQ(static_cast<std::int64_t>(s.sec()) * 1'000'000'000 + s.nanosec(), k * 20'000'000LL)
        << k;
    EXPECT_LT(s.nanosec(), 1'000'000'000u);
  }
  EXPECT_EQ(stamp(-1).sec(), 0);
  EXPECT_EQ(stamp(std::nan("")).nanosec(), 0u);
}

TEST(Ros2Messages, OdometryIsThePoseInTheWorldAndTheTwistInTheRobotsFrame) {
  const Frames f;
  for (double phi : {0.0, 0.3, -2.0, std::numbers::pi, 7.5}) {
    const auto o = odometry({3, 1.5, -2.25, phi, 0.8, -0.1}, 4.2, f);
    EXPECT_EQ(o.header().frame_id(), "world");
    EXPECT_EQ(o.child_frame_id(), "robot_3/base_link");
    const auto& p = o.pose().pose_();
    EXPECT_EQ(p.position().x(), 1.5);
    EXPECT_EQ(p.position().y(), -2.25);
    EXPECT_EQ(p.position().z(), 0.0);
    const auto& q = p.orientation();
    EXPECT_NEAR(q.x() * q.x() + q.y() * q.y() + q.z() * q.z() + q.w() * q.w(), 1.0, 1e-15);
    EXPECT_NEAR(std::remainder(yaw_of(q) - phi, 2 * std::numbers::pi), 0.0, 1e-12) << phi;
    EXPECT_EQ(o.twist().twist_().linear().x(), 0.8);
    EXPECT_EQ(o.twist().twist_().linear().y(), 0.0);  // nonholonomic: no sideways speed
    EXPECT_EQ(o.twist().twist_().angular().z(), -0.1);
    for (double c : o.pose().covariance()) EXPECT_EQ(c, 0.0);
  }
}

TEST(Ros2Messages, EachRobotsTransformIsItsOdometry) {
  const Frames f{"map"};
  const std::vector<RobotState> robots{{0, 1, 2, 0.5, 1, 0}, {4, -3, 0.25, -1, 0, 0}};
  const auto tf = transforms(robots, 1.0, f);
  ASSERT_EQ(tf.transforms().size(), 2u);
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const auto& t = tf.transforms()[i];
    const auto o = odometry(robots[i], 1.0, f);
    EXPECT_EQ(t.header().frame_id(), "map");
    EXPECT_EQ(t.child_frame_id(), o.child_frame_id());
    EXPECT_EQ(t.header().stamp(), o.header().stamp());
    EXPECT_EQ(t.transform_().translation().x(), o.pose().pose_().position().x());
    EXPECT_EQ(t.transform_().translation().y(), o.pose().pose_().position().y());
    EXPECT_EQ(t.transform_().rotation(), o.pose().pose_().orientation());
  }
}

echelon::formation::Plan column() {
  echelon::formation::Plan p;
  p.shape = "column";
  p.epoch = 1;
  p.leader_id = 0;
  p.assignments = {{1, 0, {3.0, std::numbers::pi}}, {2, 1, {3.0, std::numbers::pi}}};
  return p;
}

std::vector<const visualization_msgs::msg::Marker*> in(
    const visualization_msgs::msg::MarkerArray& a, const std::string& ns) {
  std::vector<const visualization_msgs::msg::Marker*> out;
  for (const auto& m : a.markers())
    if (m.ns() == ns) out.push_back(&m);
  return out;
}

TEST(Ros2Messages, MarkersDrawTheOutlinesRolesSlotsAndLinksOfTheFormation) {
  const std::vector<RobotState> robots{
      {0, 10, 5, 0, 1, 0}, {1, 7.5, 5, 0, 1, 0}, {2, 4, 5.2, 0, 1, 0}};
  const std::vector<RobotRole> roles{{0, 0, 0, true}, {1, 1, 0, true}, {2, 1, 1, false}};
  const auto plan = column();
  const auto a = markers(robots, roles, 0.2, &plan, 0, nullptr, {2.0, 1.5}, Frames{});
  const auto outlines = in(a, "outline");
  ASSERT_EQ(outlines.size(), 3u);
  for (const auto* m : outlines) {
    EXPECT_EQ(m->header().frame_id(), "robot_" + std::to_string(m->id()) + "/base_link");
    EXPECT_TRUE(m->frame_locked());  // rides on /tf
    EXPECT_EQ(m->scale().x(), 2.0);
    EXPECT_EQ(m->scale().y(), 1.5);
    EXPECT_EQ(m->type(), 1);
  }
  // A silent robot is drawn red, the leader orange, a follower blue.
  EXPECT_GT(outlines[2]->color().r(), 0.8f);
  EXPECT_LT(outlines[2]->color().b(), 0.2f);
  EXPECT_GT(outlines[1]->color().b(), 0.8f);
  std::vector<std::string> labels;
  for (const auto* m : in(a, "label")) labels.push_back(m->text());
  EXPECT_EQ(labels, (std::vector<std::string>{"robot 0 (leader)", "robot 1 (follows 0)",
                                              "robot 2 (silent)"}));
  // Slots 3 m behind each reference, in the world frame (no path: the leader has none).
  const auto desired = in(a, "desired");
  ASSERT_EQ(desired.size(), 2u);
  EXPECT_EQ(desired[0]->header().frame_id(), "world");
  EXPECT_NEAR(desired[0]->pose().position().x(), 7.0, 1e-12);
  EXPECT_NEAR(desired[0]->pose().position().y(), 5.0, 1e-12);
  EXPECT_NEAR(desired[1]->pose().position().x(), 4.5, 1e-12);
  // One line per follower, from it to its reference.
  const auto links = in(a, "links");
  ASSERT_EQ(links.size(), 1u);
  EXPECT_EQ(links[0]->type(), 5);
  ASSERT_EQ(links[0]->points().size(), 4u);
  EXPECT_EQ(links[0]->points()[0].x(), 7.5);
  EXPECT_EQ(links[0]->points()[1].x(), 10.0);
  EXPECT_EQ(links[0]->points()[2].x(), 4.0);
  EXPECT_EQ(links[0]->points()[3].x(), 7.5);
}

TEST(Ros2Messages, WithoutAPlanThereAreNoSlotsAndTheLinksAreDeleted) {
  const std::vector<RobotState> robots{{0, 0, 0, 0, 0, 0}, {1, -3, 0, 0, 0, 0}};
  const auto a = markers(robots, {}, 0, nullptr, 0, nullptr, {2.0, 1.5}, Frames{});
  EXPECT_TRUE(in(a, "desired").empty());
  const auto links = in(a, "links");
  ASSERT_EQ(links.size(), 1u);
  EXPECT_EQ(links[0]->action(), 2);                 // RViz: delete (a line list needs points)
  EXPECT_EQ(in(a, "label")[1]->text(), "robot 1");  // nothing heard of its agent yet
}

}  // namespace
