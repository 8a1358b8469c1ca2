// The paper's follower controller (Sections 4-5): a two-stage fuzzy heading planner, fuzzy
// torque magnitude and difference, and the modifier, turning the robot's own state and its
// reference robot's state into wheel torques.
//
// update() never allocates, logs, reads a clock or throws; a NaN or stale input yields a
// braking command and a status flag, never NaN torques.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "echelon/controllers/fuzzy.hpp"
#include "echelon/controllers/planner.hpp"
#include "echelon/controllers/tracking.hpp"
#include "echelon/controllers/types.hpp"

namespace echelon::control {

// The five rule bases of Tables 2-6, with their inputs resolved to indices.
struct FollowerRules {
  fuzzy::SugenoSystem co_md;     // v_r -> Co_md                   (Table 2)
  fuzzy::SugenoSystem co_k;      // K -> Co_k                      (Table 3)
  fuzzy::SugenoSystem tau_mag;   // l_e, dl_e -> tau_mag           (Table 4)
  fuzzy::SugenoSystem tau_diff;  // e_theta, de_theta -> tau_diff  (Table 5)
  fuzzy::SugenoSystem co_m;      // abs_e_theta, K -> Co_m         (Table 6)

  // Loads co_md.fll, co_k.fll, tau_mag.fll, tau_diff.fll and co_m.fll from a folder and checks
  // that each has the inputs and output the controller feeds (fuzzy::LoadError otherwise).
  static FollowerRules load(const std::string& folder);
};

struct FollowerParams {
  double max_torque_nm;        // per wheel
  double max_reference_age_s;  // older reference data brakes the robot
  double brake_speed_gain;     // N m per m/s of forward speed, while braking
  double brake_yaw_gain;       // N m per rad/s of yaw rate, while braking
  PlannerParams planner;

  std::vector<std::string> validate() const;
  // Its keys under `follower:` (max_torque_nm is the robot model's).
  template <class Fields>
  void fields(Fields& f) {
    f.positive("max_reference_age_s", max_reference_age_s);
    f.non_negative("brake_speed_gain", brake_speed_gain);
    f.non_negative("brake_yaw_gain", brake_yaw_gain);
    planner.fields(f);
  }
};

struct FollowerDiagnostics {
  Plan plan;
  double co_m = 0, tau_mag = 0, tau_diff = 0;
};

struct FollowerCommand {
  WheelTorqueCommand torque;
  CommandStatus status = CommandStatus::kOk;
  FollowerDiagnostics diagnostics;
};

class FollowerController {
 public:
  // Throws std::invalid_argument listing every invalid parameter.
  FollowerController(const FollowerParams& params, FollowerRules rules);

  void reset();
  FollowerCommand update(const RobotMeasurement& own, const RobotMeasurement& reference,
                         double reference_age_s, const FormationOffset& offset, double dt_s);
  // Toward a target given directly (a planned formation transition, formation/transition.hpp)
  // instead of the slot on the reference robot; `offset` is the assignment's (see
  // HeadingPlanner::plan_toward).
  // `feedforward` is added to the tables' torques: the model's torques for the target's
  // planned accelerations (control::inverse_dynamics).
  FollowerCommand update_toward(const RobotMeasurement& own, const VirtualFollower& target,
                                const FormationOffset& offset, double dt_s,
                                const TorquePair& feedforward = {});

  const FollowerParams& params() const { return params_; }

 private:
  WheelTorqueCommand brake(const RobotMeasurement& own) const;
  // Eqs. (18)-(19) from the plan in cmd.diagnostics.plan.
  void torques(const RobotMeasurement& own, FollowerCommand& cmd, const TorquePair& feedforward);

  FollowerParams params_;
  HeadingPlanner planner_;
  fuzzy::SugenoSystem tau_mag_, tau_diff_, co_m_;
};

}  // namespace echelon::control
