// A world of N robots stepped together with one fixed step.
//
// Commands are checked at the door: a NaN or infinite torque is refused (counted, replaced by
// zero torque, never integrated); a torque beyond the model's limit is saturated (counted).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "echelon/simulator/dynamics.hpp"

namespace echelon::sim {

enum class InputMode { kTorque, kWheelSpeed };
enum class TorqueProfile { kHeld, kLinear };

enum class CommandResult { kAccepted, kSaturated, kRefused };

struct CommandCounters {
  std::uint64_t accepted = 0;
  std::uint64_t saturated = 0;
  std::uint64_t refused = 0;
};

// Checks and clamps one command against a model. Refused -> zero torque.
CommandResult admit_torque(const RobotModel& model, WheelTorque requested, WheelTorque& applied);

class World {
 public:
  World(std::vector<RobotModel> models, std::vector<RobotState> initial, InputMode mode,
        TorqueProfile profile = TorqueProfile::kHeld);

  std::size_t size() const { return states_.size(); }
  double time_s() const { return time_s_; }
  InputMode mode() const { return mode_; }

  const RobotModel& model(std::size_t i) const { return models_[i]; }
  const RobotState& state(std::size_t i) const { return states_[i]; }
  std::span<const RobotState> states() const { return states_; }

  // The torque applied over the next step (after admission), and the one of the last step.
  WheelTorque applied_torque(std::size_t i) const { return commands_[i]; }
  const CommandCounters& counters(std::size_t i) const { return counters_[i]; }

  // Torque mode. Out-of-range ids throw std::out_of_range.
  CommandResult set_torque(std::size_t i, WheelTorque torque);
  // Wheel-speed mode; non-finite rates are refused and the robot holds its last rates.
  CommandResult set_wheel_speed(std::size_t i, double wl_radps, double wr_radps);

  void add_disturbance(std::size_t i, const Disturbance& disturbance);

  // Advance every robot by dt.
  void step(double dt);

  // Everything one step carries to the next: what a checkpoint must hold to go on exactly as
  // if it had not stopped (the models and disturbances come from the scenario).
  struct Snapshot {
    std::vector<RobotState> states;
    std::vector<WheelTorque> commands, previous;
    std::vector<WheelRates> rates;
    std::vector<CommandCounters> counters;
    double time_s = 0.0;
  };
  Snapshot snapshot() const;
  // Throws std::invalid_argument when the snapshot is of a fleet of another size.
  void restore(const Snapshot& s);

 private:
  std::vector<RobotModel> models_;
  std::vector<RobotState> states_;
  std::vector<WheelTorque> commands_;
  std::vector<WheelTorque> previous_;  // start of the linear segment
  std::vector<WheelRates> rates_;      // wheel-speed mode commands
  std::vector<CommandCounters> counters_;
  std::vector<std::vector<Disturbance>> disturbances_;
  InputMode mode_;
  TorqueProfile profile_;
  double time_s_ = 0.0;
};

}  // namespace echelon::sim
