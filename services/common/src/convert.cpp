#include "echelon/common/convert.hpp"

namespace echelon::convert {

msg::RobotState to_msg(std::uint32_t id, std::uint64_t tick, double t, const sim::RobotModel& model,
                       const sim::RobotState& s, const sim::CommandCounters& counters) {
  // The speeds are computed here exactly as experiment::measure() computes them in process.
  const control::RobotMeasurement m = experiment::measure(model, s);
  msg::RobotState out;
  out.robot_id(id);
  out.tick(tick);
  out.t(t);
  out.x(m.x_m);
  out.y(m.y_m);
  out.phi(m.heading_rad);
  out.speed(m.speed_mps);
  out.yaw_rate(m.yaw_rate_radps);
  out.wl(s.wl_radps);
  out.wr(s.wr_radps);
  out.refused(static_cast<std::uint32_t>(counters.refused));
  out.saturated(static_cast<std::uint32_t>(counters.saturated));
  return out;
}

control::RobotMeasurement to_measurement(const msg::RobotState& m) {
  return {m.x(), m.y(), m.phi(), m.speed(), m.yaw_rate()};
}

msg::FormationPlan to_msg(const formation::Plan& plan) {
  msg::FormationPlan out;
  out.epoch(plan.epoch);
  out.shape(plan.shape);
  out.switch_time(plan.switch_time_s);
  out.leader_id(plan.leader_id);
  out.path_delay(plan.path_delay_s);
  out.path_offset(plan.path_offset_m);
  for (const auto& a : plan.assignments) {
    msg::Assignment m;
    m.follower_id(a.follower_id);
    m.reference_id(a.reference_id);
    m.distance(a.offset.distance_m);
    m.angle(a.offset.angle_rad);
    out.assignments().push_back(m);
  }
  return out;
}

formation::Plan from_msg(const msg::FormationPlan& m) {
  formation::Plan p{m.shape().to_string(), m.epoch(), m.switch_time(), m.leader_id(), {}};
  for (const auto& a : m.assignments())
    p.assignments.push_back({a.follower_id(), a.reference_id(), {a.distance(), a.angle()}});
  p.path_delay_s = m.path_delay();
  p.path_offset_m = m.path_offset();
  return p;
}

namespace {
msg::Pose2D to_pose(const control::RobotMeasurement& m) {
  msg::Pose2D p;
  p.x(m.x_m);
  p.y(m.y_m);
  p.phi(m.heading_rad);
  p.speed(m.speed_mps);
  p.yaw_rate(m.yaw_rate_radps);
  return p;
}
control::RobotMeasurement from_pose(const msg::Pose2D& p) {
  return {p.x(), p.y(), p.phi(), p.speed(), p.yaw_rate()};
}
}  // namespace

msg::PoseArrival to_msg(const formation::Arrival& a) {
  msg::PoseArrival m;
  m.from_id(a.from);
  m.to_id(a.to);
  m.tick(a.tick);
  m.delay_us(a.delay_us);
  return m;
}

msg::RobotPose to_msg(const formation::PoseSample& pose, double t, std::int64_t sent_ns) {
  msg::RobotPose m;
  m.robot_id(pose.robot);
  m.tick(pose.tick);
  m.t(t);
  m.sent_ns(sent_ns);
  m.state(to_pose(pose.state));
  m.has_station(pose.has_station);
  m.station(to_pose(pose.station));
  m.plan_epoch(pose.epoch);
  m.switch_state(to_pose(pose.switch_state));
  m.input_tick(pose.input_tick);
  m.input_state(to_pose(pose.input_state));
  m.has_command(pose.command.has_value());
  if (pose.command) {
    m.command_l(pose.command->left_nm);
    m.command_r(pose.command->right_nm);
  }
  return m;
}

formation::PoseSample from_msg(const msg::RobotPose& m) {
  formation::PoseSample s;
  s.robot = m.robot_id();
  s.tick = m.tick();
  s.state = from_pose(m.state());
  s.has_station = m.has_station();
  s.station = from_pose(m.station());
  s.epoch = m.plan_epoch();
  s.switch_state = from_pose(m.switch_state());
  s.input_tick = m.input_tick();
  s.input_state = from_pose(m.input_state());
  if (m.has_command()) s.command = control::WheelTorqueCommand{m.command_l(), m.command_r()};
  return s;
}

results::LinkReport from_msg(const msg::LinkStatus& m) {
  results::LinkReport r;
  r.from = m.from_id();
  r.to = m.to_id();
  r.model = m.model().to_string();
  r.configured_delay_ms = m.configured_delay_ms();
  r.configured_jitter_ms = m.configured_jitter_ms();
  r.configured_loss = m.configured_loss();
  r.received = m.received();
  r.expected = m.expected();
  r.loss = m.loss();
  r.median_latency_ms = m.median_latency_ms();
  r.p99_latency_ms = m.p99_latency_ms();
  r.read_loss = m.read_loss();
  return r;
}

}  // namespace echelon::convert
