#include "echelon/formation/reference_filter.hpp"

#include <cmath>

namespace echelon::formation {

control::RobotMeasurement ReferenceFilter::update(const control::RobotMeasurement& m, double dt) {
  if (!primed_) {
    estimate_ = m;
    primed_ = true;
    return estimate_;
  }
  // Predict: the arc at constant speed v and yaw rate w (the straight line when w is ~0).
  control::RobotMeasurement e = estimate_;
  const double v = e.speed_mps, w = e.yaw_rate_radps, phi = e.heading_rad;
  if (std::abs(w * dt) > 1e-9) {
    e.x_m += v / w * (std::sin(phi + w * dt) - std::sin(phi));
    e.y_m += v / w * (std::cos(phi) - std::cos(phi + w * dt));
  } else {
    e.x_m += v * dt * std::cos(phi);
    e.y_m += v * dt * std::sin(phi);
  }
  e.heading_rad = phi + w * dt;
  // Correct.
  e.x_m += p_.position_gain * (m.x_m - e.x_m);
  e.y_m += p_.position_gain * (m.y_m - e.y_m);
  e.heading_rad += p_.heading_gain * control::wrap_angle(m.heading_rad - e.heading_rad);
  e.speed_mps += p_.rate_gain * (m.speed_mps - e.speed_mps);
  e.yaw_rate_radps += p_.rate_gain * (m.yaw_rate_radps - e.yaw_rate_radps);
  estimate_ = e;
  return e;
}

}  // namespace echelon::formation
