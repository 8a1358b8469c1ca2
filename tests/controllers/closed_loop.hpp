// A small closed loop for the controller tests: one leader driven by a path (or prescribed
// wheel speeds) and one follower driven by a controller, on the simulator, in lockstep at
// 50 Hz with 1 ms physics. No middleware.
#pragma once

#include <functional>
#include <random>
#include <vector>

#include "echelon/controllers/baselines.hpp"
#include "echelon/controllers/follower.hpp"
#include "echelon/controllers/tracking.hpp"
#include "echelon/simulator/world.hpp"

namespace echelon::test {

inline const sim::RobotModel& robot() {
  static const sim::RobotModel m(sim::RobotParams::table1());
  return m;
}

inline control::RobotMeasurement measure(const sim::RobotState& s) {
  return {s.x0_m, s.y0_m, s.phi_rad, sim::forward_speed(robot(), s), sim::yaw_rate(robot(), s)};
}

inline control::VelocityLoopParams velocity_loop_params() {
  const auto& k = robot().reduced();
  return {k.mass_u, k.inertia_w, k.mcd, robot().r(), robot().b(), robot().max_torque_nm(),
          4.0,      4.0};
}

inline control::FollowerParams follower_params() {
  return {5.0, 0.5, 20.0, 20.0, {0.1, 0.05, true, 2.0, 0.05}};
}

inline control::TrackerParams tracker_params() {
  return {1.0, 2.0, 3.0, 0.1, velocity_loop_params()};
}

inline std::string rules_dir() { return std::string(ECHELON_CONFIG_DIR) + "/rules"; }

struct Sample {
  double t, error_m, tau_l, tau_r;
  control::RobotMeasurement leader, follower;
};

// The follower's controller: (own, leader as received, dt) -> torques.
using FollowerLaw = std::function<control::WheelTorqueCommand(
    const control::RobotMeasurement&, const control::RobotMeasurement&, double)>;

struct LoopSetup {
  control::ReferencePath path;
  control::FormationOffset offset;
  sim::RobotState follower_start;
  double duration_s = 40.0;
  double noise_position_m = 0.0;  // Gaussian noise on the leader data the follower receives
  double noise_heading_rad = 0.0;
  double noise_speed_mps = 0.0;
  unsigned seed = 1;
  double leader_offset_m = 0.0;  // the leader starts this far to the left of the path
};

// Runs the loop; error_m is the true distance between the follower's p0 and its virtual
// follower (computed from the noiseless leader state).
inline std::vector<Sample> run(const LoopSetup& setup, const FollowerLaw& law) {
  const auto& m = robot();
  sim::RobotState leader0;
  const auto start = setup.path.sample(0.0);
  leader0.x0_m = start.x_m;
  leader0.y0_m = start.y_m;
  leader0.phi_rad = start.heading_rad;
  leader0.x0_m -= setup.leader_offset_m * std::sin(start.heading_rad);
  leader0.y0_m += setup.leader_offset_m * std::cos(start.heading_rad);
  sim::World world({m, m}, {leader0, setup.follower_start}, sim::InputMode::kTorque);
  const control::PathTracker tracker(tracker_params());
  std::mt19937_64 rng(setup.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  constexpr double kDt = 0.02;
  constexpr int kSub = 20;
  std::vector<Sample> out;
  const int steps = static_cast<int>(setup.duration_s / kDt);
  for (int k = 0; k <= steps; ++k) {
    const double t = k * kDt;
    const auto leader = measure(world.state(0));
    const auto follower = measure(world.state(1));
    auto received = leader;
    received.x_m += setup.noise_position_m * gauss(rng);
    received.y_m += setup.noise_position_m * gauss(rng);
    received.heading_rad += setup.noise_heading_rad * gauss(rng);
    received.speed_mps += setup.noise_speed_mps * gauss(rng);
    const auto lead_cmd = tracker.update(leader, setup.path.sample(t));
    const auto cmd = law(follower, received, kDt);
    const auto vf = control::virtual_follower(leader, setup.offset, 0.05);
    out.push_back({t, std::hypot(vf.x_m - follower.x_m, vf.y_m - follower.y_m), cmd.left_nm,
                   cmd.right_nm, leader, follower});
    world.set_torque(0, {lead_cmd.torque.left_nm, lead_cmd.torque.right_nm});
    world.set_torque(1, {cmd.left_nm, cmd.right_nm});
    for (int j = 0; j < kSub; ++j) world.step(kDt / kSub);
  }
  return out;
}

inline FollowerLaw fuzzy_follower(control::FormationOffset offset,
                                  control::FollowerParams params = follower_params()) {
  auto c = std::make_shared<control::FollowerController>(params,
                                                         control::FollowerRules::load(rules_dir()));
  return [c, offset](const auto& own, const auto& ref, double dt) {
    return c->update(own, ref, 0.0, offset, dt).torque;
  };
}

// Time after which the error stays below `threshold` (0 if it always was).
inline double settling_time(const std::vector<Sample>& s, double threshold) {
  double t = 0.0;
  for (const auto& x : s)
    if (x.error_m > threshold) t = x.t;
  return t;
}

inline double rms_after(const std::vector<Sample>& s, double t0) {
  double sum = 0.0;
  int n = 0;
  for (const auto& x : s)
    if (x.t >= t0) sum += x.error_m * x.error_m, ++n;
  return n ? std::sqrt(sum / n) : 0.0;
}

// A random pose within `radius` of the desired one, random heading.
inline sim::RobotState random_start(std::mt19937_64& rng, double x, double y, double radius) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = radius * std::sqrt(u(rng)), a = 2.0 * M_PI * u(rng);
  sim::RobotState s;
  s.x0_m = x + r * std::cos(a);
  s.y0_m = y + r * std::sin(a);
  s.phi_rad = M_PI * (2.0 * u(rng) - 1.0);
  return s;
}

inline control::ReferencePath circle_path(double radius, double speed) {
  control::GeometrySpec g;
  g.kind = control::GeometrySpec::Kind::kCircle;
  g.radius_m = radius;
  return control::ReferencePath(g, {{{0.0, 0.0}, {2.0, speed}}});
}

inline control::ReferencePath line_path(double speed, double length = 200.0) {
  control::GeometrySpec g;
  g.length_m = length;
  return control::ReferencePath(g, {{{0.0, 0.0}, {2.0, speed}}});
}

}  // namespace echelon::test
