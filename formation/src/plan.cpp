#include "echelon/formation/plan.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace echelon::formation {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

const Assignment* Plan::find(std::uint32_t follower_id) const {
  for (const Assignment& a : assignments)
    if (a.follower_id == follower_id) return &a;
  return nullptr;
}

std::vector<Slot> Shape::slots_for(std::size_t followers) const {
  if (!pattern) return {slots.begin(), slots.begin() + std::min(followers, slots.size())};
  const Pattern& p = *pattern;
  std::vector<Slot> out;
  out.reserve(followers);
  // A slot at (ahead, left) of the leader, in its frame.
  const auto at = [&](double ahead, double left) {
    out.push_back({Slot::Reference::kLeader, std::hypot(ahead, left), std::atan2(left, ahead)});
  };
  for (std::size_t i = 0; i < followers; ++i) {
    const double k = static_cast<double>(i / 2 + 1);  // the rank on its side
    const double side = i % 2 == 0 ? 1.0 : -1.0;      // left first
    switch (p.kind) {
      case Pattern::Kind::kGrid: {
        const std::size_t row = i / p.columns, in_row = i % p.columns;
        const std::size_t width = std::min<std::size_t>(p.columns, followers - row * p.columns);
        at(-p.spacing_m * static_cast<double>(row + 1),
           p.spacing_m * (0.5 * static_cast<double>(width - 1) - static_cast<double>(in_row)));
        break;
      }
      case Pattern::Kind::kVee:
        out.push_back({Slot::Reference::kLeader, k * p.spacing_m, side * p.angle_rad});
        break;
      case Pattern::Kind::kColumn:
        out.push_back({Slot::Reference::kLeader, p.spacing_m * static_cast<double>(i + 1), kPi});
        break;
      case Pattern::Kind::kChain:
        out.push_back({Slot::Reference::kPrevious, p.spacing_m, kPi});
        break;
      case Pattern::Kind::kLine:
        out.push_back({Slot::Reference::kLeader, k * p.spacing_m, side * 0.5 * kPi});
        break;
    }
  }
  return out;
}

std::string Shape::size_text() const {
  return pattern ? std::string("any size") : std::to_string(slots.size()) + " slots";
}

Resolved resolve(const Shape& shape, std::uint32_t leader_id,
                 const std::vector<std::uint32_t>& follower_ids, std::uint32_t epoch,
                 double switch_time_s) {
  Resolved out;
  const std::vector<Slot> slots = shape.slots_for(follower_ids.size());
  if (follower_ids.size() > slots.size()) {
    out.error = "formation '" + shape.name + "' has " + std::to_string(slots.size()) +
                " slots for " + std::to_string(follower_ids.size()) + " followers";
    return out;
  }
  std::set<std::uint32_t> seen = {leader_id};
  for (std::uint32_t id : follower_ids)
    if (!seen.insert(id).second) {
      out.error = "robot " + std::to_string(id) + " appears twice in the formation";
      return out;
    }
  Plan plan{shape.name, epoch, switch_time_s, leader_id, {}};
  for (std::size_t i = 0; i < follower_ids.size(); ++i) {
    const Slot& slot = slots[i];
    const std::uint32_t reference =
        slot.reference == Slot::Reference::kPrevious && i > 0 ? follower_ids[i - 1] : leader_id;
    plan.assignments.push_back({follower_ids[i], reference, {slot.distance_m, slot.angle_rad}});
  }
  out.plan = std::move(plan);
  return out;
}

std::optional<std::string> check_plan(const Plan& plan,
                                      const std::vector<std::uint32_t>& robot_ids) {
  const std::set<std::uint32_t> robots(robot_ids.begin(), robot_ids.end());
  auto known = [&](std::uint32_t id) { return robots.count(id) > 0; };
  if (!std::isfinite(plan.switch_time_s) || plan.switch_time_s < 0.0)
    return "switch time " + std::to_string(plan.switch_time_s) + " s is not a time of the run";
  // A promoted leader's delay may be negative (the path point nearest to it lies ahead).
  if (!std::isfinite(plan.path_delay_s) || std::abs(plan.path_delay_s) > kMaxDelayS)
    return "path delay " + std::to_string(plan.path_delay_s) + " s is not a finite delay";
  if (!std::isfinite(plan.path_offset_m) || std::abs(plan.path_offset_m) > kMaxOffsetM)
    return "path offset " + std::to_string(plan.path_offset_m) + " m is not a finite offset";
  if (!known(plan.leader_id))
    return "leader " + std::to_string(plan.leader_id) + " is not a robot of this run";
  std::map<std::uint32_t, std::uint32_t> reference_of;
  for (const Assignment& a : plan.assignments) {
    const std::string who = "follower " + std::to_string(a.follower_id);
    if (!known(a.follower_id)) return who + " is not a robot of this run";
    if (!known(a.reference_id))
      return who + ": reference " + std::to_string(a.reference_id) + " is not a robot of this run";
    if (a.follower_id == plan.leader_id) return who + " is the leader";
    if (a.follower_id == a.reference_id) return who + " follows itself";
    if (!std::isfinite(a.offset.distance_m) || std::abs(a.offset.distance_m) > kMaxOffsetM ||
        !std::isfinite(a.offset.angle_rad) || std::abs(a.offset.angle_rad) > 8.0)
      return who + ": offset (" + std::to_string(a.offset.distance_m) + " m, " +
             std::to_string(a.offset.angle_rad) + " rad) is not a finite offset";
    if (!reference_of.emplace(a.follower_id, a.reference_id).second)
      return who + " is listed twice";
  }
  // Every chain must end at the leader (a reference that is no follower of the plan and not the
  // leader has no station to keep: the agent would wait for it forever).
  for (const auto& [follower, first] : reference_of) {
    std::uint32_t at = first;
    for (std::size_t hops = 0; at != plan.leader_id; ++hops) {
      const auto next = reference_of.find(at);
      if (next == reference_of.end())
        return "follower " + std::to_string(follower) + ": robot " + std::to_string(at) +
               " is neither the leader nor a follower of the plan";
      if (hops > reference_of.size())
        return "follower " + std::to_string(follower) + ": its references go round in a loop";
      at = next->second;
    }
  }
  return std::nullopt;
}

control::PathSample leader_reference(const control::ReferencePath& path, const Plan* plan,
                                     double t) {
  if (!plan) return path.sample(t);
  control::PathSample s = path.sample(t - plan->path_delay_s);
  const double off = plan->path_offset_m;
  if (off == 0.0) return s;
  s.x_m -= std::sin(s.heading_rad) * off;
  s.y_m += std::cos(s.heading_rad) * off;
  const double curvature = s.speed_mps != 0.0 ? s.yaw_rate_radps / s.speed_mps : 0.0;
  const double scale = 1.0 - curvature * off;
  s.speed_mps *= scale;
  s.accel_mps2 *= scale;
  s.arc_length_m *= scale;
  return s;
}

const Plan* plan_at(const std::vector<Plan>& plans, double t) {
  const Plan* best = nullptr;
  for (const Plan& p : plans) {
    if (p.switch_time_s > t) continue;
    if (!best || p.switch_time_s > best->switch_time_s ||
        (p.switch_time_s == best->switch_time_s && p.epoch > best->epoch))
      best = &p;
  }
  return best;
}

const Plan* plan_with_epoch(const std::vector<Plan>& plans, std::uint32_t epoch) {
  for (const Plan& p : plans)
    if (p.epoch == epoch) return &p;
  return nullptr;
}

}  // namespace echelon::formation
