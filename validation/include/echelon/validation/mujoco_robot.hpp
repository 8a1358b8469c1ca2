// The same robot built from bodies, joints and contacts in MuJoCo, the independent multi-body
// reference that plays the part ADAMS plays in the paper's Section 3.
#pragma once

#include <memory>
#include <string>

#include "echelon/simulator/open_loop.hpp"

namespace echelon::validation {

// How the wheel-ground no-slip condition is obtained in MuJoCo.
enum class ContactApproach {
  // Paper's "indirect" approach: soft contacts with high Coulomb friction, nothing imposed.
  kIndirect,
  // The closest MuJoCo 2.2 has to the paper's "direct" approach: the same contacts, with the
  // noslip solver projecting out every tangential slip velocity after each step, so rolling
  // without slipping is imposed as a hard constraint. (MuJoCo's equality constraints are
  // holonomic only; a velocity constraint such as Eqs. (1)-(3) cannot be declared.)
  kDirect,
};

const char* to_string(ContactApproach approach);

struct MujocoOptions {
  double timestep_s;
  double wheel_friction;   // Coulomb coefficient wheel-ground
  double caster_offset_m;  // caster position ahead of the axle
  double caster_radius_m;
  double velocity_servo_gain;  // N m s / rad, kinematic-level cases only
  double contact_timeconst_s;  // MuJoCo solref time constant: contact stiffness
  int noslip_iterations;       // kDirect only
  ContactApproach approach;

  static MujocoOptions defaults(ContactApproach approach);
};

// MJCF text of the robot (for reading, and written next to the validation results).
std::string robot_mjcf(const sim::RobotParams& params, const MujocoOptions& options,
                       sim::InputMode mode);

// A loaded MuJoCo model and data of one robot on a plane.
class MujocoRobot {
 public:
  MujocoRobot(const sim::RobotParams& params, const MujocoOptions& options, sim::InputMode mode);
  ~MujocoRobot();
  MujocoRobot(const MujocoRobot&) = delete;
  MujocoRobot& operator=(const MujocoRobot&) = delete;

  // Lets the contacts settle at rest, then takes the current pose as the origin.
  void settle(double duration_s);
  // Sets the wheel rates and the consistent platform velocity (kinematic-level start).
  void start_rolling(double wl_radps, double wr_radps);

  void set_torque(sim::WheelTorque torque);
  void set_wheel_speed(double wl_radps, double wr_radps);
  void step();

  double time_s() const;  // since settle()
  sim::TrajectorySample sample() const;
  // MuJoCo's warnings so far (its counters: NaN or huge accelerations, contact buffer full,
  // ...), and the first kind raised ("" when none). A reference that raised one is not valid.
  int warnings() const;
  std::string first_warning() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The MuJoCo counterpart of sim::run_open_loop: same input, sampled at the same instants.
// Throws std::runtime_error when MuJoCo raised a warning on the way (the run is then no
// reference for anything).
sim::OpenLoopResult run_mujoco_open_loop(const sim::RobotParams& params,
                                         const MujocoOptions& options,
                                         const sim::OpenLoopInput& input, double duration_s,
                                         double sample_s);

}  // namespace echelon::validation
