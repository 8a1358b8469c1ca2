#include "ros2_messages.hpp"

#include <cmath>
#include <map>

#include "echelon/experiment/run.hpp"

namespace echelon::ros2 {

namespace {

constexpr std::int32_t kArrow = 0, kCube = 1, kSphere = 2, kLineList = 5, kText = 9;

std_msgs::msg::Header header(double t, const std::string& frame) {
  std_msgs::msg::Header h;
  h.stamp(stamp(t));
  h.frame_id(frame);
  return h;
}

// A planar heading as a quaternion: a rotation of phi about z.
geometry_msgs::msg::Quaternion yaw(double phi) {
  geometry_msgs::msg::Quaternion q;
  q.x(0), q.y(0), q.z(std::sin(phi / 2)), q.w(std::cos(phi / 2));
  return q;
}

geometry_msgs::msg::Point point(double x, double y, double z) {
  geometry_msgs::msg::Point p;
  p.x(x), p.y(y), p.z(z);
  return p;
}

std_msgs::msg::ColorRGBA color(float r, float g, float b, float a = 1.0f) {
  std_msgs::msg::ColorRGBA c;
  c.r(r), c.g(g), c.b(b), c.a(a);
  return c;
}

// Leader orange, follower blue, unassigned grey; a robot whose agent is silent, red.
std_msgs::msg::ColorRGBA role_color(const RobotRole* r) {
  if (!r || !r->alive) return color(0.85f, 0.15f, 0.15f);
  if (r->role == 0) return color(0.95f, 0.55f, 0.1f);
  if (r->role == 1) return color(0.2f, 0.45f, 0.85f);
  return color(0.55f, 0.55f, 0.55f);
}

visualization_msgs::msg::Marker marker(const char* ns, std::int32_t id, std::int32_t type, double t,
                                       const std::string& frame) {
  visualization_msgs::msg::Marker m;
  m.header(header(t, frame));
  m.ns(ns);
  m.id(id);
  m.type(type);
  m.action(0);
  m.pose().orientation(yaw(0));
  return m;
}

std::string role_text(std::uint32_t id, const RobotRole* r) {
  std::string s = "robot " + std::to_string(id);
  if (!r || r->role < 0) return s;
  if (!r->alive) return s + " (silent)";
  if (r->role == 0) return s + " (leader)";
  if (r->role == 1) return s + " (follows " + std::to_string(r->reference) + ")";
  return s + " (unassigned)";
}

}  // namespace

std::string odom_topic(std::uint32_t id) { return "rt/robot_" + std::to_string(id) + "/odom"; }

builtin_interfaces::msg::Time stamp(double t) {
  builtin_interfaces::msg::Time s;
  if (!(t > 0)) return s;
  // Rounded to the nanosecond: a tick's sim time (k x 0.02 s) comes out as the exact stamp.
  const auto ns = static_cast<std::int64_t>(std::llround(t * 1e9));
  s.sec(static_cast<std::int32_t>(ns / 1000000000));
  s.nanosec(static_cast<std::uint32_t>(ns % 1000000000));
  return s;
}

nav_msgs::msg::Odometry odometry(const RobotState& r, double t, const Frames& f) {
  nav_msgs::msg::Odometry o;
  o.header(header(t, f.fixed));
  o.child_frame_id(f.robot(r.id));
  o.pose().pose_().position(point(r.x, r.y, 0));
  o.pose().pose_().orientation(yaw(r.phi));
  o.twist().twist_().linear().x(r.speed);
  o.twist().twist_().angular().z(r.yaw_rate);
  return o;
}

tf2_msgs::msg::TFMessage transforms(const std::vector<RobotState>& robots, double t,
                                    const Frames& f) {
  tf2_msgs::msg::TFMessage m;
  for (const auto& r : robots) {
    geometry_msgs::msg::TransformStamped ts;
    ts.header(header(t, f.fixed));
    ts.child_frame_id(f.robot(r.id));
    ts.transform_().translation().x(r.x);
    ts.transform_().translation().y(r.y);
    ts.transform_().rotation(yaw(r.phi));
    m.transforms().push_back(std::move(ts));
  }
  return m;
}

visualization_msgs::msg::MarkerArray markers(const std::vector<RobotState>& robots,
                                             const std::vector<RobotRole>& roles, double t,
                                             const formation::Plan* plan, std::uint32_t leader_id,
                                             const control::ReferencePath* path,
                                             const formation::Footprint& footprint,
                                             const Frames& f) {
  std::map<std::uint32_t, const RobotRole*> role_of;
  for (const auto& r : roles) role_of[r.id] = &r;
  std::map<std::uint32_t, control::RobotMeasurement> measured;
  for (const auto& r : robots) measured[r.id] = {r.x, r.y, r.phi, r.speed, r.yaw_rate};
  const formation::StateLookup lookup = [&](std::uint32_t id) -> const control::RobotMeasurement* {
    const auto it = measured.find(id);
    return it == measured.end() ? nullptr : &it->second;
  };

  visualization_msgs::msg::MarkerArray out;
  auto links = marker("links", 0, kLineList, t, f.fixed);
  links.scale().x(0.05);
  links.color(color(0.3f, 0.3f, 0.3f, 0.8f));
  for (const auto& r : robots) {
    const auto it = role_of.find(r.id);
    const RobotRole* role = it == role_of.end() ? nullptr : it->second;
    const auto id = static_cast<std::int32_t>(r.id);

    auto outline = marker("outline", id, kCube, t, f.robot(r.id));
    outline.frame_locked(true);
    outline.pose().position().z(0.1);
    outline.scale().x(footprint.length_m), outline.scale().y(footprint.width_m),
        outline.scale().z(0.2);
    outline.color(role_color(role));
    outline.color().a(0.6f);
    out.markers().push_back(std::move(outline));

    auto heading = marker("heading", id, kArrow, t, f.robot(r.id));
    heading.frame_locked(true);
    heading.pose().position().z(0.25);
    heading.scale().x(footprint.length_m * 0.6), heading.scale().y(0.12), heading.scale().z(0.12);
    heading.color(color(0.1f, 0.1f, 0.1f));
    out.markers().push_back(std::move(heading));

    auto label = marker("label", id, kText, t, f.robot(r.id));
    label.frame_locked(true);
    label.pose().position().z(0.8);
    label.scale().z(0.4);
    label.color(color(0.1f, 0.1f, 0.1f));
    label.text(role_text(r.id, role));
    out.markers().push_back(std::move(label));

    double xd = 0, yd = 0;
    if (experiment::desired_position(r.id, t, plan, leader_id, path, lookup, xd, yd)) {
      auto desired = marker("desired", id, kSphere, t, f.fixed);
      desired.pose().position(point(xd, yd, 0.05));
      desired.scale().x(0.3), desired.scale().y(0.3), desired.scale().z(0.1);
      desired.color(role_color(role));
      out.markers().push_back(std::move(desired));
    }
    if (plan && r.id != plan->leader_id)
      if (const auto* a = plan->find(r.id); a && measured.count(a->reference_id)) {
        const auto& ref = measured.at(a->reference_id);
        links.points().push_back(point(r.x, r.y, 0.3));
        links.points().push_back(point(ref.x_m, ref.y_m, 0.3));
      }
  }
  // RViz refuses a line list without points; with none to draw it is deleted instead.
  if (links.points().empty()) links.action(2);
  out.markers().push_back(std::move(links));
  return out;
}

}  // namespace echelon::ros2
