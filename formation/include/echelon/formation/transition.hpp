// Planned formation transitions (beyond the paper, opt-in per scenario): at a switch, and for
// the approach from the starts, instead of chasing its new slot at once every follower drives a
// planned path to it, worked out jointly for the whole formation so that the outlines keep a
// clearance and nobody overshoots.
//
// Each moving follower brakes to rest, turns on the spot if no curve from its heading fits,
// drives one smooth S-curve (forward or backward, whichever way its slot lies) and ends on the
// moving slot, or stops where the slot will pass and accelerates onto it. The followers are
// planned one after another, each at its earliest re-forming time on a grid that keeps clear of
// the leader and of those planned before it; the curve starts just in time, at once or half-way
// between. The leader is predicted along its path when known, else with its speed and yaw rate
// at the switch. docs/controller-design.md, "Planned transitions", gives the reasons.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <memory>

#include "echelon/controllers/paths.hpp"
#include "echelon/controllers/planner.hpp"
#include "echelon/formation/footprint.hpp"
#include "echelon/formation/plan.hpp"

namespace echelon::formation {

struct TransitionParams {
  double max_speed_mps = 1.5;   // along the S-curve
  double max_accel_mps2 = 0.8;  // peak of every speed ramp on a curve and the merge
  // Peak deceleration of the brake that starts every path: hard, so that a robot moving fast
  // (a replan, below) stops within little room; the actuators give about 3 m/s^2.
  double brake_mps2 = 2.5;
  double max_yaw_rate_radps = 0.8;    // caps the S-curve's speed where it bends, and a turn
  double max_yaw_accel_radps2 = 1.0;  // a turn on the spot
  double merge_time_s = 2.0;          // from rest onto the arriving slot
  double clearance_m = 0.45;          // planned gap between outlines, above the safety distance
  // A follower this close to its new slot, and heading within at_slot_heading_rad of the way
  // the slot heads, keeps station live; one close but facing away gets a planned path too.
  double at_slot_m = 0.3;
  double at_slot_heading_rad = 0.5;
  // When no transition keeps clearance_m, the same search again with smaller clearances, down
  // to min_clearance_m in three steps, before the paper's pursuit (which nothing checks).
  double min_clearance_m = 0.1;
  double grid_s = 0.25;       // re-forming times tried
  double horizon_s = 40.0;    // latest re-forming time tried, after the switch
  double check_step_s = 0.1;  // clearance sampling
  // A follower pushed this far off its path makes every agent replan (from the same world
  // sample), at most once per replan_interval_s; the old plan stays when no new one fits.
  double replan_error_m = 0.15;
  double replan_interval_s = 1.0;
  // Every robot's offer of its state at the switch (or replan) tick travels in its pose
  // samples; an agent that has not heard every robot's within this limit switches at once (at
  // a switch) or keeps its plan (a replan).
  double input_timeout_s = 2.0;
  Footprint footprint;  // the robot model's

  // Its keys under `transition:` in the controllers (services/common/src/yaml_fields.hpp).
  template <class Fields>
  void fields(Fields& f) {
    f.positive("max_speed_mps", max_speed_mps);
    f.positive("max_accel_mps2", max_accel_mps2);
    f.positive("brake_mps2", brake_mps2);
    f.positive("max_yaw_rate_radps", max_yaw_rate_radps);
    f.positive("max_yaw_accel_radps2", max_yaw_accel_radps2);
    f.positive("merge_time_s", merge_time_s);
    f.non_negative("clearance_m", clearance_m);
    f.positive("at_slot_m", at_slot_m);
    f.positive("at_slot_heading_rad", at_slot_heading_rad);
    f.non_negative("min_clearance_m", min_clearance_m);
    f.positive("grid_s", grid_s);
    f.positive("horizon_s", horizon_s);
    f.positive("check_step_s", check_step_s);
    f.positive("replan_error_m", replan_error_m);
    f.positive("replan_interval_s", replan_interval_s);
    f.positive("input_timeout_s", input_timeout_s);
  }
};

struct Transition;
class TransitionPath;
namespace detail {
class TransitionSearch;  // plan_transition's search (transition.cpp)
}

// Plans the transition into `plan` from the states at its switch tick t0. The leader is
// predicted along `leader_path` when given (the scenario's, which every agent loads), else with
// its speed and yaw rate at t0. nullopt when no re-forming time within the horizon keeps even
// the smallest clearance tried (the followers then switch at once, as the paper's do) or the
// leader is unknown.
std::optional<Transition> plan_transition(
    const Plan& plan, double t0_s, const StateLookup& states, const TransitionParams& params,
    double heading_blend_speed_mps,
    std::shared_ptr<const control::ReferencePath> leader_path = nullptr);

// One follower's planned motion, in world coordinates from the switch time t0.
class TransitionPath {
 public:
  enum class Kind { kLive, kPlanned };  // live: already at its slot, keeps station as usual
  TransitionPath() = default;

