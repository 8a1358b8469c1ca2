#include "echelon/formation/plan.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace echelon::formation {

const Assignment* Plan::find(std::uint32_t follower_id) const {
  for (const Assignment& a : assignments)
    if (a.follower_id == follower_id) return &a;
  return nullptr;
}

Resolved resolve(const Shape& shape, std::uint32_t leader_id,
                 const std::vector<std::uint32_t>& follower_ids, std::uint32_t epoch,
                 double switch_time_s) {
  Resolved out;
  if (follower_ids.size() > shape.slots.size()) {
    out.error = "formation '" + shape.name + "' has " + std::to_string(shape.slots.size()) +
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
    const Slot& slot = shape.slots[i];
    const std::uint32_t reference =
        slot.reference == Slot::Reference::kPrevious && i > 0 ? follower_ids[i - 1] : leader_id;
    plan.assignments.push_back({follower_ids[i], reference, {slot.distance_m, slot.angle_rad}});
  }
  out.plan = std::move(plan);
  return out;
}

control::PathSample leader_reference(const control::ReferencePath& path, const Plan* plan, double t) {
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
