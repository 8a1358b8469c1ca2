// The leader's path tracker and the wheel-velocity loop shared by every controller that thinks
// in velocities (the tracker and both kinematic baselines).
#pragma once

#include <string>
#include <vector>

#include "echelon/controllers/paths.hpp"
#include "echelon/controllers/types.hpp"

namespace echelon::control {

// A velocity loop with model feedforward ("computed torque") on the reduced dynamics of
// docs/dynamics.md:
//   F   = mass_u (du_c + k_u (u_c - u)) - m_c d w^2
//   M_z = inertia_w (dw_c + k_w (w_c - w)) + m_c d u w
//   tau_r + tau_l = r F,  tau_r - tau_l = r M_z / b
struct VelocityLoopParams {
  double mass_u_kg;
  double inertia_w_kgm2;
  double mcd_kgm;
  double wheel_radius_m;
  double half_track_m;
  double max_torque_nm;
  double speed_gain_per_s;
  double yaw_gain_per_s;

  std::vector<std::string> validate() const;
  // Its keys under `velocity_loop:` (the rest is the robot model's).
  template <class Fields>
  void fields(Fields& f) {
    f.positive("speed_gain_per_s", speed_gain_per_s);
    f.positive("yaw_gain_per_s", yaw_gain_per_s);
  }
};

struct VelocityTarget {
  double speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
  double accel_mps2 = 0.0;        // feedforward
  double yaw_accel_radps2 = 0.0;  // feedforward
};

WheelTorqueCommand velocity_loop(const VelocityLoopParams& p, const RobotMeasurement& own,
                                 const VelocityTarget& target);

// The wheel torque sum and difference (tau_l + tau_r, tau_r - tau_l) the model needs for the
// accelerations (a, alpha) at speed u and yaw rate w (the reduced equations, no limit).
struct TorquePair {
  double sum_nm = 0.0;
  double difference_nm = 0.0;
};
TorquePair inverse_dynamics(const VelocityLoopParams& p, double u, double w, double accel_mps2,
                            double yaw_accel_radps2);

// Splits a torque sum and difference into wheel torques within the limit, keeping the
// difference (steering) whole and giving the sum what is left.
WheelTorqueCommand split_torque(double sum, double difference, double max_torque_nm);

// Wheel rates -> (u, w) for the baselines that command wheel speeds.
VelocityTarget from_wheel_speeds(const WheelSpeedCommand& w, double wheel_radius_m,
                                 double half_track_m);

// Kanayama's tracking law on the axle midpoint, with |v_r| on the heading term so that it stays
// stable when the path is driven backward:
//   u_c = v_r cos e_th + k_x e_x
//   w_c = w_r + k_y v_r e_y + k_th (|v_r| + v_0) sin e_th
// then the velocity loop above.
struct TrackerParams {
  double k_x_per_s;
  double k_y_per_m2;
  double k_theta_per_m;
  double min_heading_speed_mps;  // v_0: heading is still corrected when v_r = 0
  VelocityLoopParams loop;

  std::vector<std::string> validate() const;
  // Its keys under `tracker:` (the loop's are under `velocity_loop:`).
  template <class Fields>
  void fields(Fields& f) {
    f.positive("k_x_per_s", k_x_per_s);
    f.positive("k_y_per_m2", k_y_per_m2);
    f.positive("k_theta_per_m", k_theta_per_m);
    f.non_negative("min_heading_speed_mps", min_heading_speed_mps);
  }
};

struct TrackerCommand {
  WheelTorqueCommand torque;
  CommandStatus status = CommandStatus::kOk;
  double e_x = 0.0, e_y = 0.0, e_theta = 0.0;
};

class PathTracker {
 public:
  explicit PathTracker(const TrackerParams& params);  // throws std::invalid_argument
  TrackerCommand update(const RobotMeasurement& own, const PathSample& reference) const;

 private:
  TrackerParams params_;
};

}  // namespace echelon::control
