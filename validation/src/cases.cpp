#include "echelon/validation/cases.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace echelon::validation {

namespace {

sim::OpenLoopInput constant_torque(double left, double right) {
  sim::OpenLoopInput in;
  in.mode = sim::InputMode::kTorque;
  in.torque.rows = {{0.0, {left, right}}};
  return in;
}

sim::OpenLoopInput wheel_speed(double left, double right) {
  sim::OpenLoopInput in;
  in.mode = sim::InputMode::kWheelSpeed;
  in.wheel_rates = {left, right};
  return in;
}

// The paper does not print its "arbitrary" torques: two incommensurate sines around a forward
// bias, so the robot accelerates, turns both ways and brakes, sampled every 10 ms.
sim::OpenLoopInput arbitrary_torque(double duration_s) {
  sim::OpenLoopInput in;
  in.mode = sim::InputMode::kTorque;
  for (double t = 0.0; t <= duration_s + 1e-9; t += 0.01) {
    const double left = 0.4 + 0.6 * std::sin(0.7 * t) + 0.2 * std::sin(2.3 * t);
    const double right = 0.4 + 0.6 * std::cos(0.5 * t) - 0.2 * std::sin(1.9 * t);
    in.torque.rows.push_back({t, {left, right}});
  }
  return in;
}

}  // namespace

std::vector<ValidationCase> paper_cases() {
  return {
      {"fig3-arbitrary-torque", "Fig. 3: arbitrary time-varying wheel torques",
       arbitrary_torque(20.0), 20.0},
      {"fig4-equal-speed", "Fig. 4: kinematic level, omega_l = omega_r = 5 rad/s",
       wheel_speed(5.0, 5.0), 10.0},
      {"fig5-unequal-speed", "Fig. 5: kinematic level, omega_l = 2, omega_r = 5 rad/s",
       wheel_speed(2.0, 5.0), 20.0},
      {"fig6-equal-torque", "Fig. 6: dynamic level, tau_l = tau_r = 0.5 N m",
       constant_torque(0.5, 0.5), 10.0},
      {"unequal-torque", "dynamic level, tau_l = 0.3, tau_r = 0.6 N m", constant_torque(0.3, 0.6),
       10.0},
  };
}

Deviation compare(const std::vector<sim::TrajectorySample>& a,
                  const std::vector<sim::TrajectorySample>& b) {
  if (a.size() != b.size())
    throw std::invalid_argument("compare: trajectories have different lengths");
  Deviation dev;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::abs(a[i].t_s - b[i].t_s) > 1e-9)
      throw std::invalid_argument("compare: trajectories sampled at different instants");
    const double dp = std::hypot(a[i].x0_m - b[i].x0_m, a[i].y0_m - b[i].y0_m);
    dev.max_position_m = std::max(dev.max_position_m, dp);
    dev.max_heading_rad = std::max(dev.max_heading_rad, std::abs(a[i].phi_rad - b[i].phi_rad));
    dev.final_position_m = dp;
  }
  return dev;
}

}  // namespace echelon::validation
