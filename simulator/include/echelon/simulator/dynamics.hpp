// State, inputs and the fixed-step integrator of one robot (paper Eq. (10) in reduced form).
//
// The state is in reduced coordinates: pose of the axle midpoint p0, heading, wheel angles and
// wheel rates. Positions are integrated from q' = S(q) v, so the nonholonomic constraints
// (1)-(3) hold exactly at every instant by construction (no drift to correct).
#pragma once

#include <cmath>
#include <span>

#include "echelon/simulator/robot_model.hpp"

namespace echelon::sim {

struct RobotState {
  double x0_m = 0.0;  // axle midpoint p0
  double y0_m = 0.0;
  double phi_rad = 0.0;      // heading, counter-clockwise, unwrapped
  double theta_l_rad = 0.0;  // wheel angles, positive rolls forward
  double theta_r_rad = 0.0;
  double wl_radps = 0.0;  // wheel rates
  double wr_radps = 0.0;
};

struct WheelTorque {
  double left_nm = 0.0;
  double right_nm = 0.0;
};

struct WheelRates {
  double left_radps = 0.0;
  double right_radps = 0.0;
};

// External force at the centre of mass (world frame) and yaw torque.
struct Wrench {
  double fx_n = 0.0;
  double fy_n = 0.0;
  double mz_nm = 0.0;
};

// A wrench acting during [start_s, end_s).
struct Disturbance {
  double start_s = 0.0;
  double end_s = 0.0;
  Wrench wrench;
  bool active(double t) const { return t >= start_s && t < end_s; }
};

// Torque within one step: held (begin == end) or linearly interpolated from begin to end.
struct TorqueSegment {
  WheelTorque begin;
  WheelTorque end;
};

// Derived kinematic quantities.
inline double forward_speed(const RobotModel& m, const RobotState& s) {
  return 0.5 * m.r() * (s.wl_radps + s.wr_radps);
}
inline double yaw_rate(const RobotModel& m, const RobotState& s) {
  return m.r() * (s.wr_radps - s.wl_radps) / (2.0 * m.b());
}
inline double com_x(const RobotModel& m, const RobotState& s) {
  return s.x0_m + m.d() * std::cos(s.phi_rad);
}
inline double com_y(const RobotModel& m, const RobotState& s) {
  return s.y0_m + m.d() * std::sin(s.phi_rad);
}

// Wheel accelerations (dwl/dt, dwr/dt) of the fast reduced form.
struct WheelAcceleration {
  double dwl = 0.0;
  double dwr = 0.0;
};
WheelAcceleration wheel_acceleration(const RobotModel& model, double phi, double wl, double wr,
                                     WheelTorque tau, const Wrench& wrench);

// Sum of the wrenches of the disturbances active at time t.
Wrench total_wrench(std::span<const Disturbance> disturbances, double t);

// One classical RK4 step of length dt starting at time t (dynamic level: torques in).
void step_torque(const RobotModel& model, RobotState& state, const TorqueSegment& torque,
                 std::span<const Disturbance> disturbances, double t, double dt);

// Many robots, one RK4 step each: bit for bit what step_torque does to each, but faster, since
// independent robots are interleaved in blocks.
struct StepRequest {
  const RobotModel* model;
  RobotState* state;
  TorqueSegment torque;
  std::span<const Disturbance> disturbances;
};
void step_torque(std::span<const StepRequest> robots, double t, double dt);

// One step at the kinematic level: the wheel rates are prescribed and held over the step; the
// pose follows the exact arc (no integration error).
void step_wheel_speed(const RobotModel& model, RobotState& state, double wl, double wr, double dt);

}  // namespace echelon::sim
