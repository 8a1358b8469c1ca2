#include "echelon/common/convert.hpp"

namespace echelon::convert {

msg::RobotState to_msg(std::uint32_t id, std::uint64_t tick, double t, const sim::RobotModel& model,
                       const sim::RobotState& s, const sim::CommandCounters& counters) {
  // The speeds are computed here exactly as formation::measure() computes them in process.
  const control::RobotMeasurement m = formation::measure(model, s);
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
  return p;
}

}  // namespace echelon::convert
