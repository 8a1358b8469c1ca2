// One interface for the laws a follower keeps station with: the paper's fuzzy torque
// controller and the two baselines (which command wheel speeds, turned into torques by the
// velocity loop). The agent holds one, made by its kind, and never asks which it is.
#pragma once

#include <memory>

#include "echelon/controllers/baselines.hpp"
#include "echelon/controllers/follower.hpp"
#include "echelon/controllers/tracking.hpp"

namespace echelon::control {

struct LawCommand {
  WheelTorqueCommand torque;
  CommandStatus status = CommandStatus::kOk;
  double error_m = 0.0;  // the distance to the virtual follower, as the law sees it (K)
};

class FollowerLaw {
 public:
  virtual ~FollowerLaw() = default;
  // Forgets the filtered rates (a new assignment).
  virtual void reset() = 0;
  // Keeps station at `offset` from `reference`, whose data is `reference_age_s` old.
  virtual LawCommand follow(const RobotMeasurement& own, const RobotMeasurement& reference,
                            double reference_age_s, const FormationOffset& offset, double dt_s) = 0;
  // Whether it can drive a planned transition's path (toward()); the others keep station
  // through a switch.
  virtual bool follows_paths() const { return false; }
  // Toward a target given directly, with the model's torques for its planned accelerations
  // on top (FollowerController::update_toward). Only when follows_paths().
  virtual LawCommand toward(const RobotMeasurement& own, const VirtualFollower& target,
                            const FormationOffset& offset, double dt_s,
                            const TorquePair& feedforward);
};

std::unique_ptr<FollowerLaw> make_fuzzy_law(const FollowerParams& params, FollowerRules rules);
std::unique_ptr<FollowerLaw> make_kinematic_law(const KinematicParams& params, KinematicRules rules,
                                                const VelocityLoopParams& loop);
std::unique_ptr<FollowerLaw> make_desai_law(const DesaiParams& params,
                                            const VelocityLoopParams& loop);

}  // namespace echelon::control
