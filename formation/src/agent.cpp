#include "echelon/formation/agent.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

namespace echelon::formation {

const char* to_string(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kFuzzy:
      return "fuzzy";
    case ControllerKind::kKinematicFuzzy:
      return "kinematic-fuzzy";
    case ControllerKind::kDesai:
      return "desai";
  }
  return "?";
}

ControllerKind parse_controller_kind(const std::string& name) {
  if (name == "fuzzy") return ControllerKind::kFuzzy;
  if (name == "kinematic-fuzzy") return ControllerKind::kKinematicFuzzy;
  if (name == "desai") return ControllerKind::kDesai;
  throw std::invalid_argument("unknown controller '" + name +
                              "' (fuzzy, kinematic-fuzzy or desai)");
}

RobotAgent::RobotAgent(AgentSpec spec) : spec_(std::move(spec)) {
  if (spec_.reference_filter) filter_.emplace(*spec_.reference_filter);
  if (spec_.path) tracker_ = std::make_unique<control::PathTracker>(spec_.tracker);
  switch (spec_.controller) {
    case ControllerKind::kFuzzy:
      if (!spec_.follower_rules) throw std::invalid_argument("fuzzy follower without rules");
      law_ = control::make_fuzzy_law(spec_.follower, *spec_.follower_rules);
      break;
    case ControllerKind::kKinematicFuzzy:
      if (!spec_.kinematic_rules) throw std::invalid_argument("kinematic follower without rules");
      law_ = control::make_kinematic_law(spec_.kinematic, *spec_.kinematic_rules, spec_.loop);
      break;
    case ControllerKind::kDesai:
      law_ = control::make_desai_law(spec_.desai, spec_.loop);
      break;
  }
  if (!law_) throw std::invalid_argument("unknown controller kind");
}

control::RobotMeasurement RobotAgent::station_reference(const PoseSample& reference,
                                                        const Plan& plan) const {
  const control::RobotMeasurement& actual = reference.state;
  const Assignment* up = plan.find(reference.robot);
  // The leader, a robot outside the formation, or one that has no reference yet.
  if (!up || !reference.has_station) return actual;
  // The predecessor's slot, from what the predecessor keeps station on (it has applied this
  // rule up its own chain already).
  const control::RobotMeasurement& upstream = reference.station;
  const auto slot = control::virtual_follower(upstream, up->offset,
                                              spec_.follower.planner.heading_blend_speed_mps);
  const double w = std::clamp(
      (std::hypot(slot.x_m - actual.x_m, slot.y_m - actual.y_m) - spec_.chain.trust_error_m) /
          (spec_.chain.ignore_error_m - spec_.chain.trust_error_m),
      0.0, 1.0);
  if (w == 0.0) return actual;
  control::RobotMeasurement out = actual;
  out.x_m += w * (slot.x_m - actual.x_m);
  out.y_m += w * (slot.y_m - actual.y_m);
  out.heading_rad += w * control::wrap_angle(slot.heading_rad - actual.heading_rad);
  out.speed_mps += w * (slot.speed_mps - actual.speed_mps);
  out.yaw_rate_radps += w * (upstream.yaw_rate_radps - actual.yaw_rate_radps);
  return out;
}

