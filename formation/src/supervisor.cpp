#include "echelon/formation/supervisor.hpp"

#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>

namespace echelon::formation {

namespace {
std::string with_unit(double v, const char* unit) {
  char b[48];
  std::snprintf(b, sizeof b, "%.2f %s", v, unit);
  return b;
}
std::string seconds(double s) { return with_unit(s, "s"); }
std::string metres(double m) { return with_unit(m, "m"); }
}  // namespace

Supervisor::Supervisor(SupervisorParams params, std::map<std::string, Shape> shapes,
                       std::vector<std::uint32_t> ranks,
                       std::shared_ptr<const control::ReferencePath> path)
    : params_(params),
      shapes_(std::move(shapes)),
      ranks_(std::move(ranks)),
      path_(std::move(path)) {}

double Supervisor::delay_for(double t, std::pair<double, double> at) const {
  if (!path_) return 0.0;
  // The path as the fleet has driven it: back two minutes, a little ahead; 20 ms steps
  // (about a centimetre at cruise speed).
  constexpr double kStep = 0.02, kBack = 120.0, kAhead = 5.0;
  double best_tau = t, best = std::numeric_limits<double>::infinity();
  for (double tau = std::max(0.0, t - kBack); tau <= t + kAhead; tau += kStep) {
    const control::PathSample s = path_->sample(tau);
    const double d = std::hypot(s.x_m - at.first, s.y_m - at.second);
    if (d < best) best = d, best_tau = tau;
  }
  return t - best_tau;
}

double Supervisor::offset_for(
    double t, const Plan& plan,
    const std::map<std::uint32_t, std::pair<double, double>>& position) const {
  if (!path_) return plan.path_offset_m;
  const auto clearance = [&](double offset) {
    Plan p = plan;
    p.path_offset_m = offset;
    double worst = std::numeric_limits<double>::infinity();
    for (double tau = t; tau <= t + params_.lookahead_s; tau += 0.1) {
      const control::PathSample s = leader_reference(*path_, &p, tau);
      for (const auto& [id, at] : position)
        if (lost(id)) worst = std::min(worst, std::hypot(s.x_m - at.first, s.y_m - at.second));
    }
    return worst;
  };
  const double now = clearance(plan.path_offset_m);
  if (now >= params_.keep_clear_m) return plan.path_offset_m;
  double best = plan.path_offset_m, best_clear = now;
  for (double side : {1.0, -1.0}) {
    const double offset = plan.path_offset_m + side * params_.keep_clear_m;
    if (const double c = clearance(offset); c > best_clear) best = offset, best_clear = c;
  }
  return best;
}

std::optional<Plan> Supervisor::observe(
    double t, const std::map<std::uint32_t, double>& silent_s,
    const std::map<std::uint32_t, std::pair<double, double>>& position,
    const std::vector<Plan>& plans) {
  if (!params_.enabled) return std::nullopt;
  for (const auto& [id, silent] : silent_s) {
    if (silent >= params_.loss_after_s - 1e-9 && lost_.insert(id).second)
      events_.push_back({Event::Kind::kLost, id, t, "no command for " + seconds(silent)});
    else if (silent == 0.0 && lost_.erase(id)) {
      returned_.insert(id);
      events_.push_back({Event::Kind::kBack, id, t, "commands again"});
    }
  }
  // Nothing lost, nobody back: the plan in force stands (every tick, in the control loop).
  if (lost_.empty() && returned_.empty()) return std::nullopt;
  const Plan* current = plan_at(plans, t);
  if (!current) return std::nullopt;
  // Only a plan with a lost robot in it, or without one that came back, is changed: a plan
  // that leaves a robot out on purpose stays as it is.
  std::set<std::uint32_t> members = {current->leader_id};
  for (const Assignment& a : current->assignments) members.insert(a.follower_id);
  bool stale = false;
  for (std::uint32_t id : members) stale = stale || lost(id);
  for (std::uint32_t id : returned_) {
    if (members.count(id)) continue;
    if (!lost(id)) stale = true, members.insert(id);
  }
  for (auto it = returned_.begin(); it != returned_.end();)
    it = members.count(*it) ? returned_.erase(it) : std::next(it);
  if (!stale) return std::nullopt;
  // The leader unless lost, else the first live member by rank.
  std::uint32_t leader = current->leader_id;
  for (std::uint32_t id : ranks_)
    if (lost(leader) && members.count(id) && !lost(id)) leader = id;
  if (lost(leader)) return std::nullopt;  // nobody left to lead
  // The shape keeps its slots: resolved with every member in rank order, lost ones included
  // (also those an earlier re-plan left out), then the lost ones' slots left empty: no
  // follower crosses the formation to fill a gap. A follower whose reference is lost keeps
  // station on that robot's reference, the two offsets composed (exact on a straight line).
  std::vector<std::uint32_t> followers;
  for (std::uint32_t id : ranks_)
    if ((members.count(id) || lost(id)) && id != leader) followers.push_back(id);
  const auto shape = shapes_.find(current->shape);
  if (shape == shapes_.end()) {
    events_.push_back(
        {Event::Kind::kCannotReplan, leader, t, "unknown shape '" + current->shape + "'"});
    return std::nullopt;
  }
  Resolved r = resolve(shape->second, leader, followers, next_epoch_, t);
  if (!r.plan) {
    events_.push_back({Event::Kind::kCannotReplan, leader, t, r.error});
    return std::nullopt;
  }
  std::map<std::uint32_t, Assignment> slot_of;
  for (const Assignment& a : r.plan->assignments) slot_of[a.follower_id] = a;
  std::vector<Assignment> kept;
  for (Assignment a : r.plan->assignments) {
    if (lost(a.follower_id)) continue;
    if (lost(a.reference_id) && slot_of.count(a.reference_id)) {
      double x = a.offset.distance_m * std::cos(a.offset.angle_rad);
      double y = a.offset.distance_m * std::sin(a.offset.angle_rad);
      while (lost(a.reference_id) && slot_of.count(a.reference_id)) {
        const Assignment& via = slot_of.at(a.reference_id);
        x += via.offset.distance_m * std::cos(via.offset.angle_rad);
        y += via.offset.distance_m * std::sin(via.offset.angle_rad);
        a.reference_id = via.reference_id;
      }
      a.offset = {std::hypot(x, y), std::atan2(y, x)};
    }
    kept.push_back(a);
  }
  r.plan->assignments = std::move(kept);
  ++next_epoch_;
  r.plan->path_delay_s = current->path_delay_s;
  r.plan->path_offset_m = current->path_offset_m;
  if (leader != current->leader_id) {
    const auto at = position.find(leader);
    if (at != position.end()) r.plan->path_delay_s = delay_for(t, at->second);
  }
  r.plan->path_offset_m = offset_for(t, *r.plan, position);
  if (leader != current->leader_id)
    events_.push_back({Event::Kind::kPromoted, leader, t,
                       "leads in place of robot " + std::to_string(current->leader_id) +
                           " on the path " + seconds(r.plan->path_delay_s) + " late, " +
                           metres(r.plan->path_offset_m) + " to its left"});
  std::string who;
  for (const Assignment& a : r.plan->assignments)
    who += (who.empty() ? "" : ", ") + std::to_string(a.follower_id);
  events_.push_back({Event::Kind::kReplanned, leader, t,
                     "'" + current->shape + "' led by robot " + std::to_string(leader) +
                         ", followers " + (who.empty() ? "none" : who) + " (epoch " +
                         std::to_string(r.plan->epoch) + ")"});
  return r.plan;
}

}  // namespace echelon::formation
