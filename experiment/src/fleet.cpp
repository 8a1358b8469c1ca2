#include "echelon/experiment/fleet.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace echelon::experiment {

sim::World Fleet::make_world(const RunSpec& spec) {
  std::vector<sim::RobotModel> models;
  std::vector<sim::RobotState> initial;
  for (const auto& r : spec.robots) {
    models.push_back(r.model);
    initial.push_back(r.initial);
  }
  sim::World world(models, initial, sim::InputMode::kTorque, spec.torque_profile);
  for (std::size_t i = 0; i < spec.robots.size(); ++i)
    for (const auto& d : spec.robots[i].disturbances) world.add_disturbance(i, d);
  return world;
}

Fleet::Fleet(const RunSpec& spec)
    : world_(make_world(spec)),
      plans_(spec.plans),
      period_s_(spec.control_period_s),
      substeps_(spec.physics_substeps),
      final_tick_(spec.final_tick()),
      supervisor_(
          spec.supervisor, spec.shapes,
          [&] {
            std::vector<std::uint32_t> ranks;
            for (const auto& r : spec.robots) ranks.push_back(r.id);
            return ranks;
          }(),
          spec.path) {
  for (const auto& r : spec.robots) {
    ids_.push_back(r.id);
    drivers_.emplace_back(r.model, r.watchdog);
  }
  if (spec.network.radio) {
    if (!spec.make_channel)
      throw std::invalid_argument(
          "fleet: network.radio is set but no channel can be made "
          "(RunSpec::make_channel is empty)");
    channel_ = spec.make_channel(*spec.network.radio, ids_, spec.network.seed, period_s_);
    pose_every_ = spec.network.radio->pose_every_ticks;
    sent_.assign(ids_.size(), false);
    x_.resize(ids_.size());
    y_.resize(ids_.size());
  }
}

std::optional<Plan> Fleet::supervise(std::uint64_t k, const std::vector<double>* silent_s) {
  // Members, refilled in place: no allocation per tick after the first.
  for (std::size_t i = 0; i < size(); ++i) {
    silent_[ids_[i]] = silent_s ? (*silent_s)[i] : drivers_[i].silent_s();
    position_[ids_[i]] = {world_.state(i).x0_m, world_.state(i).y0_m};
  }
  auto plan = supervisor_.observe(time(k), silent_, position_, plans_);
  if (plan) plans_.push_back(*plan);
  return plan;
}

Fleet::Checkpoint Fleet::checkpoint(std::uint64_t tick) const {
  Checkpoint c{tick, world_.snapshot(), {}, supervisor_.state(), plans_};
  for (const auto& d : drivers_) c.drivers.push_back(d.state());
  return c;
}

void Fleet::restore(const Checkpoint& c) {
  if (c.drivers.size() != drivers_.size())
    throw std::invalid_argument("fleet: a checkpoint of " + std::to_string(c.drivers.size()) +
                                " robots for a fleet of " + std::to_string(drivers_.size()));
  world_.restore(c.world);
  for (std::size_t i = 0; i < drivers_.size(); ++i) drivers_[i].restore(c.drivers[i]);
  supervisor_.restore(c.supervisor);
  plans_ = c.plans;
  tick_ = c.tick;
  arrivals_.clear();
}

void Fleet::step() {
  if (channel_) {
    for (std::size_t i = 0; i < size(); ++i) {
      x_[i] = world_.state(i).x0_m;
      y_[i] = world_.state(i).y0_m;
      sent_[i] = sent_[i] && on_air(pose_every_, ids_[i], tick_);
    }
    arrivals_ = channel_->step(tick_, x_, y_, sent_);
    sent_.assign(sent_.size(), false);
  }
  ++tick_;
  const double h = period_s_ / substeps_;
  for (int j = 0; j < substeps_; ++j) world_.step(h);
}

}  // namespace echelon::experiment
