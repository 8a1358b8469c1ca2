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

namespace {

bool same(const StepCoefficients& a, const StepCoefficients& b) {
  return a.half_r == b.half_r && a.r_over_2b == b.r_over_2b && a.inv_r == b.inv_r &&
         a.b_over_r == b.b_over_r && a.inv_mass_u == b.inv_mass_u &&
         a.inv_inertia_w == b.inv_inertia_w && a.mcd == b.mcd && a.b == b.b && a.d == b.d &&
         a.viscous == b.viscous;
}

bool pushes(std::span<const Disturbance> disturbances, double t) {
  const Wrench w = total_wrench(disturbances, t);
  return w.fx_n != 0.0 || w.fy_n != 0.0 || w.mz_nm != 0.0;
}

}  // namespace

World::World(std::vector<RobotModel> models, std::vector<RobotState> initial, InputMode mode,
             TorqueProfile profile, SinCos sincos)
    : models_(std::move(models)),
      states_(std::move(initial)),
      mode_(mode),
      profile_(profile),
      sincos_(sincos) {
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
  arrays_.resize(7 * n);
  copy_states_to_arrays();
  for (const RobotModel& m : models_) coefficients_.push_back(m.coefficients());
  if (std::all_of(coefficients_.begin(), coefficients_.end(),
                  [&](const StepCoefficients& k) { return same(k, coefficients_.front()); }))
    coefficients_.resize(std::min<std::size_t>(n, 1));
}

StateArrays World::arrays() {
  double* a = arrays_.data();
  const std::size_t n = size();
  return {a, a + n, a + 2 * n, a + 3 * n, a + 4 * n, a + 5 * n, a + 6 * n};
}

void World::copy_states_to_arrays() {
  const StateArrays a = arrays();
  for (std::size_t i = 0; i < size(); ++i) a.set(i, states_[i]);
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
  if (disturbances_[i].empty())
    disturbed_.insert(std::lower_bound(disturbed_.begin(), disturbed_.end(), i), i);
  disturbances_[i].push_back(disturbance);
}

void World::step(double dt) {
  const std::size_t n = size();
  if (mode_ == InputMode::kWheelSpeed) {
    for (std::size_t i = 0; i < n; ++i)
      step_wheel_speed(models_[i], states_[i], rates_[i].left_radps, rates_[i].right_radps, dt);
  } else {
    const bool linear = profile_ == TorqueProfile::kLinear;
    const std::vector<WheelTorque>& begin = linear ? previous_ : commands_;
    // Robots pushed at any of the step's stage times: saved now, stepped again below.
    redo_.clear();
    for (const std::size_t i : disturbed_)
      if (pushes(disturbances_[i], time_s_) || pushes(disturbances_[i], time_s_ + 0.5 * dt) ||
          pushes(disturbances_[i], time_s_ + dt))
        redo_.push_back({i, states_[i]});
    const StateArrays a = arrays();
    step_torque_undisturbed(
        coefficients_, states_, a, begin,
        linear ? std::span<const WheelTorque>(commands_) : std::span<const WheelTorque>(), dt,
        sincos_);
    for (const Redo& r : redo_) {
      states_[r.robot] = r.before;
      step_torque(models_[r.robot], states_[r.robot], {begin[r.robot], commands_[r.robot]},
                  disturbances_[r.robot], time_s_, dt, sincos_);
      a.set(r.robot, states_[r.robot]);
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
  copy_states_to_arrays();
  commands_ = s.commands;
  previous_ = s.previous;
  rates_ = s.rates;
  counters_ = s.counters;
  time_s_ = s.time_s;
}

}  // namespace echelon::sim
