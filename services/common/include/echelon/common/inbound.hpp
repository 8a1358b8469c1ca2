// Checks on every sample a service takes from the domain, before anything in it is used. A
// peer can send what no honest one would (a bug, a version mismatch, a forger until DDS
// Security is on): values that are not finite numbers or beyond what the fleet can mean,
// robots and ticks the run does not have. A sample with a problem is dropped and counted,
// never applied (a torque still answers its tick: the robot gets no command). The fuzz target
// tests/fuzz/fuzz_samples.cpp feeds these with arbitrary serialized samples.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "echelon.h"
#include "echelon/common/scenario.hpp"

namespace echelon::inbound {

// What a sample is checked against: the run's robots, its last tick, each robot's motor limit.
struct Bounds {
  std::vector<std::uint32_t> robots;
  std::uint64_t final_tick = 0;
  std::map<std::uint32_t, double> max_torque_nm;  // per robot
  static Bounds of(const Scenario& sc);
  bool has(std::uint32_t id) const;
};

// Why the sample must not be used, or nullopt.
std::optional<std::string> check(const msg::WheelTorque& m, const Bounds& b);
std::optional<std::string> check(const msg::RobotPose& m, const Bounds& b);
std::optional<std::string> check(const msg::FormationPlan& m, const Bounds& b);
std::optional<std::string> check(const msg::WorldState& m, const Bounds& b);
std::optional<std::string> check(const msg::LinkStatus& m, const Bounds& b);

// One-way latency in ms from a sample's send stamp, without overflow whatever the stamp says
// (NaN when it cannot be a time of this run: more than a day away).
double latency_ms(std::int64_t now_ns, std::int64_t sent_ns);

// Refused samples of one service, per topic: the first of each topic is logged with its reason,
// then every 1000th; the totals are logged at the end of the run. Thread-safe (listeners).
class Refusals {
 public:
  explicit Refusals(std::string who) : who_(std::move(who)) {}
  void add(const std::string& topic, const std::string& why);
  std::uint64_t total() const;
  void log_totals() const;

 private:
  std::string who_;
  mutable std::mutex mutex_;
  std::map<std::string, std::uint64_t> count_;
};

}  // namespace echelon::inbound
