#include "echelon/simulator/motor_driver.hpp"

#include <algorithm>
#include <cmath>

namespace echelon::sim {

MotorDriver::MotorDriver(const RobotModel& model, const WatchdogParams& params)
    : params_(params),
      brake_nm_(std::min(model.params().max_torque_nm,
                         params.deceleration_mps2 * model.reduced().mass_u * model.r() / 2.0)),
      gain_(brake_nm_ / (params.settle_speed_mps / model.r())) {}

WheelTorque MotorDriver::apply(const std::optional<WheelTorque>& command, const RobotState& state,
                               double dt_s) {
  if (command) {
    silent_s_ = 0.0;
    braking_ = false;
    return *command;
  }
  silent_s_ += dt_s;
  // A timeout of n periods: n silent periods at zero torque, the brake from the next one on
  // (1e-9: whatever the rounding of the sum).
  braking_ = silent_s_ > params_.timeout_s + 1e-9;
  if (!braking_) return {};
  const auto brake = [&](double w) { return std::clamp(-gain_ * w, -brake_nm_, brake_nm_); };
  return {brake(state.wl_radps), brake(state.wr_radps)};
}

}  // namespace echelon::sim
