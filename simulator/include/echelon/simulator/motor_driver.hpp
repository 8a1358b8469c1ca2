// The robot's motor drivers: what the wheels get when commands stop coming. A real driver
// board has a command watchdog: past its timeout it brakes the motors instead of holding the
// last current (or letting the robot coast on at cruise speed, as zero torque would on this
// nearly frictionless model). The brake is a speed loop to zero on each wheel with a torque
// bound that gives the platform the configured deceleration, linear within a small speed band
// so the wheels settle at rest without chattering through zero.
#pragma once

#include <optional>

#include "echelon/simulator/dynamics.hpp"
#include "echelon/simulator/robot_model.hpp"

namespace echelon::sim {

struct WatchdogParams {
  double timeout_s = 0.1;          // no valid command for this long: brake
  double deceleration_mps2 = 1.0;  // of the platform while the brake torque saturates
  double settle_speed_mps = 0.05;  // wheel rim speed below which the brake is linear
  // Its keys under the robot model's `watchdog:` (services/common/src/yaml_fields.hpp).
  template <class Fields>
  void fields(Fields& f) {
    f.positive("timeout_s", timeout_s);
    f.positive("deceleration_mps2", deceleration_mps2);
    f.positive("settle_speed_mps", settle_speed_mps);
  }
};

class MotorDriver {
 public:
  MotorDriver(const RobotModel& model, const WatchdogParams& params);

  // The torque on the wheels over the next period of `dt_s`: the command while commands come
  // (and for timeout_s after the last one: zero torque, the driver's current held off); past
  // the timeout the brake. A command resets the watchdog.
  WheelTorque apply(const std::optional<WheelTorque>& command, const RobotState& state,
                    double dt_s);

  bool braking() const { return braking_; }
  // Since the last valid command (0 while commands come).
  double silent_s() const { return silent_s_; }
  // The per-wheel torque bound of the brake: deceleration * mass_u * r / 2, within max_torque.
  double brake_torque_nm() const { return brake_nm_; }

  // Its watchdog, for a checkpoint.
  struct State {
    double silent_s = 0.0;
    bool braking = false;
  };
  State state() const { return {silent_s_, braking_}; }
  void restore(const State& s) {
    silent_s_ = s.silent_s;
    braking_ = s.braking;
  }

 private:
  WatchdogParams params_;
  double brake_nm_, gain_;  // N m, N m s / rad
  double silent_s_ = 0.0;   // since the last command
  bool braking_ = false;
};

}  // namespace echelon::sim
