// The safety filter (beyond the paper, whose controllers do not avoid each other): it sits
// between a robot's controller and its wheel torques and changes the command only when the
// command could bring the robot's outline closer than the clearance to another's. Pure: the
// robot agent runs it on its own state and on the poses it has received, in process and over
// DDS alike. docs/controller-design.md ("The safety filter") has the argument why it keeps
// robots apart and the assumptions it rests on.
//
// The idea is a braking envelope (a backup-policy shield): a robot's stopping region is every
// outline it sweeps if it brakes now, along the path braking gives, until it is at rest. A
// command is safe when, after it has been applied for one tick, the robot's stopping region
// keeps the clearance from every peer's stopping region, each peer's grown by what any torque
// within the motor limit could have changed of it since the sample the robot has (the sample's
// age plus this tick): along the peer's heading (how far it gets, its outline lengthened) and
// across it (how much it turns, the gap reduced). The filter passes a safe command through
// unchanged, bit for bit; else it gives the safe torque pair nearest to it (a search of the torque
// box). Where even braking keeps less than the clearance, the nearest pair that keeps, time by
// time, no less than braking does.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "echelon/controllers/tracking.hpp"
#include "echelon/controllers/types.hpp"
#include "echelon/formation/footprint.hpp"

namespace echelon::formation {

struct SafetyParams {
  bool enabled = false;
  double clearance_m = 0.3;             // kept between any two outlines
  double brake_decel_mps2 = 1.5;        // its own braking: deceleration of the axle midpoint
  double brake_yaw_decel_radps2 = 1.0;  // and of the yaw rate
  // How the others are taken to brake: the weakest braking in the fleet, the motor drivers'
  // watchdog (docs/dynamics.md).
  double peer_decel_mps2 = 1.0;
  // A peer not heard of for longer than this is taken as silent: its drivers have braked it
  // (their watchdog acts after watchdog_timeout_s), as the supervisor takes it for lost.
  double peer_silent_after_s = 0.5;
  // The drivers' watchdog (the robot model's, docs/dynamics.md): after timeout_s without a
  // command no torque, then each wheel braked, the torque saturating (at peer_decel_mps2 for
  // the platform) above the rim speed watchdog_settle_mps and linear below it.
  double watchdog_timeout_s = 0.1;
  double watchdog_settle_mps = 0.05;
  // The rollouts integrate the reduced model at the control period: what they leave out
  // (the simulator's finer steps) is covered by this.
  double model_margin_m = 0.02;
  // Giving way (the agent's, not the filter's: the filter keeps robots apart but does not get
  // them past each other). A robot held by the filter, nearly at rest, for yield_after_s with a
  // robot of a lower id the nearest, backs away at yield_speed_mps for yield_for_s (its command
  // still filtered); the lower id goes on. 0 turns it off.
  double yield_after_s = 1.0;
  double yield_for_s = 1.5;
  double yield_speed_mps = 0.3;
  std::vector<std::string> validate() const;
  // Its keys under `safety:` (services/common/src/yaml_fields.hpp). watchdog_timeout_s is the
  // robot model's.
  template <class Fields>
  void fields(Fields& f) {
    f.flag("enabled", enabled);
    f.non_negative("clearance_m", clearance_m);
    f.positive("brake_decel_mps2", brake_decel_mps2);
    f.positive("brake_yaw_decel_radps2", brake_yaw_decel_radps2);
    f.positive("peer_decel_mps2", peer_decel_mps2);
    f.positive("peer_silent_after_s", peer_silent_after_s);
    f.non_negative("model_margin_m", model_margin_m);
    f.non_negative("yield_after_s", yield_after_s);
    f.non_negative("yield_for_s", yield_for_s);
    f.non_negative("yield_speed_mps", yield_speed_mps);
  }
};

// A peer as this robot has it: its newest sample, `age_s` old, and the torques it commanded
// for the period after it, when the sample says.
struct SafetyPeer {
  std::uint32_t id = 0;
  control::RobotMeasurement state;
  double age_s = 0.0;
  std::optional<control::WheelTorqueCommand> command;
};

struct SafetyResult {
  control::WheelTorqueCommand torque;
  bool filtered = false;  // the command was changed
  // Even braking keeps less than the clearance from some peer at some time: the command is the
  // nearest that keeps no less than braking does, time by time (the nominal one if it does).
  bool fallback = false;
  double change_nm = 0.0;          // |torque - nominal|, the Euclidean norm over the two wheels
  std::uint32_t nearest_peer = 0;  // the peer whose constraint bound (when filtered)
};

class SafetyFilter {
 public:
  // `model`: the robot's reduced dynamics and motor limit (the velocity loop's parameters);
  // every robot of the fleet is taken to have the same.
  SafetyFilter(const SafetyParams& params, const control::VelocityLoopParams& model,
               const Footprint& footprint, double period_s);

