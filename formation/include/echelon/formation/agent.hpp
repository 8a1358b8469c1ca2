// One robot's decision logic, shared by the DDS robot agent (services/robot) and the in-process
// runner, so that a lockstep run over DDS and in process compute the same torques bit for bit.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "echelon/controllers/baselines.hpp"
#include "echelon/controllers/follower.hpp"
#include "echelon/controllers/tracking.hpp"
#include "echelon/formation/plan.hpp"
#include "echelon/formation/reference_filter.hpp"
#include "echelon/formation/transition.hpp"

namespace echelon::formation {

enum class ControllerKind { kFuzzy, kKinematicFuzzy, kDesai };
const char* to_string(ControllerKind kind);
ControllerKind parse_controller_kind(const std::string& name);  // throws std::invalid_argument

// Gaussian noise on the reference robot's state as a follower receives it (one draw per tick).
struct LinkNoise {
  double position_m = 0.0;
  double heading_rad = 0.0;
  double speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
};

// Chains (a follower keeping station on another follower): a follower does not chase a
// predecessor that is still far from its own slot, which makes chains amplify transients.
// It keeps station on the predecessor's slot instead, blending from the predecessor's
// actual state (slot error below trust_error_m) to its slot (above ignore_error_m).
struct ChainParams {
  double trust_error_m = 0.05;
  double ignore_error_m = 0.3;
};

// Everything a robot's agent needs, already loaded and validated.
struct AgentSpec {
  std::uint32_t id = 0;
  ControllerKind controller = ControllerKind::kFuzzy;
  std::shared_ptr<const control::ReferencePath> path;  // the leader's
  control::TrackerParams tracker{};
  control::FollowerParams follower{};
  control::KinematicParams kinematic{};
  control::DesaiParams desai{};
  control::VelocityLoopParams loop{};
  ChainParams chain{};
  std::shared_ptr<const control::FollowerRules> follower_rules;
  std::shared_ptr<const control::KinematicRules> kinematic_rules;
  LinkNoise noise;
  std::optional<ReferenceFilterParams> reference_filter;  // none: use the data as received
  // Planned transitions at formation switches (fuzzy followers); none: switch at once.
  std::optional<TransitionParams> transition;
  // The leader's reference path, which the scenario gives every agent: transitions predict the
  // leader along it (else with its speed and yaw rate at the switch).
  std::shared_ptr<const control::ReferencePath> leader_path;
  std::uint64_t seed = 0;
};

enum class Role : std::uint8_t { kLeader, kFollower, kUnassigned };

struct Decision {
  control::WheelTorqueCommand torque;
  control::CommandStatus status = control::CommandStatus::kOk;
  Role role = Role::kUnassigned;
  std::uint32_t reference_id = 0;
  double error_m = 0.0;  // to the desired pose, as this robot sees it
  // On the tick a plan takes effect for a follower that plans its transitions: whether it got
  // a planned path (on its slot from on_slot_s) or switches at once: no path kept the
  // clearance, or the agent missed the switch tick (a dropped real-time sample), whose states
  // every agent must plan from.
  // kReplanned: a follower (strayed_id, strayed_m off its path) made every agent replan.
  enum class Switch : std::uint8_t { kNone, kPlanned, kUnplanned, kMissedSwitchTick, kReplanned };
  Switch switched = Switch::kNone;
  double on_slot_s = 0.0;
  std::uint32_t strayed_id = 0;
  double strayed_m = 0.0;
};

class RobotAgent {
 public:
  explicit RobotAgent(AgentSpec spec);
  std::uint32_t id() const { return spec_.id; }

  // One control tick at sim time t (dt: the control period).
  Decision decide(double t, double dt, const control::RobotMeasurement& own,
                  const StateLookup& states, const Plan* plan);

 private:
  // What a follower keeps station on: its reference robot's state, or in a chain, see
  // ChainParams.
  control::RobotMeasurement station_reference(const control::RobotMeasurement& actual,
                                              std::uint32_t reference_id, const Plan& plan,
                                              const StateLookup& states,
                                              std::size_t depth = 0) const;
  // At a new plan: plans the transition into it (when this agent plans them); while one lasts:
  // replans when a follower strays. Reports either in d.switched.
  void update_transition(double t, double dt, const Plan& plan, const StateLookup& states,
                         Decision& d);

  AgentSpec spec_;
  std::unique_ptr<control::PathTracker> tracker_;
  std::unique_ptr<control::FollowerController> fuzzy_;
  std::unique_ptr<control::KinematicFuzzyFollower> kinematic_;
  std::unique_ptr<control::DesaiFollower> desai_;
  std::optional<ReferenceFilter> filter_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  // The transition into the plan of last_epoch_, while it lasts.
  std::optional<Transition> transition_;
  std::uint32_t last_epoch_ = UINT32_MAX;
  double last_replan_s_ = 0.0;
  // The assignment the controller state belongs to; a change resets it.
  std::uint32_t last_reference_ = UINT32_MAX;
  control::FormationOffset last_offset_{};
};

}  // namespace echelon::formation