std::vector<std::uint32_t> RobotAgent::listens_to(const Plan* plan) const {
  std::vector<std::uint32_t> ids;
  if (!plan) return ids;
  if (spec_.transition) {
    if (plan->leader_id != spec_.id) ids.push_back(plan->leader_id);
    for (const auto& a : plan->assignments)
      if (a.follower_id != spec_.id) ids.push_back(a.follower_id);
  } else if (const Assignment* a = plan->find(spec_.id); a && plan->leader_id != spec_.id) {
    ids.push_back(a->reference_id);
  }
  // The safety filter reads every robot's pose: a lockstep agent must have the same ones as in
  // process, so it waits for them all.
  if (spec_.safety)
    for (std::uint32_t id : spec_.fleet)
      if (id != spec_.id && std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  return ids;
}

control::RobotMeasurement RobotAgent::own_at(std::uint64_t tick,
                                             const control::RobotMeasurement& now) const {
  for (const auto& [k, m] : own_history_)
    if (k >= tick) return m;
  return now;
}

void RobotAgent::update_transition(std::uint64_t tick, double t, double dt,
                                   const control::RobotMeasurement& own, const PeerView& peers,
                                   const Plan& plan, Decision& d) {
  // Its own states for a few seconds: a replan asks for every robot's state at a past tick.
  own_history_.emplace_back(tick, own);
  while (own_history_.size() > 500) own_history_.pop_front();
  const auto offer = [&](std::uint64_t input_tick) {
    input_tick_ = input_tick;
    input_state_ = own_at(input_tick, own);
    waiting_since_s_ = t;
  };
  const bool follower = plan.find(spec_.id) != nullptr;
  if (plan.epoch != last_epoch_) {
    // Planned only at a switch this agent sees happen (not a plan already in force when it
    // started late, or whose first tick it missed: the others planned without waiting for it).
    // It offers its state all the same, so that nobody waits for it.
    const bool switch_seen = t - plan.switch_time_s < dt;
    last_epoch_ = plan.epoch;
    transition_.reset();
    own_stray_.reset();
    switch_tick_ = static_cast<std::uint64_t>(std::llround(plan.switch_time_s / dt));
    offer(switch_tick_);
    switch_state_ = input_state_;
    switch_since_s_ = t;
    planning_ = law_->follows_paths() && follower && switch_seen;
    first_pending_ = planning_;
    replan_pending_ = false;
    if (law_->follows_paths() && follower && !switch_seen)
      d.switched = Decision::Switch::kMissedSwitchTick;
  }
  const auto offered = [&](std::uint32_t id) -> const PoseSample* {
    const PoseSample* s = peers.latest(id);
    return s && s->epoch == plan.epoch ? s : nullptr;
  };
  std::vector<std::uint32_t> robots = {plan.leader_id};
  for (const auto& a : plan.assignments) robots.push_back(a.follower_id);
  // Somebody asks for a later input (a replan): offer ours for that tick too. Every robot
  // does, the leader and those that do not plan included, so that nobody waits for them.
  for (std::uint32_t id : robots)
    if (const PoseSample* s = id == spec_.id ? nullptr : offered(id);
        s && s->input_tick > input_tick_) {
      offer(s->input_tick);
      replan_pending_ = planning_;
      own_stray_ = Transition::Stray{id, -1.0};  // heard of it from robot id
    }
  // Every robot's offer of `which` (the switch's state, or the current input's) for `at`.
  const auto gather = [&](bool switch_input, std::uint64_t at) {
    std::map<std::uint32_t, control::RobotMeasurement> input;
    for (std::uint32_t id : robots) {
      if (id == spec_.id)
        input[id] = switch_input ? switch_state_ : input_state_;
      else if (const PoseSample* s = offered(id); s && (switch_input || s->input_tick == at))
        input[id] = switch_input ? s->switch_state : s->input_state;
    }
    return input;
  };
  const auto plan_from = [&](const std::map<std::uint32_t, control::RobotMeasurement>& input,
                             std::uint64_t at) {
    const StateLookup lookup = [&](std::uint32_t id) -> const control::RobotMeasurement* {
      const auto it = input.find(id);
      return it == input.end() ? nullptr : &it->second;
    };
    return plan_transition(plan, static_cast<double>(at) * dt, lookup, *spec_.transition,
                           spec_.follower.planner.heading_blend_speed_mps, spec_.leader_path);
  };
  const auto report = [&](Decision::Switch kind, std::uint64_t at) {
    const TransitionPath* path = transition_ ? transition_->find(spec_.id) : nullptr;
    d.switched = kind;
    d.on_slot_s = path && path->kind() == TransitionPath::Kind::kPlanned ? path->end_s() : t;
    d.input_tick = at;
    d.plan_end_s = transition_ ? transition_->end_s : 0.0;
    d.plan_clearance_m = transition_ ? transition_->clearance_m : 0.0;
  };
  if (first_pending_) {
    // The switch itself, from every robot's state at the switch tick (which every pose of the
    // epoch carries, whatever replan has been asked for since).
    const auto input = gather(true, switch_tick_);
    const bool complete = input.size() == robots.size();
    if (!complete && t - switch_since_s_ <= spec_.transition->input_timeout_s) return;
    first_pending_ = false;
    last_replan_s_ = t;
    if (complete) transition_ = plan_from(input, switch_tick_);
    report(!complete                                    ? Decision::Switch::kNoInput
           : transition_ && transition_->find(spec_.id) ? Decision::Switch::kPlanned
                                                        : Decision::Switch::kUnplanned,
           switch_tick_);
    // Without a plan there is nothing to replan; a replan asked for meanwhile is next.
    if (!transition_) replan_pending_ = false;
    return;
  }
  if (replan_pending_) {
    if (!transition_) {
      replan_pending_ = false;
      return;
    }
    const auto input = gather(false, input_tick_);
    const bool complete = input.size() == robots.size();
    if (!complete && t - waiting_since_s_ <= spec_.transition->input_timeout_s) return;
    replan_pending_ = false;
    last_replan_s_ = t;
    if (auto again = complete ? plan_from(input, input_tick_) : std::nullopt) {
      transition_ = std::move(again);  // else the old plan stays, in every agent alike
      report(Decision::Switch::kReplanned, input_tick_);
      if (own_stray_) d.strayed_id = own_stray_->id, d.strayed_m = own_stray_->error_m;
    }
    own_stray_.reset();
    return;
  }
  // A follower that has strayed from its own path asks everyone for their state now (the
  // others learn of it from the input tick it offers).
  // Only itself: its own state is exact, the others' are what the network let through.
  if (!transition_ || t - last_replan_s_ < spec_.transition->replan_interval_s) return;
  const StateLookup itself = [&](std::uint32_t id) { return id == spec_.id ? &own : nullptr; };
  const auto stray = transition_->strayed(t, itself, spec_.transition->replan_error_m);
  if (!stray) return;
  offer(tick);
  replan_pending_ = true;
  own_stray_ = stray;
  last_replan_s_ = t;
}

void RobotAgent::apply_safety(std::uint64_t tick, double t, double dt,
                              const control::RobotMeasurement& own, const PeerView& peers,
                              Decision& d) {
  if (!safety_) safety_.emplace(*spec_.safety, spec_.loop, spec_.footprint, dt);
  safety_peers_.clear();
  for (std::uint32_t id : spec_.fleet) {
    if (id == spec_.id) continue;
    if (const PoseSample* s = peers.latest(id))
      safety_peers_.push_back(
          {id, s->state, static_cast<double>(tick - std::min(tick, s->tick)) * dt, s->command});
  }
  const SafetyParams& p = safety_->params();
  // Giving way: straight back, whatever the controller asked (see SafetyParams).
  if (t < yielding_until_)
    d.torque = control::velocity_loop(spec_.loop, own, {-p.yield_speed_mps, 0.0, 0.0, 0.0});
  const SafetyResult r = safety_->filter(own, d.torque, safety_peers_);
  const bool held = r.filtered && std::abs(own.speed_mps) < 0.1;
  held_s_ = held ? held_s_ + dt : 0.0;
  if (p.yield_after_s > 0.0 && held_s_ >= p.yield_after_s && r.nearest_peer < spec_.id &&
      t >= yielding_until_) {
    yielding_until_ = t + p.yield_for_s;
    held_s_ = 0.0;
  }
  if (!r.filtered && !r.fallback) return;
  d.torque = r.torque;
  d.safety = r.fallback ? Safety::kBraking : Safety::kFiltered;
  d.safety_change_nm = r.change_nm;
}

Decision RobotAgent::decide(std::uint64_t tick, double t, double dt,
                            const control::RobotMeasurement& own, const PeerView& peers,
                            const Plan* plan) {
  Decision d;
  d.pose.robot = spec_.id;
  d.pose.tick = tick;
  d.pose.state = own;
  const auto finish = [&]() -> Decision& {
    // The last net: no command that is not a number leaves the agent, whatever a controller
    // made of its inputs (the simulator would refuse it; the robot's drivers would brake).
    if (!std::isfinite(d.torque.left_nm) || !std::isfinite(d.torque.right_nm)) {
      d.torque = {};
      d.status = control::CommandStatus::kBrakingInvalidInput;
    }
    if (spec_.safety && control::finite(own)) apply_safety(tick, t, dt, own, peers, d);
    d.pose.epoch = plan ? plan->epoch : 0;
    d.pose.input_tick = input_tick_;
    d.pose.input_state = input_state_;
    d.pose.switch_state = switch_state_;
    // What the drivers will apply (the simulator refuses a command beyond the limit).
    const double limit = spec_.loop.max_torque_nm;
    if (std::abs(d.torque.left_nm) <= limit && std::abs(d.torque.right_nm) <= limit)
      d.pose.command = d.torque;
    return d;
  };
  auto brake = [&](control::CommandStatus status) -> Decision& {
    d.status = status;
    d.torque = control::velocity_loop(spec_.loop,
                                      control::finite(own) ? own : control::RobotMeasurement{}, {});
    return finish();
  };
  // Its own sensing is not a number (found by tests/fuzz/fuzz_samples.cpp: a NaN speed reached
  // the velocity loop of "hold still" and came out as a NaN torque with status ok).
  if (!control::finite(own)) return brake(control::CommandStatus::kBrakingInvalidInput);
  if (!plan) return brake(control::CommandStatus::kBrakingStaleInput);
  if (spec_.transition) update_transition(tick, t, dt, own, peers, *plan, d);
  if (plan->leader_id == spec_.id) {
    d.role = Role::kLeader;
    // A follower promoted to lead (supervisor.hpp) takes the leader's path, late by the plan's
    // delay.
    if (!tracker_ && spec_.leader_path) {
      spec_.path = spec_.leader_path;
      tracker_ = std::make_unique<control::PathTracker>(spec_.tracker);
    }
    if (!tracker_) return brake(control::CommandStatus::kBrakingInvalidInput);
    const control::PathSample ref = leader_reference(*spec_.path, plan, t);
    const control::TrackerCommand cmd = tracker_->update(own, ref);
    d.torque = cmd.torque;
    d.status = cmd.status;
    d.error_m = std::hypot(cmd.e_x, cmd.e_y);
    return finish();
  }
  const Assignment* a = plan->find(spec_.id);
  if (!a) return brake(control::CommandStatus::kOk);  // not in the formation: hold still
  d.role = Role::kFollower;
  d.reference_id = a->reference_id;
  // Not heard of yet (the first ticks: every sample takes a tick or more to arrive): hold still,
  // as at the start, rather than report stale data.
  const PoseSample* reference = peers.latest(a->reference_id);
  if (!reference) return brake(control::CommandStatus::kOk);
  control::RobotMeasurement received = station_reference(*reference, *plan);
  // A planned transition's path, while it lasts, is driven without the reference.
  const TransitionPath* path =
      transition_ && law_->follows_paths() ? transition_->find(spec_.id) : nullptr;
  const bool on_path = path && path->kind() == TransitionPath::Kind::kPlanned && t < path->end_s();
  // The reference's age: one tick on a perfect link, more with delay and loss. Older than the
  // limit (what compensation extrapolates over, else the follower's max_reference_age_s), it
  // brakes the robot, whatever controller follows it. (The controller keeps its filtered rates
  // over the gap: resetting them there was measured worse, docs/results.md.)
  const double age_s = static_cast<double>(tick - std::min(tick, reference->tick)) * dt;
  const double max_age_s =
      spec_.compensation ? spec_.compensation->max_age_s : spec_.follower.max_reference_age_s;
  if (age_s > max_age_s && !on_path) return brake(control::CommandStatus::kBrakingStaleInput);
  if (spec_.compensation) received = predict(received, age_s);
  if (filter_) {
    if (a->reference_id != last_reference_) filter_->reset();
    received = filter_->update(received, dt);
  }
  d.pose.has_station = true;
  d.pose.station = received;
  if (a->reference_id != last_reference_ || !(a->offset == last_offset_)) {
    // A new assignment: the filtered rates belong to the old one.
    law_->reset();
    last_reference_ = a->reference_id;
    last_offset_ = a->offset;
  }
  // Waiting for the planning input of a switch or a replan: brake, as every planned path
  // begins (from its state at the input tick), so that the robot is near the path's start when
  // it gets it.
  if (first_pending_ || replan_pending_) return brake(control::CommandStatus::kOk);
  control::LawCommand cmd;
  if (on_path) {
    // On the planned path, the model's torques for its accelerations come on top of the
    // tables' (which would otherwise need an error to produce them, and lag).
    const TransitionPath::Motion m = path->motion_at(t);
    cmd = law_->toward(own, m.target, a->offset, dt,
                       control::inverse_dynamics(spec_.loop, m.target.speed_mps, m.yaw_rate_radps,
                                                 m.accel_mps2, m.yaw_accel_radps2));
  } else {
    // Predicted to now, compensated data is current.
    cmd = law_->follow(own, received, spec_.compensation ? 0.0 : age_s, a->offset, dt);
  }
  d.torque = cmd.torque;
  d.status = cmd.status;
  d.error_m = cmd.error_m;
  return finish();
}

}  // namespace echelon::formation
