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

// How the integrator computes the cosine and sine of the heading: at the first RK4 stage, and
// at the other three by turning it through the stage's small heading increment delta (a series
// where that is exact to rounding, else sin and cos of delta).
enum class SinCos {
  // std::cos and std::sin, the series for |delta| < 0.05: the integrator of before issue 16,
  // bit for bit.
  kLibm,
  // sincos_polynomial and a shorter series for |delta| < 0.01: no library call and fewer
  // operations, so World::step vectorizes. Differs from kLibm by rounding only (positions by
  // about 1e-14 m over a minute, tests/simulator/test_world.cpp).
  kPolynomial,
};
// What World and step_torque use unless told otherwise (kLibm: the trajectories of before
// issue 16).
inline constexpr SinCos kDefaultSinCos = SinCos::kPolynomial;

// sin(x) and cos(x): reduction to [-pi/4, pi/4] by a three-part pi/2 (Cody-Waite), then the
// Taylor series of sin to x^15 and of cos to x^16 (truncation below 5e-17). Absolute error
// below 2.5e-16 for |x| < kPolynomialSinCosLimit; beyond it (and for NaN) std::sin, std::cos.
inline constexpr double kPolynomialSinCosLimit = 1e6;
void sincos_polynomial(double x, double& sin_x, double& cos_x);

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
                 std::span<const Disturbance> disturbances, double t, double dt,
                 SinCos sincos = kDefaultSinCos);

// Many robots, one RK4 step each: bit for bit what step_torque does to each, but faster, since
// independent robots are interleaved in blocks.
struct StepRequest {
  const RobotModel* model;
  RobotState* state;
  TorqueSegment torque;
  std::span<const Disturbance> disturbances;
};
void step_torque(std::span<const StepRequest> robots, double t, double dt,
                 SinCos sincos = kDefaultSinCos);

// The states of robots 0..n-1 as one array per quantity (structure of arrays).
struct StateArrays {
  double* x0_m;
  double* y0_m;
  double* phi_rad;
  double* theta_l_rad;
  double* theta_r_rad;
  double* wl_radps;
  double* wr_radps;

  RobotState get(std::size_t i) const {
    return {x0_m[i], y0_m[i], phi_rad[i], theta_l_rad[i], theta_r_rad[i], wl_radps[i], wr_radps[i]};
  }
  void set(std::size_t i, const RobotState& s) const {
    x0_m[i] = s.x0_m;
    y0_m[i] = s.y0_m;
    phi_rad[i] = s.phi_rad;
    theta_l_rad[i] = s.theta_l_rad;
    theta_r_rad[i] = s.theta_r_rad;
    wl_radps[i] = s.wl_radps;
    wr_radps[i] = s.wr_radps;
  }
};

// The fast path of World::step: one RK4 step of each of states.size() robots with no
// disturbance. `states` and `arrays` hold the same states in both layouts and both are
// advanced: the arithmetic runs on the arrays, one robot a vector lane, and its results are
// copied into `states`. For each robot bit for bit what step_torque does to it with the torque
// segment {begin[i], end[i]}; `end` empty holds begin over the step. `coefficients` has one
// entry per robot, or a single entry that all share.
void step_torque_undisturbed(std::span<const StepCoefficients> coefficients,
                             std::span<RobotState> states, const StateArrays& arrays,
                             std::span<const WheelTorque> begin, std::span<const WheelTorque> end,
                             double dt, SinCos sincos = kDefaultSinCos);

// One step at the kinematic level: the wheel rates are prescribed and held over the step; the
// pose follows the exact arc (no integration error).
void step_wheel_speed(const RobotModel& model, RobotState& state, double wl, double wr, double dt);

}  // namespace echelon::sim
