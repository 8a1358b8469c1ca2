// One robot's decision logic, shared by the DDS robot agent (services/robot) and the in-process
// runner, so that a lockstep run over DDS and in process compute the same torques bit for bit.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "echelon/controllers/baselines.hpp"
#include "echelon/controllers/control_law.hpp"
#include "echelon/controllers/follower.hpp"
#include "echelon/controllers/tracking.hpp"
#include "echelon/formation/network.hpp"
#include "echelon/formation/plan.hpp"
#include "echelon/formation/reference_filter.hpp"
#include "echelon/formation/safety.hpp"
#include "echelon/formation/transition.hpp"

namespace echelon::formation {

enum class ControllerKind { kFuzzy, kKinematicFuzzy, kDesai };
const char* to_string(ControllerKind kind);
ControllerKind parse_controller_kind(const std::string& name);  // throws std::invalid_argument

// Delay compensation (beyond the paper): a follower predicts its reference forward by the age
// of the sample it has (constant speed and yaw rate), so a delayed or lost sample is bridged by
// the prediction; data older than max_age_s brakes the robot instead.
struct CompensationParams {
  double max_age_s = 0.5;
  // Its key under `network.compensation:`.
  template <class Fields>
  void fields(Fields& f) {
    f.positive("max_age_s", max_age_s);
  }
};

// Chains (a follower keeping station on another follower): a follower does not chase a
// predecessor that is still far from its own slot, which makes chains amplify transients.
// It keeps station on the predecessor's slot instead, blending from the predecessor's
// actual state (slot error below trust_error_m) to its slot (above ignore_error_m).
struct ChainParams {
  double trust_error_m = 0.05;
  double ignore_error_m = 0.3;
  // Its keys under `chain:` in the controllers (services/common/src/yaml_fields.hpp).
  template <class Fields>
  void fields(Fields& f) {
    f.non_negative("trust_error_m", trust_error_m);
    f.positive("ignore_error_m", ignore_error_m);
  }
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
  std::optional<ReferenceFilterParams> reference_filter;  // none: use the data as received
  std::optional<CompensationParams> compensation;         // none: use the data as received
  // Planned transitions at formation switches (fuzzy followers); none: switch at once.
  std::optional<TransitionParams> transition;
  // The leader's reference path, which the scenario gives every agent: transitions predict the
  // leader along it (else with its speed and yaw rate at the switch).
  std::shared_ptr<const control::ReferencePath> leader_path;
  // The safety filter under whatever controller commands (none: off), the robots' outline, and
  // every robot of the run (whose poses the filter reads).
  std::optional<SafetyParams> safety;
  Footprint footprint;
  std::vector<std::uint32_t> fleet;
};

// What the safety filter did to a decision's torque: passed it (it keeps the clearance),
// changed it to keep the clearance, or found that even braking keeps less (SafetyResult's
// fallback: the command, changed or not, is no worse than braking).
enum class Safety : std::uint8_t { kPassed = 0, kFiltered = 1, kBraking = 2 };

enum class Role : std::uint8_t { kLeader, kFollower, kUnassigned };

struct Decision {
  control::WheelTorqueCommand torque;
  control::CommandStatus status = control::CommandStatus::kOk;
  Role role = Role::kUnassigned;
  std::uint32_t reference_id = 0;
  double error_m = 0.0;  // to the desired pose, as this robot sees it
  // When a follower that plans its transitions has planned one (the tick its planning input
  // is complete, one tick after the switch on a perfect network): whether it got a planned
  // path (on its slot from on_slot_s) or switches at once: no path kept the clearance, the
  // input did not come within the limit, or the agent missed the switch tick (a dropped
  // real-time sample, or a late start).
  // kReplanned: a follower strayed from its path and every agent replanned from the input it
  // asked for: this one strayed (strayed_id, strayed_m off its path), or it heard of the
  // request from robot strayed_id (strayed_m < 0).
  // kNoInput: not every robot's state at the switch came within input_timeout_s.
  enum class Switch : std::uint8_t {
    kNone,
    kPlanned,
    kUnplanned,
    kMissedSwitchTick,
    kReplanned,
    kNoInput
  };
  Switch switched = Switch::kNone;
  double on_slot_s = 0.0;
  std::uint32_t strayed_id = 0;
  double strayed_m = 0.0;
  // Which plan it is: the planning input's tick and when the whole formation is on its slots
  // (every agent that planned from the same input reports the same two).
  std::uint64_t input_tick = 0;
  double plan_end_s = 0.0;
  double plan_clearance_m = 0.0;  // the gap the plan keeps (smaller than asked: a fallback)
  // What this robot tells the others this tick (the robot-to-robot pose topic).
  PoseSample pose;
  // The safety filter: passed, changed (by safety_change_nm, the Euclidean norm over the two
  // wheels' N m), or braking because no torque pair kept the clearance.
  Safety safety = Safety::kPassed;
  double safety_change_nm = 0.0;
};

class RobotAgent {
 public:
  explicit RobotAgent(AgentSpec spec);
  std::uint32_t id() const { return spec_.id; }
  // The robots whose samples decide() reads under `plan`: a lockstep receiver waits for those.
  // Its reference; with planned transitions every robot of the plan (a replan may be asked by
  // any of them).
  std::vector<std::uint32_t> listens_to(const Plan* plan) const;

