// Robot loss and leader failover (beyond the paper): who is in the formation. The simulator's
// side of the tick runs it (experiment::Fleet), so the same rule holds in process and over DDS,
// and a lockstep run repeats exactly.
//
// - A robot whose motor drivers have had no valid command for loss_after_s of sim time is
//   lost (its agent died, or stopped answering). The same sim-time rule in lockstep and in
//   real time: in lockstep a dead agent first stalls the fleet for the simulator's
//   --dead-after, then counts silent ticks like any other.
// - The formation is then re-planned at once: the same shape, the live followers in rank order
//   (the scenario's order). The formation closes up: the followers after the lost one move up
//   a slot, so the shape keeps its front and loses its last slot.
// - A lost leader's place goes to the first live follower by rank. It continues the leader's
//   reference path from where it is: the plan carries a path delay, the time by which the
//   path is taken late, chosen so the path point at the promotion is the one nearest to it.
// - A robot whose commands come back rejoins at its rank, as a follower (a returning leader
//   too: the promoted one keeps the lead).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "echelon/controllers/paths.hpp"
#include "echelon/formation/plan.hpp"

namespace echelon::formation {

struct SupervisorParams {
  bool enabled = true;
  double loss_after_s = 0.5;  // silent this long: lost
  // A lost robot stops where it was, often on the leader's path (a dead leader always): the
  // path the leader takes after a re-plan keeps this far from every lost robot over the next
  // lookahead_s, moved sideways by as much when it must (axle midpoints: 2.5 m leaves a metre
  // between two 1.5 m wide outlines side by side).
  double keep_clear_m = 2.5;
  double lookahead_s = 60.0;
  // Its keys under `faults:` (services/common/src/yaml_fields.hpp).
  template <class Fields>
  void fields(Fields& f) {
    f.flag("supervise", enabled);
    f.positive("loss_after_s", loss_after_s);
    f.positive("keep_clear_m", keep_clear_m);
    f.positive("lookahead_s", lookahead_s);
  }
};

// Epochs of the plans the supervisor makes: above any the manager hands out (it counts up from
// the schedule's), so the two never name different plans with one epoch.
constexpr std::uint32_t kSupervisorEpochBase = 1u << 24;

class Supervisor {
 public:
  struct Event {
    enum class Kind { kLost, kBack, kPromoted, kReplanned, kCannotReplan } kind;
    std::uint32_t robot = 0;
    double t_s = 0.0;
    std::string what;
  };

  // `ranks`: every robot, the leader first, then the followers in the scenario's order.
  Supervisor(SupervisorParams params, std::map<std::string, Shape> shapes,
             std::vector<std::uint32_t> ranks, std::shared_ptr<const control::ReferencePath> path);

  // At tick time t, with each robot's silence (s without a valid command, by id) and true
  // position: the plan to put in force from t when the plan in force (`plans` at t) does not
  // match the live robots; none otherwise. Events since the last call go to events().
  std::optional<Plan> observe(double t, const std::map<std::uint32_t, double>& silent_s,
                              const std::map<std::uint32_t, std::pair<double, double>>& position,
                              const std::vector<Plan>& plans);

  bool lost(std::uint32_t id) const { return lost_.count(id) > 0; }
  std::vector<Event> take_events() { return std::move(events_); }

  // Who is lost and back, and the next epoch: for a checkpoint.
  struct State {
    std::set<std::uint32_t> lost, returned;
    std::uint32_t next_epoch = kSupervisorEpochBase;
  };
  State state() const { return {lost_, returned_, next_epoch_}; }
  void restore(const State& s) {
    lost_ = s.lost;
    returned_ = s.returned;
    next_epoch_ = s.next_epoch;
  }

 private:
  // The path delay that puts `at` on the leader's path at time t: t minus the path time of
  // the path point nearest to it.
  double delay_for(double t, std::pair<double, double> at) const;
  // The lateral offset (0, or keep_clear_m to either side) whose path over the lookahead stays
  // farthest from the lost robots, 0 when it keeps clear already.
  double offset_for(double t, const Plan& plan,
                    const std::map<std::uint32_t, std::pair<double, double>>& position) const;

  SupervisorParams params_;
  std::map<std::string, Shape> shapes_;
  std::vector<std::uint32_t> ranks_;
  std::shared_ptr<const control::ReferencePath> path_;
  std::set<std::uint32_t> lost_;
  std::set<std::uint32_t> returned_;  // back, and not yet in the plan in force
  std::uint32_t next_epoch_ = kSupervisorEpochBase;
  std::vector<Event> events_;
};

}  // namespace echelon::formation
