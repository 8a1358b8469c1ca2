#include "echelon/formation/agent.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace echelon::formation {

const char* to_string(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kFuzzy: return "fuzzy";
    case ControllerKind::kKinematicFuzzy: return "kinematic-fuzzy";
    case ControllerKind::kDesai: return "desai";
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

RobotAgent::RobotAgent(AgentSpec spec) : spec_(std::move(spec)), rng_(spec_.seed) {
  if (spec_.reference_filter) filter_.emplace(*spec_.reference_filter);
  if (spec_.path) tracker_ = std::make_unique<control::PathTracker>(spec_.tracker);
  switch (spec_.controller) {
    case ControllerKind::kFuzzy:
      if (!spec_.follower_rules) throw std::invalid_argument("fuzzy follower without rules");
      fuzzy_ = std::make_unique<control::FollowerController>(spec_.follower, *spec_.follower_rules);
      break;
    case ControllerKind::kKinematicFuzzy:
      if (!spec_.kinematic_rules) throw std::invalid_argument("kinematic follower without rules");
      kinematic_ =
          std::make_unique<control::KinematicFuzzyFollower>(spec_.kinematic, *spec_.kinematic_rules);
      break;
    case ControllerKind::kDesai:
      desai_ = std::make_unique<control::DesaiFollower>(spec_.desai);
      break;
  }
}

control::RobotMeasurement RobotAgent::station_reference(const control::RobotMeasurement& actual,
                                                         std::uint32_t reference_id,
                                                         const Plan& plan,
                                                         const StateLookup& states,
                                                         std::size_t depth) const {
  const Assignment* up = plan.find(reference_id);
  // The leader, a robot outside the formation, or a chain longer than the fleet (a cycle).
  if (!up || depth > plan.assignments.size()) return actual;
  const control::RobotMeasurement* upstream_actual = states(up->reference_id);
  if (!upstream_actual) return actual;
  // Up the chain first: the predecessor's slot hangs on what the predecessor keeps station on.
  const control::RobotMeasurement upstream =
      station_reference(*upstream_actual, up->reference_id, plan, states, depth + 1);
  const auto slot = control::virtual_follower(upstream, up->offset,
                                              spec_.follower.planner.heading_blend_speed_mps);
  const double w = std::clamp((std::hypot(slot.x_m - actual.x_m, slot.y_m - actual.y_m) -
                               spec_.chain.trust_error_m) /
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

void RobotAgent::update_transition(double t, double dt, const Plan& plan,
                                   const StateLookup& states, Decision& d) {
  const auto replan = [&] {
    return plan_transition(plan, t, states, *spec_.transition,
                           spec_.follower.planner.heading_blend_speed_mps, spec_.leader_path);
  };
  const auto own_slot_time = [&] {
    const TransitionPath* own = transition_ ? transition_->find(spec_.id) : nullptr;
    return own && own->kind() == TransitionPath::Kind::kPlanned ? own->end_s() : t;
  };
  if (plan.epoch != last_epoch_) {
    // Planned only at a switch this agent sees happen, from the states of its tick, which
    // every agent has: the starting formation at the first tick too, but not a plan already in
    // force when this agent started late (the others planned without it).
    const bool switch_seen = t - plan.switch_time_s < dt;
    last_epoch_ = plan.epoch;
    transition_.reset();
    if (!spec_.transition || !fuzzy_ || !plan.find(spec_.id)) return;
    if (!switch_seen) {
      d.switched = Decision::Switch::kMissedSwitchTick;
      return;
    }
    transition_ = replan();
    last_replan_s_ = t;
    d.switched = transition_ && transition_->find(spec_.id) ? Decision::Switch::kPlanned
                                                            : Decision::Switch::kUnplanned;
    d.on_slot_s = own_slot_time();
    return;
  }
  if (!transition_ || t - last_replan_s_ < spec_.transition->replan_interval_s) return;
  // Every agent sees every follower in the same world sample, so they all decide alike.
  const auto stray = transition_->strayed(t, states, spec_.transition->replan_error_m);
  if (!stray) return;
  last_replan_s_ = t;
  auto again = replan();
  if (!again) return;  // the old plan stays; tried again after the interval
  transition_ = std::move(again);
  d.switched = Decision::Switch::kReplanned;
  d.on_slot_s = own_slot_time();
  d.strayed_id = stray->id;
  d.strayed_m = stray->error_m;
}

Decision RobotAgent::decide(double t, double dt, const control::RobotMeasurement& own,
                            const StateLookup& states, const Plan* plan) {
  Decision d;
  // The link noise is drawn every tick whatever the role, so the random sequence depends on
  // the tick alone (the yaw-rate draw only when that noise is on, which keeps the sequences of
  // scenarios without it as they were).
  const double n[5] = {gauss_(rng_), gauss_(rng_), gauss_(rng_), gauss_(rng_),
                       spec_.noise.yaw_rate_radps > 0.0 ? gauss_(rng_) : 0.0};
  const control::RobotMeasurement brake_state = own;
  auto brake = [&](control::CommandStatus status) {
    d.status = status;
    d.torque = control::velocity_loop(spec_.loop, brake_state, {});
    return d;
  };
  if (!plan) return brake(control::CommandStatus::kBrakingStaleInput);
  if (plan->leader_id == spec_.id) {
    d.role = Role::kLeader;
    if (!tracker_) return brake(control::CommandStatus::kBrakingInvalidInput);
    const control::PathSample ref = spec_.path->sample(t);
    const control::TrackerCommand cmd = tracker_->update(own, ref);
    d.torque = cmd.torque;
    d.status = cmd.status;
    d.error_m = std::hypot(cmd.e_x, cmd.e_y);
    return d;
  }
  update_transition(t, dt, *plan, states, d);
  const Assignment* a = plan->find(spec_.id);
  if (!a) return brake(control::CommandStatus::kOk);  // not in the formation: hold still
  d.role = Role::kFollower;
  d.reference_id = a->reference_id;
  const control::RobotMeasurement* reference = states(a->reference_id);
  if (!reference) return brake(control::CommandStatus::kBrakingStaleInput);
  control::RobotMeasurement received = station_reference(*reference, a->reference_id, *plan, states);
  received.x_m += spec_.noise.position_m * n[0];
  received.y_m += spec_.noise.position_m * n[1];
  received.heading_rad += spec_.noise.heading_rad * n[2];
  received.speed_mps += spec_.noise.speed_mps * n[3];
  received.yaw_rate_radps += spec_.noise.yaw_rate_radps * n[4];
  if (filter_) {
    if (a->reference_id != last_reference_) filter_->reset();
    received = filter_->update(received, dt);
  }
  if (a->reference_id != last_reference_ || !(a->offset == last_offset_)) {
    // A new assignment: the filtered rates belong to the old one.
    if (fuzzy_) fuzzy_->reset();
    if (kinematic_) kinematic_->reset();
    last_reference_ = a->reference_id;
    last_offset_ = a->offset;
  }
  switch (spec_.controller) {
    case ControllerKind::kFuzzy: {
      const TransitionPath* path = transition_ ? transition_->find(spec_.id) : nullptr;
      const bool planned =
          path && path->kind() == TransitionPath::Kind::kPlanned && t < path->end_s();
      control::FollowerCommand cmd;
      if (planned) {
        // On the planned path, the model's torques for its accelerations come on top of the
        // tables' (which would otherwise need an error to produce them, and lag).
        const TransitionPath::Motion m = path->motion_at(t);
        cmd = fuzzy_->update_toward(own, m.target, a->offset, dt,
                                    control::inverse_dynamics(spec_.loop, m.target.speed_mps,
                                                              m.yaw_rate_radps, m.accel_mps2,
                                                              m.yaw_accel_radps2));
      } else {
        cmd = fuzzy_->update(own, received, 0.0, a->offset, dt);
      }
      d.torque = cmd.torque;
      d.status = cmd.status;
      d.error_m = cmd.diagnostics.plan.K;
      return d;
    }
    case ControllerKind::kKinematicFuzzy:
    case ControllerKind::kDesai: {
      // The kinematic controllers command wheel speeds; the velocity loop makes torques.
      const control::WheelSpeedPlan plan_out =
          kinematic_ ? kinematic_->update(own, received, a->offset, dt)
                     : desai_->update(own, received, a->offset);
      d.torque = control::velocity_loop(
          spec_.loop, own,
          control::from_wheel_speeds(plan_out.wheels, spec_.loop.wheel_radius_m,
                                     spec_.loop.half_track_m));
      d.status = plan_out.status;
      d.error_m = plan_out.plan.K;
      return d;
    }
  }
  return d;
}

}  // namespace echelon::formation
