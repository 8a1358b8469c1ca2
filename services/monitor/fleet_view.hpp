// What the monitor's page shows, kept from what the monitor hears on the bus: each robot's state
// and command, the plans, the links as their receiving robots measured them; rendered as one
// JSON snapshot the page draws. No DDS here (the monitor's service turns samples into these
// structs), so that tests can drive it.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "echelon/controllers/paths.hpp"
#include "echelon/experiment/metrics.hpp"
#include "echelon/formation/footprint.hpp"
#include "echelon/formation/plan.hpp"

namespace echelon::monitor {

using Clock = std::chrono::steady_clock;

struct RobotSample {
  std::uint32_t id = 0;
  double x = 0, y = 0, phi = 0, speed = 0, yaw_rate = 0;
};

// A robot's command of one tick, as its agent published it.
struct Command {
  std::uint32_t id = 0;
  int role = 2;  // 0 leader, 1 follower, 2 unassigned
  std::uint32_t reference = 0;
  int status = 0;    // 0 ok, 1-2 braking, 255 no command
  double error = 0;  // as the robot sees it, m
  std::uint32_t epoch = 0;
  int safety = 0;
};

struct Link {
  std::uint32_t from = 0, to = 0;
  std::string model;
  double configured_delay_ms = 0, configured_loss = 0;
  double median_latency_ms = 0, p99_latency_ms = 0, loss = 0;
};

class FleetView {
 public:
  // `leader_id` and `path` (may be null) place the leader's desired position, as the scenario
  // says; without them only the followers' are drawn.
  FleetView(formation::Footprint footprint, std::uint32_t leader_id,
            std::shared_ptr<const control::ReferencePath> path);

  void world(std::uint64_t tick, double t, std::uint32_t plan_epoch,
             const std::vector<RobotSample>& robots);
  void command(const Command& c, Clock::time_point now);
  void plan(const formation::Plan& p);
  void link(const Link& l);

  // The snapshot the page draws (robots with their desired positions, the plan in force, the
  // known shapes of the plans so far, the links); `alive` from commands heard within 2 s.
  std::string json(Clock::time_point now) const;
  std::uint64_t tick() const { return tick_; }

 private:
  formation::Footprint footprint_;
  std::uint32_t leader_id_;
  std::shared_ptr<const control::ReferencePath> path_;
  std::uint64_t tick_ = 0;
  double t_ = 0;
  std::uint32_t epoch_ = 0;
  bool seen_ = false;
  std::vector<RobotSample> robots_;
  struct Heard {
    Command command;
    Clock::time_point at;
  };
  std::map<std::uint32_t, Heard> commands_;
  std::vector<formation::Plan> plans_;
  std::map<std::pair<std::uint32_t, std::uint32_t>, Link> links_;
};

// A finished run's frames for the replay page, from its results folder (trajectory.csv and the
// resolved scenario.yaml): one frame per `every_s` of sim time. Throws InputError naming the
// file.
std::string replay_json(const std::string& results_dir, double every_s);

}  // namespace echelon::monitor
