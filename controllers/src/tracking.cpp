#include "echelon/controllers/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "checks.hpp"

namespace echelon::control {

using detail::positive;
using detail::throw_if;

std::vector<std::string> VelocityLoopParams::validate() const {
  std::vector<std::string> problems;
  positive(problems, "mass_u_kg", mass_u_kg);
  positive(problems, "inertia_w_kgm2", inertia_w_kgm2);
  if (!std::isfinite(mcd_kgm) || mcd_kgm < 0.0) problems.push_back("mcd_kgm must be >= 0");
  positive(problems, "wheel_radius_m", wheel_radius_m);
  positive(problems, "half_track_m", half_track_m);
  positive(problems, "max_torque_nm", max_torque_nm);
  positive(problems, "speed_gain_per_s", speed_gain_per_s);
  positive(problems, "yaw_gain_per_s", yaw_gain_per_s);
  return problems;
}

WheelTorqueCommand split_torque(double sum, double difference, double limit) {
  const double pair = 2.0 * limit;
  const double diff = std::clamp(difference, -pair, pair);
  const double room = pair - std::abs(diff);
  const double mag = std::clamp(sum, -room, room);
  return {0.5 * (mag - diff), 0.5 * (mag + diff)};
}

TorquePair inverse_dynamics(const VelocityLoopParams& p, double u, double w, double a,
                            double alpha) {
  const double force = p.mass_u_kg * a - p.mcd_kgm * w * w;
  const double moment = p.inertia_w_kgm2 * alpha + p.mcd_kgm * u * w;
  return {p.wheel_radius_m * force, p.wheel_radius_m * moment / p.half_track_m};
}

WheelTorqueCommand velocity_loop(const VelocityLoopParams& p, const RobotMeasurement& own,
                                 const VelocityTarget& t) {
  const double u = own.speed_mps, w = own.yaw_rate_radps;
  const TorquePair need =
      inverse_dynamics(p, u, w, t.accel_mps2 + p.speed_gain_per_s * (t.speed_mps - u),
                       t.yaw_accel_radps2 + p.yaw_gain_per_s * (t.yaw_rate_radps - w));
  return split_torque(need.sum_nm, need.difference_nm, p.max_torque_nm);
}

VelocityTarget from_wheel_speeds(const WheelSpeedCommand& w, double r, double b) {
  return {0.5 * r * (w.left_radps + w.right_radps), 0.5 * r * (w.right_radps - w.left_radps) / b,
          0.0, 0.0};
}

std::vector<std::string> TrackerParams::validate() const {
  std::vector<std::string> problems = loop.validate();
  positive(problems, "k_x_per_s", k_x_per_s);
  positive(problems, "k_y_per_m2", k_y_per_m2);
  positive(problems, "k_theta_per_m", k_theta_per_m);
  if (!std::isfinite(min_heading_speed_mps) || min_heading_speed_mps < 0.0)
    problems.push_back("min_heading_speed_mps must be >= 0");
  return problems;
}

PathTracker::PathTracker(const TrackerParams& params) : params_(params) {
  throw_if(params.validate(), "tracker parameters");
}

TrackerCommand PathTracker::update(const RobotMeasurement& own, const PathSample& ref) const {
  TrackerCommand cmd;
  if (!finite(own) || !std::isfinite(ref.x_m) || !std::isfinite(ref.y_m) ||
      !std::isfinite(ref.heading_rad) || !std::isfinite(ref.speed_mps)) {
    cmd.status = CommandStatus::kBrakingInvalidInput;
    cmd.torque = velocity_loop(params_.loop, finite(own) ? own : RobotMeasurement{}, {});
    return cmd;
  }
  const double c = std::cos(own.heading_rad), s = std::sin(own.heading_rad);
  const double dx = ref.x_m - own.x_m, dy = ref.y_m - own.y_m;
  cmd.e_x = c * dx + s * dy;
  cmd.e_y = -s * dx + c * dy;
  cmd.e_theta = wrap_angle(ref.heading_rad - own.heading_rad);
  const double v = ref.speed_mps;
  VelocityTarget target;
  target.speed_mps = v * std::cos(cmd.e_theta) + params_.k_x_per_s * cmd.e_x;
  target.yaw_rate_radps =
      ref.yaw_rate_radps + params_.k_y_per_m2 * v * cmd.e_y +
      params_.k_theta_per_m * (std::abs(v) + params_.min_heading_speed_mps) * std::sin(cmd.e_theta);
  target.accel_mps2 = ref.accel_mps2;
  target.yaw_accel_radps2 = ref.yaw_accel_radps2;
  cmd.torque = velocity_loop(params_.loop, own, target);
  return cmd;
}

}  // namespace echelon::control
