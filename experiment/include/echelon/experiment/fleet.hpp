// The simulator's side of a lockstep tick, one object for the in-process runner and the DDS
// simulator service (so the two cannot drift apart): the world of robots, the plan schedule,
// and the tick arithmetic. Tick k is at t = k * period; the torques commanded at tick k are
// applied over [t_k, t_k+1] by step().
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "echelon/experiment/run.hpp"
#include "echelon/simulator/motor_driver.hpp"

namespace echelon::experiment {

class Fleet {
 public:
  explicit Fleet(const RunSpec& spec);

  std::size_t size() const { return world_.size(); }
  std::uint32_t id(std::size_t i) const { return ids_[i]; }
  std::uint64_t final_tick() const { return final_tick_; }
  double period_s() const { return period_s_; }
  double time(std::uint64_t k) const { return static_cast<double>(k) * period_s_; }

  // The schedule (the DDS simulator adds the plans the manager publishes at run time).
  std::vector<Plan>& plans() { return plans_; }
  const Plan* plan_at(std::uint64_t k) const { return formation::plan_at(plans_, time(k)); }

  const sim::World& world() const { return world_; }
  // What robot i senses of itself now.
  control::RobotMeasurement measurement(std::size_t i) const {
    return measure(world_.model(i), world_.state(i));
  }
  // Robot i's command for the coming period, through its motor drivers: applied as given, or,
  // with none (its agent silent or its command refused), zero torque and past the watchdog's
  // timeout the brake.
  void set_torque(std::size_t i, const control::WheelTorqueCommand& torque) {
    set_torque(i, sim::WheelTorque{torque.left_nm, torque.right_nm});
  }
  void set_torque(std::size_t i, const std::optional<sim::WheelTorque>& command) {
    world_.set_torque(i, drivers_[i].apply(command, world_.state(i), period_s_));
  }
  const sim::MotorDriver& driver(std::size_t i) const { return drivers_[i]; }
  // Integrates one control period (physics_substeps RK4 steps). With a radio channel
  // (network.radio), the channel first carries the samples of the tick stepped from (send()),
  // from where the robots are at that tick.
  void step();

  // The radio channel (network.radio): robot i sent its pose sample of the tick being stepped
  // from (its agent decided it); and what the channel delivered by the tick stepped to: each
  // arrival usable from that tick (empty without a channel, and at the first tick).
  bool has_channel() const { return channel_ != nullptr; }
  void send(std::size_t i) { sent_[i] = true; }
  const std::vector<Arrival>& arrivals() const { return arrivals_; }

  // Robot loss and failover (supervisor.hpp), at the start of tick k: a plan put in force
  // from this tick (already in plans()) when the live robots no longer match the plan. Each
  // robot's silence is its drivers' (sim time without a valid command), or, given
  // `silent_s` (robot order), that: a real-time simulator measures it on the wall clock.
  std::optional<Plan> supervise(std::uint64_t k, const std::vector<double>* silent_s = nullptr);
  std::vector<Supervisor::Event> take_events() { return supervisor_.take_events(); }
  bool lost(std::uint32_t id) const { return supervisor_.lost(id); }

  // The whole tick object at the start of tick `tick` (before supervise()): a simulator that
  // resumes from it goes on exactly as this one would have (services/common/checkpoint.hpp
  // writes it every tick).
  struct Checkpoint {
    std::uint64_t tick = 0;
    sim::World::Snapshot world;
    std::vector<sim::MotorDriver::State> drivers;
    Supervisor::State supervisor;
    std::vector<Plan> plans;
  };
  Checkpoint checkpoint(std::uint64_t tick) const;
  // Throws std::invalid_argument when it is of another fleet. A radio channel is not part of
  // it: it goes on from the tick restored with nothing in flight.
  void restore(const Checkpoint& c);

 private:
  static sim::World make_world(const RunSpec& spec);
  sim::World world_;
  std::vector<sim::MotorDriver> drivers_;
  std::vector<std::uint32_t> ids_;
  std::vector<Plan> plans_;
  double period_s_;
  int substeps_;
  std::uint64_t final_tick_;
  Supervisor supervisor_;
  std::map<std::uint32_t, double> silent_;  // supervise()'s inputs
  std::map<std::uint32_t, std::pair<double, double>> position_;
  std::unique_ptr<Channel> channel_;
  std::uint64_t tick_ = 0;        // the tick step() steps from
  std::uint32_t pose_every_ = 1;  // RadioSpec::pose_every_ticks
  std::vector<bool> sent_;
  std::vector<double> x_, y_;
  std::vector<Arrival> arrivals_;
};

}  // namespace echelon::experiment
