#include "echelon/controllers/follower.hpp"

#include "checks.hpp"
#include "echelon/controllers/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace echelon::control {

const char* to_string(CommandStatus status) {
  switch (status) {
    case CommandStatus::kOk:
      return "ok";
    case CommandStatus::kBrakingInvalidInput:
      return "braking: invalid input";
    case CommandStatus::kBrakingStaleInput:
      return "braking: stale input";
  }
  return "?";
}

FollowerRules FollowerRules::load(const std::string& folder) {
  auto load = [&](const char* file, std::initializer_list<const char*> inputs, const char* output) {
    return load_rules(folder, file, inputs, output);
  };
  return FollowerRules{
      load("co_md.fll", {"v_r"}, "Co_md"),
      load("co_k.fll", {"K"}, "Co_k"),
      load("tau_mag.fll", {"l_e", "dl_e"}, "tau_mag"),
      load("tau_diff.fll", {"e_theta", "de_theta"}, "tau_diff"),
      load("co_m.fll", {"abs_e_theta", "K"}, "Co_m"),
  };
}

std::vector<std::string> FollowerParams::validate() const {
  std::vector<std::string> problems;
  detail::positive(problems, "max_torque_nm", max_torque_nm);
  detail::positive(problems, "max_reference_age_s", max_reference_age_s);
  detail::non_negative(problems, "brake_speed_gain", brake_speed_gain);
  detail::non_negative(problems, "brake_yaw_gain", brake_yaw_gain);
  detail::positive(problems, "planner.derivative_time_constant_s",
                   planner.derivative_time_constant_s);
  detail::positive(problems, "planner.heading_blend_speed_mps", planner.heading_blend_speed_mps);
  detail::positive(problems, "planner.backward_catch_up_s", planner.backward_catch_up_s);
  detail::non_negative(problems, "planner.backward_hysteresis_mps",
                       planner.backward_hysteresis_mps);
  return problems;
}

FollowerController::FollowerController(const FollowerParams& params, FollowerRules rules)
    : params_(params),
      planner_(params.planner, std::move(rules.co_md), std::move(rules.co_k)),
      tau_mag_(std::move(rules.tau_mag)),
      tau_diff_(std::move(rules.tau_diff)),
      co_m_(std::move(rules.co_m)) {
  detail::throw_if(params.validate(), "follower parameters");
}

void FollowerController::reset() { planner_.reset(); }

WheelTorqueCommand FollowerController::brake(const RobotMeasurement& own) const {
  const double limit = params_.max_torque_nm;
  const double speed = std::isfinite(own.speed_mps) ? own.speed_mps : 0.0;
  const double yaw = std::isfinite(own.yaw_rate_radps) ? own.yaw_rate_radps : 0.0;
  return split_torque(-params_.brake_speed_gain * speed, -params_.brake_yaw_gain * yaw, limit);
}

FollowerCommand FollowerController::update(const RobotMeasurement& own, const RobotMeasurement& ref,
                                           double reference_age_s, const FormationOffset& offset,
                                           double dt) {
  FollowerCommand cmd;
  if (!finite(own) || !finite(ref) || !std::isfinite(offset.distance_m) ||
      !std::isfinite(offset.angle_rad) || !(dt > 0.0) || !std::isfinite(dt)) {
    cmd.status = CommandStatus::kBrakingInvalidInput;
    cmd.torque = brake(own);
    reset();
    return cmd;
  }
  if (!(reference_age_s <= params_.max_reference_age_s)) {
    cmd.status = CommandStatus::kBrakingStaleInput;
    cmd.torque = brake(own);
    reset();
    return cmd;
  }
  cmd.diagnostics.plan = planner_.plan(own, ref, offset, dt);
  torques(own, cmd, {});
  return cmd;
}

FollowerCommand FollowerController::update_toward(const RobotMeasurement& own,
                                                  const VirtualFollower& target,
                                                  const FormationOffset& offset, double dt,
                                                  const TorquePair& feedforward) {
  FollowerCommand cmd;
  const bool target_finite = std::isfinite(target.x_m) && std::isfinite(target.y_m) &&
                             std::isfinite(target.heading_rad) && std::isfinite(target.speed_mps);
  if (!finite(own) || !target_finite || !(dt > 0.0) || !std::isfinite(dt)) {
    cmd.status = CommandStatus::kBrakingInvalidInput;
    cmd.torque = brake(own);
    reset();
    return cmd;
  }
  cmd.diagnostics.plan = planner_.plan_toward(own, target, offset, dt);
  torques(own, cmd, feedforward);
  return cmd;
}

void FollowerController::torques(const RobotMeasurement& own, FollowerCommand& cmd,
                                 const TorquePair& feedforward) {
  FollowerDiagnostics& d = cmd.diagnostics;
  const Plan& g = d.plan;

  const double mag_in[] = {g.l_e, g.dl_e};
  const double diff_in[] = {g.e_theta, g.de_theta};
  const double mod_in[] = {std::abs(g.e_theta), g.K};
  d.co_m = co_m_.evaluate(mod_in);
  d.tau_mag = d.co_m * tau_mag_.evaluate(mag_in);
  d.tau_diff = tau_diff_.evaluate(diff_in);
  if (!std::isfinite(d.tau_mag) || !std::isfinite(d.tau_diff)) {
    cmd.status = CommandStatus::kBrakingInvalidInput;
    cmd.torque = brake(own);
    return;
  }

  // Eqs. (18)-(19) with tau_r - tau_l = tau_diff (a positive heading error turns left). The
  // steering share is kept whole: the magnitude gets what the wheel limit leaves of it.
  cmd.torque = split_torque(d.tau_mag + feedforward.sum_nm, d.tau_diff + feedforward.difference_nm,
                            params_.max_torque_nm);
}

}  // namespace echelon::control
