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
  // `sincos`: how the heading's sine and cosine are computed (dynamics.hpp); kLibm reproduces
  // the trajectories of before issue 16 bit for bit.
  World(std::vector<RobotModel> models, std::vector<RobotState> initial, InputMode mode,
        TorqueProfile profile = TorqueProfile::kHeld, SinCos sincos = kDefaultSinCos);

  std::size_t size() const { return states_.size(); }
  double time_s() const { return time_s_; }
  InputMode mode() const { return mode_; }
  SinCos sincos() const { return sincos_; }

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

  // Advance every robot by dt. In torque mode every robot takes the fast path of
  // step_torque_undisturbed; those under a disturbance during the step are then stepped again
  // from their saved state by step_torque, with their wrench.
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
  StateArrays arrays();
  void copy_states_to_arrays();

  std::vector<RobotModel> models_;
  std::vector<RobotState> states_;
  // The same states, one array per quantity (7 of size()): what the torque step works on
  // (wheel-speed mode steps states_ alone).
  std::vector<double> arrays_;
  std::vector<WheelTorque> commands_;
  std::vector<WheelTorque> previous_;  // start of the linear segment
  std::vector<WheelRates> rates_;      // wheel-speed mode commands
  std::vector<CommandCounters> counters_;
  std::vector<std::vector<Disturbance>> disturbances_;
  // The step's constants, one set per robot, or one for all when every model has the same.
  std::vector<StepCoefficients> coefficients_;
  std::vector<std::size_t> disturbed_;  // robots with disturbances, ascending
  struct Redo {
    std::size_t robot;
    RobotState before;
  };
  std::vector<Redo> redo_;  // kept to reuse its storage
  InputMode mode_;
  TorqueProfile profile_;
  SinCos sincos_;
  double time_s_ = 0.0;
};

}  // namespace echelon::sim
