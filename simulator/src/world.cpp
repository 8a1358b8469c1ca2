#include "echelon/simulator/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace echelon::sim {

CommandResult admit_torque(const RobotModel& model, WheelTorque requested, WheelTorque& applied) {
  if (!std::isfinite(requested.left_nm) || !std::isfinite(requested.right_nm)) {
    applied = {};
    return CommandResult::kRefused;
  }
  const double limit = model.max_torque_nm();
  applied.left_nm = std::clamp(requested.left_nm, -limit, limit);
  applied.right_nm = std::clamp(requested.right_nm, -limit, limit);
  const bool saturated =
      applied.left_nm != requested.left_nm || applied.right_nm != requested.right_nm;
  return saturated ? CommandResult::kSaturated : CommandResult::kAccepted;
}

World::World(std::vector<RobotModel> models, std::vector<RobotState> initial, InputMode mode,
             TorqueProfile profile)
    : models_(std::move(models)), states_(std::move(initial)), mode_(mode), profile_(profile) {
  if (models_.size() != states_.size())
    throw std::invalid_argument("world: " + std::to_string(models_.size()) + " models but " +
                                std::to_string(states_.size()) + " initial states");
  const std::size_t n = states_.size();
  commands_.assign(n, WheelTorque{});
  previous_.assign(n, WheelTorque{});
  counters_.assign(n, CommandCounters{});
  disturbances_.assign(n, {});
  rates_.resize(n);
  for (std::size_t i = 0; i < n; ++i) rates_[i] = {states_[i].wl_radps, states_[i].wr_radps};
}

CommandResult World::set_torque(std::size_t i, WheelTorque torque) {
  if (i >= size()) throw std::out_of_range("world: no robot " + std::to_string(i));
  const CommandResult result = admit_torque(models_[i], torque, commands_[i]);
  CommandCounters& c = counters_[i];
  switch (result) {
    case CommandResult::kAccepted:
      ++c.accepted;
      break;
    case CommandResult::kSaturated:
      ++c.saturated;
      break;
    case CommandResult::kRefused:
      ++c.refused;
      break;
  }
  return result;
}

CommandResult World::set_wheel_speed(std::size_t i, double wl_radps, double wr_radps) {
  if (i >= size()) throw std::out_of_range("world: no robot " + std::to_string(i));
  if (!std::isfinite(wl_radps) || !std::isfinite(wr_radps)) {
    ++counters_[i].refused;
    return CommandResult::kRefused;
  }
  rates_[i] = {wl_radps, wr_radps};
  ++counters_[i].accepted;
  return CommandResult::kAccepted;
}

void World::add_disturbance(std::size_t i, const Disturbance& disturbance) {
  if (i >= size()) throw std::out_of_range("world: no robot " + std::to_string(i));
  disturbances_[i].push_back(disturbance);
}

void World::step(double dt) {
  const std::size_t n = size();
  if (mode_ == InputMode::kWheelSpeed) {
    for (std::size_t i = 0; i < n; ++i)
      step_wheel_speed(models_[i], states_[i], rates_[i].left_radps, rates_[i].right_radps, dt);
  } else {
    // In chunks, so the requests live on the stack (no allocation per step).
    constexpr std::size_t kChunk = 8;
    StepRequest requests[kChunk];
    for (std::size_t first = 0; first < n; first += kChunk) {
      const std::size_t count = std::min(kChunk, n - first);
      for (std::size_t j = 0; j < count; ++j) {
        const std::size_t i = first + j;
        const WheelTorque begin = profile_ == TorqueProfile::kLinear ? previous_[i] : commands_[i];
        requests[j] = {&models_[i], &states_[i], {begin, commands_[i]}, disturbances_[i]};
      }
      step_torque(std::span<const StepRequest>(requests, count), time_s_, dt);
    }
    previous_ = commands_;
  }
  time_s_ += dt;
}

World::Snapshot World::snapshot() const {
  return {states_, commands_, previous_, rates_, counters_, time_s_};
}

void World::restore(const Snapshot& s) {
  const std::size_t n = states_.size();
  if (s.states.size() != n || s.commands.size() != n || s.previous.size() != n ||
      s.rates.size() != n || s.counters.size() != n)
    throw std::invalid_argument("world: a snapshot of " + std::to_string(s.states.size()) +
                                " robots for a world of " + std::to_string(n));
  states_ = s.states;
  commands_ = s.commands;
  previous_ = s.previous;
  rates_ = s.rates;
  counters_ = s.counters;
  time_s_ = s.time_s;
}

}  // namespace echelon::sim
