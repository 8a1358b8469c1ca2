// A formation run: the lockstep loop that the DDS services distribute over processes, here in
// one process (echelon run --in-process), and what both write: trajectory rows and metrics.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "echelon/experiment/metrics.hpp"
#include "echelon/formation/agent.hpp"
#include "echelon/formation/footprint.hpp"
#include "echelon/formation/network.hpp"
#include "echelon/formation/supervisor.hpp"
#include "echelon/simulator/motor_driver.hpp"
#include "echelon/simulator/world.hpp"

namespace echelon::experiment {

// The agents and their formation, from the formation core.
using formation::AgentSpec;
using formation::Assignment;
using formation::Channel;
using formation::ChannelFactory;
using formation::Decision;
using formation::leader_reference;
using formation::NetworkSpec;
using formation::PeerView;
using formation::place;
using formation::Plan;
using formation::plan_at;
using formation::RadioSpec;
using formation::RobotAgent;
using formation::Safety;
using formation::Shape;
using formation::StateLookup;
using formation::Supervisor;
using formation::SupervisorParams;

struct RobotSetup {
  std::uint32_t id = 0;
  sim::RobotModel model{sim::RobotParams::table1()};
  sim::RobotState initial;
  std::vector<sim::Disturbance> disturbances;
  sim::WatchdogParams watchdog;  // its motor drivers when commands stop (robot model file)
};

// A robot's agent silent over [from_s, to_s): it sends nothing (a crashed or hung process, for
// fault experiments: in process, and by the robot service over DDS).
struct SilentAgent {
  std::uint32_t robot = 0;
  double from_s = 0.0;
  double to_s = std::numeric_limits<double>::infinity();
  bool at(double t) const { return t >= from_s && t < to_s; }
};

struct RunSpec {
  std::vector<RobotSetup> robots;       // the simulator's order: the leader first, then by rank
  std::vector<AgentSpec> agents;        // same order and ids
  std::vector<Plan> plans;              // the schedule
  std::map<std::string, Shape> shapes;  // what the supervisor re-plans with
  SupervisorParams supervisor;
  std::vector<SilentAgent> silent;
  std::uint32_t leader_id = 0;
  std::shared_ptr<const control::ReferencePath> path;
  double duration_s = 0.0;
  double control_period_s = 0.02;
  int physics_substeps = 20;  // integration step = control_period / substeps
  sim::TorqueProfile torque_profile = sim::TorqueProfile::kHeld;
  NetworkSpec network;  // robot-to-robot links (perfect when empty)
  // Makes the radio channel when network.radio is set (the scenario loader gives ns-3's).
  ChannelFactory make_channel;

  // The run's last tick: ticks 0 .. final_tick(), the last at t = duration_s.
  std::uint64_t final_tick() const {
    return static_cast<std::uint64_t>(std::llround(duration_s / control_period_s));
  }
};

// What the simulator tells the agents about a robot (and the DDS state message carries).
control::RobotMeasurement measure(const sim::RobotModel& model, const sim::RobotState& state);

// Where a robot should be at tick k: the leader on its path, a follower on its virtual
// follower computed from the true state of its reference robot. false when it has no target.
bool desired_position(std::uint32_t robot, double t, const Plan* plan, std::uint32_t leader_id,
                      const control::ReferencePath* path, const StateLookup& states, double& x_d,
                      double& y_d);

// Runs the whole scenario in lockstep in this process. `progress` (may be empty) is called
// with the sim time now and then.
// `switched` (may be empty) hears of every robot's formation switch (Decision::switched).
// `events` (may be empty) hears of every loss, return, promotion and re-plan (supervisor.hpp).
using SwitchObserver =
    std::function<void(std::uint32_t robot, const Plan& plan, double t, const Decision& d)>;
using FleetObserver = std::function<void(const Supervisor::Event&)>;
// `arrivals` (may be empty) hears of the radio channel's arrivals of every tick (network.radio).
using ArrivalObserver = std::function<void(const std::vector<Arrival>&)>;
std::vector<TrajectoryRow> run_in_process(const RunSpec& spec,
                                          const std::function<void(double)>& progress = {},
                                          const SwitchObserver& switched = {},
                                          const FleetObserver& events = {},
                                          const ArrivalObserver& arrivals = {});

}  // namespace echelon::experiment
