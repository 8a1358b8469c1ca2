// A formation run: the lockstep loop that the DDS services distribute over processes, here in
// one process (echelon run --in-process), and what both write: trajectory rows and metrics.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "echelon/formation/agent.hpp"
#include "echelon/formation/footprint.hpp"
#include "echelon/formation/network.hpp"
#include "echelon/formation/supervisor.hpp"
#include "echelon/simulator/motor_driver.hpp"
#include "echelon/simulator/world.hpp"

namespace echelon::formation {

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
  std::vector<RobotSetup> robots;  // the simulator's order: the leader first, then by rank
  std::vector<AgentSpec> agents;   // same order and ids
  std::vector<Plan> plans;         // the schedule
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
};

// One row per robot per control tick: the state at tick k and the torque commanded at tick k
// (applied over [t_k, t_k+1]).
// TrajectoryRow::status of a robot whose command for the tick never arrived (DDS runs).
constexpr std::uint8_t kNoCommandStatus = 255;

struct TrajectoryRow {
  std::uint64_t tick = 0;
  double t_s = 0.0;
  std::uint32_t robot = 0;
  double x_m = 0, y_m = 0, phi_rad = 0, speed_mps = 0, yaw_rate_radps = 0;
  double wl_radps = 0, wr_radps = 0;
  double x_d_m = 0, y_d_m = 0, error_m = 0;  // desired pose and the true distance to it
  double tau_l_nm = 0, tau_r_nm = 0;
  std::uint8_t status = 0;
};

// What the simulator tells the agents about a robot (and the DDS state message carries).
control::RobotMeasurement measure(const sim::RobotModel& model, const sim::RobotState& state);

// Where a robot should be at tick k: the leader on its path, a follower on its virtual
// follower computed from the true state of its reference robot. false when it has no target.
bool desired_position(std::uint32_t robot, double t, const Plan* plan, std::uint32_t leader_id,
                      const control::ReferencePath* path, const StateLookup& states,
                      double& x_d, double& y_d);

// Runs the whole scenario in lockstep in this process. `progress` (may be empty) is called
// with the sim time now and then.
// `switched` (may be empty) hears of every robot's formation switch (Decision::switched).
// `events` (may be empty) hears of every loss, return, promotion and re-plan (supervisor.hpp).
using SwitchObserver =
    std::function<void(std::uint32_t robot, const Plan& plan, double t, const Decision& d)>;
using FleetObserver = std::function<void(const Supervisor::Event&)>;
std::vector<TrajectoryRow> run_in_process(const RunSpec& spec,
                                          const std::function<void(double)>& progress = {},
                                          const SwitchObserver& switched = {},
                                          const FleetObserver& events = {});

struct RobotMetrics {
  std::uint32_t robot = 0;
  bool leader = false;
  double rms_error_m = 0;         // whole run
  double rms_error_after_m = 0;   // from window_start_s
  double max_error_after_m = 0;
  double final_error_m = 0;
  double settling_time_s = 0;     // last time the error exceeded the threshold
  double control_effort = 0;      // integral of tau_l^2 + tau_r^2, N^2 m^2 s
  double energy_j = 0;            // integral of |tau_l wl| + |tau_r wr|
  double max_torque_nm = 0;       // largest |tau_l| or |tau_r| commanded
  std::uint64_t braking_ticks = 0;  // its agent braked (invalid or stale input)
  std::uint64_t silent_ticks = 0;   // no command from its agent arrived (status 255)
};

struct MetricsOptions {
  double window_start_s = 20.0;
  double settling_threshold_m = 0.1;
  double control_period_s = 0.02;
  Footprint footprint;
  double safety_clearance_m = 0.3;  // the smallest gap between two outlines that counts as safe
  double clearance_from_s = 20.0;   // the safety check's start (after the approach from the starts)
};

std::vector<RobotMetrics> compute_metrics(const std::vector<TrajectoryRow>& rows,
                                          std::uint32_t leader_id, const MetricsOptions& options);

// Smallest distance between two robots over the run (and when and who).
struct Closest {
  double distance_m = 0.0;
  double t_s = 0.0;
  std::uint32_t a = 0, b = 0;
};
// Between axle midpoints.
Closest closest_approach(const std::vector<TrajectoryRow>& rows, double from_s = 0.0);
// Between outlines (0 when they overlap: a collision).
Closest smallest_clearance(const std::vector<TrajectoryRow>& rows, const Footprint& footprint,
                           double from_s = 0.0);

}  // namespace echelon::formation
