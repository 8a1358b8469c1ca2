#include "echelon/controllers/baselines.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "checks.hpp"

namespace echelon::control {

using detail::non_negative;
using detail::positive;
using detail::throw_if;

namespace {

bool valid_inputs(const RobotMeasurement& own, const RobotMeasurement& ref,
                  const FormationOffset& offset) {
  return finite(own) && finite(ref) && std::isfinite(offset.distance_m) &&
         std::isfinite(offset.angle_rad);
}

}  // namespace

WheelSpeedCommand to_wheel_speeds(double u, double w, double r, double b, double limit) {
  double left = (u - b * w) / r, right = (u + b * w) / r;
  const double peak = std::max(std::abs(left), std::abs(right));
  if (peak > limit) {
    left *= limit / peak;
    right *= limit / peak;
  }
  return {left, right};
}

KinematicRules KinematicRules::load(const std::string& folder) {
  return KinematicRules{
      load_rules(folder, "co_md.fll", {"v_r"}, "Co_md"),
      load_rules(folder, "co_k.fll", {"K"}, "Co_k"),
      load_rules(folder, "kin_speed.fll", {"l_e", "dl_e"}, "speed_cmd"),
      load_rules(folder, "kin_turn.fll", {"e_theta", "de_theta"}, "yaw_rate_cmd"),
  };
}

std::vector<std::string> KinematicParams::validate() const {
  std::vector<std::string> problems;
  positive(problems, "planner.derivative_time_constant_s", planner.derivative_time_constant_s);
  positive(problems, "planner.heading_blend_speed_mps", planner.heading_blend_speed_mps);
  positive(problems, "planner.backward_catch_up_s", planner.backward_catch_up_s);
  non_negative(problems, "planner.backward_hysteresis_mps", planner.backward_hysteresis_mps);
  positive(problems, "max_wheel_speed_radps", max_wheel_speed_radps);
  positive(problems, "wheel_radius_m", wheel_radius_m);
  positive(problems, "half_track_m", half_track_m);
  return problems;
}

KinematicFuzzyFollower::KinematicFuzzyFollower(const KinematicParams& params, KinematicRules rules)
    : params_(params),
      planner_(params.planner, std::move(rules.co_md), std::move(rules.co_k)),
      speed_(std::move(rules.speed)),
      turn_(std::move(rules.turn)) {
  throw_if(params.validate(), "kinematic baseline parameters");
}

WheelSpeedPlan KinematicFuzzyFollower::update(const RobotMeasurement& own,
                                              const RobotMeasurement& ref,
                                              const FormationOffset& offset, double dt) {
  WheelSpeedPlan out;
  if (!valid_inputs(own, ref, offset) || !(dt > 0.0)) {
    out.status = CommandStatus::kBrakingInvalidInput;
    planner_.reset();
    return out;  // zero wheel speeds: the velocity loop brakes
  }
  out.plan = planner_.plan(own, ref, offset, dt);
  const Plan& g = out.plan;
  const double speed_in[] = {g.l_e, g.dl_e};
  const double turn_in[] = {g.e_theta, g.de_theta};
  double u = speed_.evaluate(speed_in);
  double w = turn_.evaluate(turn_in);
  if (params_.feedforward) {
    u += g.v_ref;
    w += ref.yaw_rate_radps;  // the virtual follower turns with its reference robot
  }
  out.wheels = to_wheel_speeds(u, w, params_.wheel_radius_m, params_.half_track_m,
                               params_.max_wheel_speed_radps);
  return out;
}

std::vector<std::string> DesaiParams::validate() const {
  std::vector<std::string> problems;
  positive(problems, "lookahead_m", lookahead_m);
  positive(problems, "heading_blend_speed_mps", heading_blend_speed_mps);
  positive(problems, "distance_gain_per_s", distance_gain_per_s);
  positive(problems, "bearing_gain_per_s", bearing_gain_per_s);
  positive(problems, "max_wheel_speed_radps", max_wheel_speed_radps);
  positive(problems, "wheel_radius_m", wheel_radius_m);
  positive(problems, "half_track_m", half_track_m);
  return problems;
}

DesaiFollower::DesaiFollower(const DesaiParams& params) : params_(params) {
  throw_if(params.validate(), "Desai l-psi parameters");
}

// With r = P - p_L in the leader's frame, r = l (cos psi, sin psi), P = p_F + d h_F and
// gamma = theta_F - theta_L, beta = gamma - psi:
//   l'     = v_F cos beta - d w_F sin beta - v_L cos psi
//   l psi' = v_F sin beta + d w_F cos beta + v_L sin psi - w_L l
// The matrix on (v_F, w_F) has determinant d, so choosing l' = k_l (l_d - l) and
// psi' = k_psi (psi_d - psi) gives
//   v_F =  cos beta A + sin beta B,  w_F = (-sin beta A + cos beta B) / d
//   A = k_l (l_d - l) + v_L cos psi,  B = l k_psi (psi_d - psi) - v_L sin psi + w_L l.
WheelSpeedPlan DesaiFollower::update(const RobotMeasurement& own, const RobotMeasurement& ref,
                                     const FormationOffset& offset) const {
  WheelSpeedPlan out;
  if (!valid_inputs(own, ref, offset)) {
    out.status = CommandStatus::kBrakingInvalidInput;
    return out;
  }
  const double d = params_.lookahead_m;
  const double cl = std::cos(ref.heading_rad), sl = std::sin(ref.heading_rad);
  // Desired (l, psi) of the controlled point: where it is when the follower sits on its
  // virtual follower with the feasible heading (on a curve that heading differs from the
  // leader's, and a fixed (l_d, psi_d) would leave the axle off the formation).
  const VirtualFollower vf = virtual_follower(ref, offset, params_.heading_blend_speed_mps);
  const double qx = vf.x_m + d * std::cos(vf.heading_rad) - ref.x_m;
  const double qy = vf.y_m + d * std::sin(vf.heading_rad) - ref.y_m;
  const double ox = cl * qx + sl * qy, oy = -sl * qx + cl * qy;
  const double l_d = std::hypot(ox, oy), psi_d = std::atan2(oy, ox);
  const double px = own.x_m + d * std::cos(own.heading_rad) - ref.x_m;
  const double py = own.y_m + d * std::sin(own.heading_rad) - ref.y_m;
  const double rx = cl * px + sl * py, ry = -sl * px + cl * py;
  const double l = std::hypot(rx, ry), psi = std::atan2(ry, rx);
  const double beta = wrap_angle(own.heading_rad - ref.heading_rad - psi);
  const double a = params_.distance_gain_per_s * (l_d - l) + ref.speed_mps * std::cos(psi);
  const double b = l * params_.bearing_gain_per_s * wrap_angle(psi_d - psi) -
                   ref.speed_mps * std::sin(psi) + ref.yaw_rate_radps * l;
  const double v = std::cos(beta) * a + std::sin(beta) * b;
  const double w = (-std::sin(beta) * a + std::cos(beta) * b) / d;
  out.plan.K = std::hypot(ox - rx, oy - ry);
  out.wheels = to_wheel_speeds(v, w, params_.wheel_radius_m, params_.half_track_m,
                               params_.max_wheel_speed_radps);
  return out;
}

}  // namespace echelon::control
