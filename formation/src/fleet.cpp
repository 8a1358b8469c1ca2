#include "echelon/formation/fleet.hpp"

#include <cmath>

namespace echelon::formation {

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
      final_tick_(static_cast<std::uint64_t>(std::llround(spec.duration_s / spec.control_period_s))) {
  for (const auto& r : spec.robots) {
    ids_.push_back(r.id);
    drivers_.emplace_back(r.model, r.watchdog);
  }
}

void Fleet::step() {
  const double h = period_s_ / substeps_;
  for (int j = 0; j < substeps_; ++j) world_.step(h);
}

}  // namespace echelon::formation
