#include "echelon/common/inbound.hpp"

#include <algorithm>
#include <cmath>

#include "echelon/common/convert.hpp"
#include "echelon/common/log.hpp"
#include "echelon/experiment/run.hpp"

namespace echelon::inbound {

namespace {

// Positions beyond this are no place a robot of this run can be (the cores square them).
constexpr double kMaxCoordinateM = 1e6;
constexpr double kMaxSpeedMps = 1e3;  // speeds and yaw rates (rad/s)

std::optional<std::string> pose_problem(const char* what, double x, double y, double phi,
                                        double speed, double yaw_rate) {
  for (double v : {x, y, phi, speed, yaw_rate})
    if (!std::isfinite(v)) return std::string(what) + ": a value is not a finite number";
  if (std::abs(x) > kMaxCoordinateM || std::abs(y) > kMaxCoordinateM ||
      std::abs(phi) > kMaxCoordinateM)
    return std::string(what) + ": position or heading out of range";
  if (std::abs(speed) > kMaxSpeedMps || std::abs(yaw_rate) > kMaxSpeedMps)
    return std::string(what) + ": speed or yaw rate out of range";
  return std::nullopt;
}
std::optional<std::string> pose_problem(const char* what, const msg::Pose2D& p) {
  return pose_problem(what, p.x(), p.y(), p.phi(), p.speed(), p.yaw_rate());
}

std::string robot_name(std::uint32_t id) { return "robot " + std::to_string(id); }

}  // namespace

Bounds Bounds::of(const Scenario& sc) {
  Bounds b;
  for (const auto& r : sc.run.robots) {
    b.robots.push_back(r.id);
    b.max_torque_nm[r.id] = r.model.params().max_torque_nm;
  }
  b.final_tick = sc.run.final_tick();
  return b;
}

bool Bounds::has(std::uint32_t id) const { return max_torque_nm.count(id) > 0; }

std::optional<std::string> check(const msg::WheelTorque& m, const Bounds& b) {
  if (!b.has(m.robot_id())) return "no " + robot_name(m.robot_id()) + " in this run";
  if (m.tick() > b.final_tick)
    return "tick " + std::to_string(m.tick()) + " is after the run's end";
  if (m.status() == experiment::kNoCommandStatus) return std::nullopt;
  // The relative slack: a command at the limit, rounded, is the limit.
  const double max = b.max_torque_nm.at(m.robot_id());
  const double limit = max * (1.0 + 1e-9);
  if (!std::isfinite(m.tau_l()) || !std::isfinite(m.tau_r()) || std::abs(m.tau_l()) > limit ||
      std::abs(m.tau_r()) > limit)
    return "torque not finite or beyond the " + std::to_string(max) + " N m limit";
  // The change is between two pairs within the limit: at most the box's diagonal.
  if (m.safety() > 2) return "safety " + std::to_string(m.safety()) + " is not 0, 1 or 2";
  if (!std::isfinite(m.safety_change()) || m.safety_change() < 0.0 ||
      m.safety_change() > 2.0 * std::sqrt(2.0) * limit)
    return "safety change not finite or beyond what the limit allows";
  return std::nullopt;
}

std::optional<std::string> check(const msg::RobotPose& m, const Bounds& b) {
  if (!b.has(m.robot_id())) return "no " + robot_name(m.robot_id()) + " in this run";
  if (m.tick() > b.final_tick || m.input_tick() > b.final_tick)
    return "tick " + std::to_string(m.tick()) + " is after the run's end";
  if (!std::isfinite(m.t())) return "time is not a finite number";
  if (auto p = pose_problem("state", m.state())) return p;
  if (m.has_station())
    if (auto p = pose_problem("station", m.station())) return p;
  if (auto p = pose_problem("switch state", m.switch_state())) return p;
  if (auto p = pose_problem("input state", m.input_state())) return p;
  if (m.has_command()) {
    const double limit = b.max_torque_nm.at(m.robot_id()) * (1.0 + 1e-9);
    if (!std::isfinite(m.command_l()) || !std::isfinite(m.command_r()) ||
        std::abs(m.command_l()) > limit || std::abs(m.command_r()) > limit)
      return "command not finite or beyond the motor limit";
  }
  return std::nullopt;
}

std::optional<std::string> check(const msg::FormationPlan& m, const Bounds& b) {
  return formation::check_plan(convert::from_msg(m), b.robots);
}

std::optional<std::string> check(const msg::WorldState& m, const Bounds& b) {
  if (m.tick() > b.final_tick)
    return "tick " + std::to_string(m.tick()) + " is after the run's end";
  if (!std::isfinite(m.t()) || m.t() < 0.0) return "time is not a finite number >= 0";
  for (const auto& r : m.robots()) {
    if (!b.has(r.robot_id())) return "no " + robot_name(r.robot_id()) + " in this run";
    // A state that is not finite reaches the agent, which brakes on it (the simulator's word
    // about a robot's own sensing); only ranges the cores cannot take are refused.
    for (double v : {r.x(), r.y(), r.phi()})
      if (std::isfinite(v) && std::abs(v) > kMaxCoordinateM)
        return robot_name(r.robot_id()) + ": position out of range";
  }
  return std::nullopt;
}

std::optional<std::string> check(const msg::LinkStatus& m, const Bounds& b) {
  if (!b.has(m.from_id()) || !b.has(m.to_id()))
    return "link " + std::to_string(m.from_id()) + " -> " + std::to_string(m.to_id()) +
           " is not of this run";
  return std::nullopt;
}

double latency_ms(std::int64_t now_ns, std::int64_t sent_ns) {
  // Both are wall clock stamps near each other; a forged one far away would overflow the
  // difference: the distance is checked in doubles first (found by UBSan).
  constexpr double kDayNs = 86'400e9;
  if (!(std::abs(static_cast<double>(now_ns) - static_cast<double>(sent_ns)) <= kDayNs))
    return std::nan("");
  return static_cast<double>(now_ns - sent_ns) * 1e-6;
}

void Refusals::add(const std::string& topic, const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::uint64_t n = ++count_[topic];
  if (n == 1 || n % 1000 == 0)
    log::warn("{}: refused a sample on {} ({} so far): {}", who_, topic, n, why);
}

std::uint64_t Refusals::total() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::uint64_t n = 0;
  for (const auto& [topic, c] : count_) n += c;
  return n;
}

void Refusals::log_totals() const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [topic, c] : count_)
    log::warn("{}: {} sample(s) on {} refused over the run", who_, c, topic);
}

}  // namespace echelon::inbound