  // One control tick (number `tick`, sim time t, control period dt): its own state from
  // on-board sensing, the others as this robot has received them.
  Decision decide(std::uint64_t tick, double t, double dt, const control::RobotMeasurement& own,
                  const PeerView& peers, const Plan* plan);

 private:
  // What a follower keeps station on: its reference robot's state as received, or in a chain,
  // see ChainParams (from what the reference says it keeps station on).
  control::RobotMeasurement station_reference(const PoseSample& reference, const Plan& plan) const;
  // Planned transitions, agreed without a coordinator: at a new plan every robot offers its
  // own state at the switch tick in its pose samples, and every planning agent plans the whole
  // formation once it holds every robot's offer for that tick (the same input everywhere, so
  // the same plan). A follower that strays from its path asks for a replan by offering its
  // state at a later tick; everyone who hears of it offers theirs for that tick. Reports in
  // d.switched.
  void update_transition(std::uint64_t tick, double t, double dt,
                         const control::RobotMeasurement& own, const PeerView& peers,
                         const Plan& plan, Decision& d);
  // The safety filter on the decision's torque, against every peer's newest pose.
  void apply_safety(std::uint64_t tick, double t, double dt, const control::RobotMeasurement& own,
                    const PeerView& peers, Decision& d);
  // Its own state at `tick`, or the first it has after it (a dropped real-time sample).
  control::RobotMeasurement own_at(std::uint64_t tick, const control::RobotMeasurement& now) const;

  AgentSpec spec_;
  std::unique_ptr<control::PathTracker> tracker_;
  std::unique_ptr<control::FollowerLaw> law_;  // the spec's controller, as a follower
  std::optional<ReferenceFilter> filter_;
  std::optional<SafetyFilter> safety_;  // made at the first tick (it needs the period)
  std::vector<SafetyPeer> safety_peers_;
  double held_s_ = 0.0;           // held by the filter, nearly at rest, this long
  double yielding_until_ = -1.0;  // backing away until then (sim time)
  // The transition into the plan of last_epoch_, while it lasts.
  std::optional<Transition> transition_;
  std::uint32_t last_epoch_ = UINT32_MAX;
  double last_replan_s_ = 0.0;
  // The planning inputs this robot offers: its state at the plan's switch tick, and at the
  // latest tick a replan asked for (input_tick_; the switch tick when none has); and whether
  // this agent waits for the others' offers of the switch (since switch_since_s_) or of a
  // replan (since waiting_since_s_). planning_: this agent plans the epoch's transitions.
  std::uint64_t switch_tick_ = 0, input_tick_ = 0;
  control::RobotMeasurement switch_state_{}, input_state_{};
  bool planning_ = false, first_pending_ = false, replan_pending_ = false;
  double switch_since_s_ = 0.0, waiting_since_s_ = 0.0;
  std::optional<Transition::Stray> own_stray_;  // why it waits for a replan's input
  std::deque<std::pair<std::uint64_t, control::RobotMeasurement>> own_history_;
  // The assignment the controller state belongs to; a change resets it.
  std::uint32_t last_reference_ = UINT32_MAX;
  control::FormationOffset last_offset_{};
};

}  // namespace echelon::formation