  SafetyResult filter(const control::RobotMeasurement& own,
                      const control::WheelTorqueCommand& nominal,
                      std::span<const SafetyPeer> peers) const;

  // The braking policy: torques for the deceleration (and yaw deceleration) above, reaching
  // rest without overshoot.
  control::WheelTorqueCommand brake(const control::RobotMeasurement& own) const;
  // How far any torque within the limit, held for `window_s`, can move a peer's stopping
  // region from the one computed from its sample, at every time: its axle midpoint by at most
  // `along_m` along the heading it has there, and the rest (the midpoint across that heading,
  // plus the heading's change times the outline's radius) by at most `across_m`. So the peer's
  // outline lies within its outline lengthened by along_m at each end, widened by across_m.
  struct Growth {
    double along_m = 0.0, across_m = 0.0;
  };
  Growth growth(const control::RobotMeasurement& peer, double window_s) const;
  // The smallest gap between this robot's stopping region after `torque` and the peers'
  // regions with their growth (m; +inf without peers in reach). The command is safe when it
  // is at least the clearance.
  double gap_after(const control::RobotMeasurement& own, const control::WheelTorqueCommand& torque,
                   std::span<const SafetyPeer> peers) const;

  const SafetyParams& params() const { return p_; }

  struct Pose {
    double x, y, phi;
  };
  // The poses a robot at `s` passes braking at `decel` (and the yaw deceleration above) until
  // at rest, one per control period, `s` first.
  std::vector<Pose> stopping_path(const control::RobotMeasurement& s, double decel) const;

 private:
  // The poses of a stopping region (one per control period), their outlines, and the most the
  // outline moves between two of them (m).
  struct Region {
    std::vector<Pose> poses;
    std::vector<Outline> outlines;
    double step_m = 0.0;
  };
  struct PeerRegion {
    Region region;  // its outlines lengthened by growth.along_m
    Growth growth;
    std::uint32_t id = 0;
  };
  // One period with `torque` (reduced model), then braking (at `decel` and `yaw_decel`, or, with
  // `drivers`, by its drivers' watchdog brake); the outlines `lengthen_m` longer at each end
  // than the robot's.
  Region stopping_region(control::RobotMeasurement s, const control::WheelTorqueCommand* first,
                         double decel, double yaw_decel, double lengthen_m = 0.0,
                         bool drivers = false) const;
  // The drivers' watchdog brake (SafetyParams), wheel by wheel.
  control::WheelTorqueCommand drivers_brake(const control::RobotMeasurement& s) const;
  control::RobotMeasurement step(const control::RobotMeasurement& s,
                                 const control::WheelTorqueCommand& torque) const;
  std::vector<PeerRegion> peer_regions(const control::RobotMeasurement& own,
                                       std::span<const SafetyPeer> peers) const;
  // The pair's poses at equal times, each gap that may be below cutoff(k) given to visit.
  template <class Cutoff, class Visit>
  bool scan(const Region& own, const PeerRegion& peer, Cutoff cutoff, Visit visit) const;
  double gap(const Region& own, const std::vector<PeerRegion>& peers, double enough,
             std::uint32_t* nearest) const;
  // Each peer's gap at each time (capped at the clearance).
  std::vector<std::vector<double>> profile(const Region& own,
                                           const std::vector<PeerRegion>& peers) const;
  // Whether `own` keeps the clearance from every peer at every time, or, given `floors` (a
  // profile), no less than the floor there where the floor is below the clearance.
  bool keeps(const Region& own, const std::vector<PeerRegion>& peers,
             const std::vector<std::vector<double>>* floors, std::uint32_t* nearest) const;

  SafetyParams p_;
  control::VelocityLoopParams m_;
  Footprint f_;
  double dt_;
  double radius_m_;  // of the circle around the axle midpoint that holds the outline
  double max_accel_mps2_, max_yaw_accel_radps2_;
  double drivers_brake_nm_, drivers_gain_nms_;  // the watchdog brake's saturation and slope
};

}  // namespace echelon::formation