  Kind kind() const { return kind_; }
  std::uint32_t id() const { return id_; }
  double end_s() const { return t_end_; }
  // The target at time t in [t0, end_s()]: position, heading the robot should have, speed
  // along that heading (negative while reversing).
  control::VirtualFollower at(double t) const;
  // Its rates there, for the model's feedforward torques: central differences over h, wide
  // enough to smooth the kinks of the sampled curve (which 1 / h^2 would turn into chatter).
  struct Motion {
    control::VirtualFollower target;  // at(t)
    double yaw_rate_radps, accel_mps2, yaw_accel_radps2;
  };
  Motion motion_at(double t, double h = 0.1) const;

 private:
  friend class detail::TransitionSearch;
  control::VirtualFollower slot_at(double t) const;  // the predicted slot
  // Brakes to rest and stays there (not planned yet).
  void hold(const TransitionParams& params);
  // Builds the S-curve and timing for re-forming at t_r; false when it does not fit.
  bool build(double t_r, const TransitionParams& params);
  // The curve from B with heading curve_heading_ to the park pose; false when none fits.
  bool shape_curve(const TransitionParams& params);
  // Arc-length table and speed law of the current tangents; false for a curve with a cusp.
  bool time_curve(const TransitionParams& params);
  control::VirtualFollower on_curve(double t) const;

  Kind kind_ = Kind::kLive;
  std::uint32_t id_ = 0;
  // The leader: along its path when known, else at constant speed and yaw rate from t0.
  control::RobotMeasurement leader_at(double t) const;
  control::RobotMeasurement leader0_{};
  std::shared_ptr<const control::ReferencePath> leader_path_;
  double t0_ = 0.0;
  std::vector<control::FormationOffset> chain_;  // offsets from the leader down to this slot
  double blend_speed_mps_ = 0.0;  // the planner's heading_blend_speed_mps (start_path)
  // Brake: from speed v0 at pose start_ to rest over brake_s_; then a turn on the spot to
  // curve_heading_ over pivot_s_ (none when the curve starts along the robot's heading).
  control::RobotMeasurement start_{};
  double brake_s_ = 0.0;
  double pivot_s_ = 0.0, curve_heading_ = 0.0;
  // S-curve: quintic Hermite from b_ to p_ (rest to rest), direction +1 forward / -1 reverse,
  // tangents m0_, m1_ (best_scale_ times the chord); samples at u = i / (n - 1): arc length,
  // du/ds, speed (limited by acceleration and yaw rate) and time from the curve's start.
  double bx_ = 0, by_ = 0, px_ = 0, py_ = 0, park_heading_ = 0;
  double m0x_ = 0, m0y_ = 0, m1x_ = 0, m1y_ = 0;
  int direction_ = 1;
  double best_scale_ = 0.5;
  bool holding_ = false;
  double start_share_ = 1.0;  // of the slack before the curve starts (1: just in time)
  std::vector<double> arc_, du_ds_, speed_, time_;
  double length_m_ = 0.0, curve_s_ = 0.0;
  double end_speed_ = 0.0;  // > 0: the curve ends on the moving slot (no merge)
  // Merge: from rest at p_ (the slot's place at t_r + merge/2) onto the slot over merge_s_.
  double t_r_ = 0.0, merge_s_ = 0.0, t_end_ = 0.0;
};

struct Transition {
  double t0_s = 0.0;
  double end_s = 0.0;                 // when the last follower is on its slot
  double clearance_m = 0.0;           // the clearance it keeps (below the params' on a fallback)
  std::vector<TransitionPath> paths;  // the followers of the plan
  const TransitionPath* find(std::uint32_t id) const;
  // The follower farthest off its path at t (still on it, before its end) if that is more than
  // `limit`, with how far; nullopt otherwise. Followers `states` does not know are not checked
  // (an agent checks only itself).
  struct Stray {
    std::uint32_t id;
    double error_m;
  };
  std::optional<Stray> strayed(double t, const StateLookup& states, double limit) const;
};

}  // namespace echelon::formation
