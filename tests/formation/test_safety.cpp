// The safety filter as physics: robots that their controllers drive into each other keep the
// clearance on the simulator (RK4, the motor limit), with and without delayed peer data; it
// leaves a command alone, bit for bit, when nobody is near; its search finds the nearest safe
// torque pair that an independent brute-force grid finds; the growth bound covers what any
// torque can do; braking is the deceleration it promises.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <limits>
#include <random>
#include <vector>

#include "../controllers/closed_loop.hpp"
#include "../sanitized.hpp"
#include "echelon/formation/footprint.hpp"
#include "echelon/formation/network.hpp"
#include "echelon/formation/safety.hpp"
#include "echelon/simulator/motor_driver.hpp"

namespace echelon::formation {
namespace {

const Footprint kTable1{2.0, 1.5};
constexpr double kDt = 0.02;
constexpr int kSub = 20;

SafetyParams enabled() {
  SafetyParams p;
  p.enabled = true;
  return p;
}

SafetyFilter make_filter(const SafetyParams& p = enabled()) {
  return SafetyFilter(p, test::velocity_loop_params(), kTable1, kDt);
}

sim::RobotState at(double x, double y, double heading) {
  sim::RobotState s;
  s.x0_m = x, s.y0_m = y, s.phi_rad = heading;
  return s;
}

// A go-to-goal law on the velocity loop: drive at `speed` toward the goal, whoever is there.
control::WheelTorqueCommand toward(const control::RobotMeasurement& own, double gx, double gy,
                                   double speed) {
  const double bearing = std::atan2(gy - own.y_m, gx - own.x_m);
  const double e = control::wrap_angle(bearing - own.heading_rad);
  const double dist = std::hypot(gx - own.x_m, gy - own.y_m);
  const double v = std::min(speed, 0.5 * dist) * std::max(0.0, std::cos(e));
  return control::velocity_loop(test::velocity_loop_params(), own, {v, 1.5 * e, 0.0, 0.0});
}

struct Crossing {
  double smallest_clearance_m = 1e9;
  int filtered_ticks = 0, fallback_ticks = 0;
  bool reached = false;  // every robot ended within 1 m of its goal
};

// N robots, each driven toward its goal; each filters its command against the others' states
// `age_ticks` old (as the pose topic delivers them), or not at all; with `commands`, each
// sample carries the torques its robot applied after it.
Crossing cross(const std::vector<sim::RobotState>& starts,
               const std::vector<std::pair<double, double>>& goals, bool filtered, int age_ticks,
               double duration_s, double speed = 1.0, bool commands = false) {
  const auto& m = test::robot();
  sim::World world(std::vector<sim::RobotModel>(starts.size(), m), starts, sim::InputMode::kTorque);
  const SafetyFilter filter = make_filter();
  struct Sample {
    std::vector<control::RobotMeasurement> states;
    std::vector<control::WheelTorqueCommand> torques;
  };
  std::deque<Sample> history;
  Crossing out;
  const int steps = static_cast<int>(duration_s / kDt);
  for (int k = 0; k <= steps; ++k) {
    std::vector<control::RobotMeasurement> now;
    for (std::size_t i = 0; i < world.size(); ++i) now.push_back(test::measure(world.state(i)));
    history.push_back({now, std::vector<control::WheelTorqueCommand>(world.size())});
    if (history.size() > static_cast<std::size_t>(age_ticks) + 1) history.pop_front();
    const auto& seen = history.front().states;
    const double age = static_cast<double>(history.size() - 1) * kDt;
    for (std::size_t i = 0; i < world.size(); ++i)
      for (std::size_t j = i + 1; j < world.size(); ++j)
        out.smallest_clearance_m =
            std::min(out.smallest_clearance_m,
                     footprint_clearance(kTable1, now[i].x_m, now[i].y_m, now[i].heading_rad,
                                         now[j].x_m, now[j].y_m, now[j].heading_rad));
    for (std::size_t i = 0; i < world.size(); ++i) {
      control::WheelTorqueCommand tq = toward(now[i], goals[i].first, goals[i].second, speed);
      if (filtered) {
        std::vector<SafetyPeer> peers;
        for (std::size_t j = 0; j < world.size(); ++j)
          if (j != i)
            peers.push_back(
                {static_cast<std::uint32_t>(j), seen[j], age,
                 commands && age > 0 ? std::optional(history.front().torques[j]) : std::nullopt});
        const SafetyResult r = filter.filter(now[i], tq, peers);
        tq = r.torque;
        out.filtered_ticks += r.filtered;
        out.fallback_ticks += r.fallback;
        EXPECT_LE(std::abs(tq.left_nm), m.max_torque_nm() + 1e-12);
        EXPECT_LE(std::abs(tq.right_nm), m.max_torque_nm() + 1e-12);
      }
      world.set_torque(i, {tq.left_nm, tq.right_nm});
      history.back().torques[i] = tq;
    }
    for (int s = 0; s < kSub; ++s) world.step(kDt / kSub);
  }
  out.reached = true;
  for (std::size_t i = 0; i < world.size(); ++i)
    out.reached = out.reached && std::hypot(world.state(i).x0_m - goals[i].first,
                                            world.state(i).y0_m - goals[i].second) < 1.0;
  return out;
}

TEST(SafetyFilter, LeavesTheCommandAloneWhenNobodyIsNear) {
  const SafetyFilter f = make_filter();
  const control::RobotMeasurement own{0, 0, 0, 1.0, 0.2};
  const control::WheelTorqueCommand nominal{1.2345678901, -0.98765432};
  // Column neighbours 3.5 m ahead and behind, a line neighbour 3.5 m to the side.
  const std::vector<SafetyPeer> peers = {{1, {3.5, 0, 0, 1.0, 0.2}, 0.02, {}},
                                         {2, {-3.5, 0, 0, 1.0, 0.2}, 0.02, {}},
                                         {3, {0, 3.5, 0, 1.0, 0.2}, 0.02, {}}};
  const SafetyResult r = f.filter(own, nominal, peers);
  EXPECT_FALSE(r.filtered);
  EXPECT_EQ(r.torque.left_nm, nominal.left_nm);  // bit for bit
  EXPECT_EQ(r.torque.right_nm, nominal.right_nm);
  SafetyParams off;
  const SafetyResult disabled =
      make_filter(off).filter(own, nominal, {{{1, {1.0, 0, 0, 0, 0}, 0, {}}}});
  EXPECT_FALSE(disabled.filtered);
  EXPECT_EQ(disabled.torque.left_nm, nominal.left_nm);
}

TEST(SafetyFilter, HeadOnRobotsStopShortOfEachOther) {
  const std::vector<sim::RobotState> starts = {at(0, 0, 0), at(12, 0.2, M_PI)};
  const std::vector<std::pair<double, double>> goals = {{12, 0.2}, {0, 0}};
  const Crossing without = cross(starts, goals, false, 1, 15.0);
  EXPECT_EQ(without.smallest_clearance_m, 0.0) << "the test must drive them into each other";
  const Crossing with = cross(starts, goals, true, 1, 15.0);
  EXPECT_GE(with.smallest_clearance_m, 0.3 - 1e-3);
  EXPECT_GT(with.filtered_ticks, 0);
}

TEST(SafetyFilter, ARobotDrivenIntoOneAtRestStopsAtTheClearance) {
  // Robot 1 parks (goal where it stands); robot 0 is sent through it at 1.5 m/s.
  const std::vector<sim::RobotState> starts = {at(0, 0, 0), at(8, 0, M_PI / 2)};
  const std::vector<std::pair<double, double>> goals = {{16, 0}, {8, 0}};
  const Crossing with = cross(starts, goals, true, 1, 15.0, 1.5);
  EXPECT_GE(with.smallest_clearance_m, 0.3 - 1e-3);
  EXPECT_LT(with.smallest_clearance_m, 0.6) << "it stops near the clearance, not far from it";
}

// Random crossings of five robots through a common centre, over seeds not used for tuning
// (the filter's parameters are physical: the clearance, the brakes, the motor limit).
void random_crossings(int age_ticks, int first_seed, int seeds, bool commands = false) {
  int contacts_without = 0, fallbacks = 0, fallback_ticks = 0, filtered_ticks = 0;
  double worst = 1e9;
  for (int seed = first_seed; seed < first_seed + seeds; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> angle(-M_PI, M_PI), radius(9.0, 12.0), jitter(-1.5, 1.5);
    std::vector<sim::RobotState> starts;
    std::vector<std::pair<double, double>> goals;
    while (starts.size() < 5) {
      const double a = angle(rng), r = radius(rng);
      const double x = r * std::cos(a), y = r * std::sin(a);
      bool apart = true;
      for (const auto& s : starts) apart = apart && std::hypot(s.x0_m - x, s.y0_m - y) > 4.0;
      if (!apart) continue;
      starts.push_back(at(x, y, a + M_PI));
      goals.emplace_back(-x + jitter(rng), -y + jitter(rng));
    }
    const Crossing without = cross(starts, goals, false, age_ticks, 25.0);
    contacts_without += without.smallest_clearance_m <= 0.0;
    const Crossing with = cross(starts, goals, true, age_ticks, 25.0, 1.0, commands);
    worst = std::min(worst, with.smallest_clearance_m);
    fallbacks += with.fallback_ticks > 0;
    fallback_ticks += with.fallback_ticks;
    filtered_ticks += with.filtered_ticks;
    EXPECT_GE(with.smallest_clearance_m, 0.3 - 1e-3) << "seed " << seed;
  }
  // Without the filter the same crossings touch: the test is not vacuous.
  EXPECT_GT(contacts_without, seeds / 2);
  std::printf(
      "age %d ticks%s: %d of %d seeds touch without the filter; with it the smallest gap is "
      "%.3f m; %d ticks filtered, %d of them below the clearance whatever the torque (in "
      "%d seeds)\n",
      age_ticks, commands ? ", commands known" : "", contacts_without, seeds, worst, filtered_ticks,
      fallback_ticks, fallbacks);
}

// Under the sanitizers, three seeds each (sanitized.hpp).
TEST(SafetyFilter, RandomCrossingsKeepTheClearance) {
  random_crossings(1, 1001, echelon::test::kSanitized ? 3 : 8);
}
TEST(SafetyFilter, RandomCrossingsKeepTheClearanceWithDelayedPoses) {
  random_crossings(5, 2001, echelon::test::kSanitized ? 3 : 5);
}
// The poses carry their robots' commands: a peer's first period is stepped, not bounded.
TEST(SafetyFilter, RandomCrossingsKeepTheClearanceWithCommandsKnown) {
  random_crossings(1, 3001, echelon::test::kSanitized ? 3 : 8, true);
  random_crossings(5, 4001, echelon::test::kSanitized ? 2 : 5, true);
}

// Robot 1 drives along y = 0 (turning at `yaw` rad/s) and dies at 2 s (its drivers coast it to
// their watchdog, then brake each wheel: a turning robot has its yaw braked first); robot 0
// drives along y = `lane`. Robot 0 filters against robot 1's last pose, older every tick.
struct Passing {
  double smallest_clearance_m = 1e9;
  double robot0_x_m = 0.0;  // where robot 0 is at the end
};
// With `unheard`, its last pose is lost: the last one heard is a period older, and its last
// command (both wheels at the limit) is not known.
Passing pass_a_dead_robot(double lane, bool commands, double yaw = 0.0, bool unheard = false) {
  const auto& m = test::robot();
  sim::World world({m, m}, {at(-6, lane, 0), at(0, 0, 0)}, sim::InputMode::kTorque);
  sim::MotorDriver driver(m, sim::WatchdogParams{});
  const SafetyFilter filter = make_filter();
  std::optional<SafetyPeer> heard;
  Passing out;
  for (int k = 0; k <= static_cast<int>(20.0 / kDt); ++k) {
    const auto own = test::measure(world.state(0)), peer = test::measure(world.state(1));
    out.smallest_clearance_m = std::min(
        out.smallest_clearance_m, footprint_clearance(kTable1, own.x_m, own.y_m, own.heading_rad,
                                                      peer.x_m, peer.y_m, peer.heading_rad));
    if (heard) heard->age_s += kDt;
    const auto tq = toward(own, 30.0, lane, 1.0);
    const SafetyResult r =
        filter.filter(own, tq, heard ? std::vector<SafetyPeer>{*heard} : std::vector<SafetyPeer>{});
    world.set_torque(0, {r.torque.left_nm, r.torque.right_nm});
    std::optional<sim::WheelTorque> command;
    if (k * kDt < 2.0) {
      const bool last = k + 1 >= static_cast<int>(std::lround(2.0 / kDt));
      auto c = control::velocity_loop(test::velocity_loop_params(), peer, {1.2, yaw, 0, 0});
      if (unheard && last) c = {5.0, 5.0};
      command = sim::WheelTorque{c.left_nm, c.right_nm};
      // Its pose of this tick, heard from the next one on (age one period then).
      if (!(unheard && last))
        heard = SafetyPeer{1, peer, 0.0, commands ? std::optional(c) : std::nullopt};
    }
    world.set_torque(1, driver.apply(command, world.state(1), kDt));
    for (int sub = 0; sub < kSub; ++sub) world.step(kDt / kSub);
  }
  out.robot0_x_m = world.state(0).x0_m;
  return out;
}

TEST(SafetyFilter, APeerThatDiesIsPassedOnceItsPathIsKnown) {
  // Beside where robot 1 stops, 0.42 m between the outlines: with its last command known its
  // path is stepped, and robot 0 goes past; bounded as any command until the watchdog, it is
  // grown by about a third of a metre and robot 0 waits behind it for good.
  const Passing known = pass_a_dead_robot(1.5 + 0.42, true);
  EXPECT_GE(known.smallest_clearance_m, 0.3 - 1e-3);
  EXPECT_GT(known.robot0_x_m, 8.0) << "robot 0 went past";
  const Passing bounded = pass_a_dead_robot(1.5 + 0.42, false);
  EXPECT_GE(bounded.smallest_clearance_m, 0.3 - 1e-3);
  EXPECT_LT(bounded.robot0_x_m, 2.0) << "held behind it";
  // Driven into its path instead (the lane through it), robot 0 still keeps the clearance.
  EXPECT_GE(pass_a_dead_robot(0.0, true).smallest_clearance_m, 0.3 - 1e-3);
  EXPECT_GE(pass_a_dead_robot(0.8, true).smallest_clearance_m, 0.3 - 1e-3);
  // Its last pose lost, its last command the motors' most: one unheard command is covered.
  EXPECT_GE(pass_a_dead_robot(0.8, true, 0.0, true).smallest_clearance_m, 0.3 - 1e-3);
  EXPECT_GE(pass_a_dead_robot(1.5 + 0.42, true, 0.4, true).smallest_clearance_m, 0.3 - 1e-3);
  for (double yaw : {-0.6, 0.3, 0.6}) {
    const Passing turning = pass_a_dead_robot(1.5 + 0.42, true, yaw);
    EXPECT_GE(turning.smallest_clearance_m, 0.3 - 1e-3) << "turning at " << yaw;
    EXPECT_GE(pass_a_dead_robot(0.8, true, yaw).smallest_clearance_m, 0.3 - 1e-3) << yaw;
  }
}

TEST(SafetyFilter, FindsTheNearestSafeTorquePairThatABruteForceGridFinds) {
  const SafetyFilter f = make_filter();
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> pos(2.6, 4.0), ang(-M_PI, M_PI), sp(0.3, 1.2),
      yaw(-0.3, 0.3), tq(-5.0, 5.0);
  int compared = 0;
  while (compared < 8) {
    const control::RobotMeasurement own{0, 0, 0, sp(rng), yaw(rng)};
    const double a = ang(rng) * 0.5, d = pos(rng);
    const std::vector<SafetyPeer> peers = {
        {1, {d * std::cos(a), d * std::sin(a), ang(rng), sp(rng) * 0.5, 0.0}, 0.02, {}}};
    const control::WheelTorqueCommand nominal{tq(rng), tq(rng)};
    const SafetyResult r = f.filter(own, nominal, peers);
    if (!r.filtered || r.fallback) continue;
    ++compared;
    EXPECT_GE(f.gap_after(own, r.torque, peers), 0.3 - 1e-9);
    // The grid: every pair 0.1 N m apart over the whole torque box.
    double best = 1e9;
    for (double l = -5.0; l <= 5.0 + 1e-9; l += 0.1)
      for (double rr = -5.0; rr <= 5.0 + 1e-9; rr += 0.1) {
        const double dist = std::hypot(l - nominal.left_nm, rr - nominal.right_nm);
        if (dist < best && f.gap_after(own, {l, rr}, peers) >= 0.3) best = dist;
      }
    // Within the grid's spacing of each other.
    EXPECT_LE(r.change_nm, best + 0.1) << "case " << compared;
    EXPECT_GE(r.change_nm, best - 0.1) << "the grid found nothing nearer: case " << compared;
  }
}

TEST(SafetyFilter, TheGrowthBoundCoversAnyTorqueOverTheWindow) {
  // A peer sampled `age` ago may have applied any torque within the limit since, and will this
  // tick: its braking path from where that leaves it (on the simulator) lies within the growth
  // bound of the path the filter computes from the sample: at every time, the actual axle
  // midpoint is within `along` of the assumed one along the assumed heading, and its offset
  // across that heading plus the heading difference times the outline's radius within `across`.
  const SafetyFilter f = make_filter();
  const auto& m = test::robot();
  const double radius = 0.5 * std::hypot(2.0, 1.5);
  const double decel = f.params().brake_decel_mps2;  // a live peer brakes as this robot does
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> sp(-0.5, 1.5), yaw(-0.8, 0.8), tq(-5.0, 5.0);
  double worst_along = 0.0, worst_across = 0.0;
  for (int trial = 0; trial < 400; ++trial) {
    const int age_ticks = trial % 6;  // windows of 20 to 120 ms
    const double window = (age_ticks + 1) * kDt;
    // A sample: a state reached on the simulator (speed and yaw rate consistent).
    sim::World world({m}, {at(0, 0, 0)}, sim::InputMode::kTorque);
    const double u0 = sp(rng), w0 = yaw(rng);
    for (int k = 0; k < 400; ++k) {
      const auto own = test::measure(world.state(0));
      const auto c = control::velocity_loop(test::velocity_loop_params(), own, {u0, w0, 0, 0});
      world.set_torque(0, {c.left_nm, c.right_nm});
      for (int s = 0; s < kSub; ++s) world.step(kDt / kSub);
    }
    const auto sample = test::measure(world.state(0));
    const auto predicted = predict(sample, age_ticks * kDt);
    const auto assumed = f.stopping_path(predicted, decel);
    // What it did instead: a random torque pair each tick (bang-bang half the time).
    const bool extreme = trial % 2;
    for (int k = 0; k <= age_ticks; ++k) {
      double l = tq(rng), r = tq(rng);
      if (extreme) l = std::copysign(5.0, l), r = std::copysign(5.0, r);
      world.set_torque(0, {l, r});
      for (int s = 0; s < kSub; ++s) world.step(kDt / kSub);
    }
    // Pose against pose at the same time (the actual path starts one period after "now"; a
    // path that has ended stays at rest), as the filter compares them.
    const auto actual = f.stopping_path(test::measure(world.state(0)), decel);
    double along = 0.0, across = 0.0;
    for (std::size_t k = 0; k < std::max(actual.size(), assumed.size() - 1); ++k) {
      const auto& p = actual[std::min(k, actual.size() - 1)];
      const auto& q = assumed[std::min(k + 1, assumed.size() - 1)];
      const double dx = p.x - q.x, dy = p.y - q.y, c = std::cos(q.phi), s = std::sin(q.phi);
      along = std::max(along, std::abs(dx * c + dy * s));
      across = std::max(across, std::abs(dy * c - dx * s) +
                                    std::abs(control::wrap_angle(p.phi - q.phi)) * radius);
    }
    const auto bound = f.growth(predicted, window);
    worst_along = std::max(worst_along, along / bound.along_m);
    worst_across = std::max(worst_across, across / bound.across_m);
    EXPECT_LE(along, bound.along_m) << "trial " << trial << ": u " << sample.speed_mps << ", w "
                                    << sample.yaw_rate_radps << ", window " << window;
    EXPECT_LE(across, bound.across_m) << "trial " << trial << ": u " << sample.speed_mps << ", w "
                                      << sample.yaw_rate_radps << ", window " << window;
  }
  std::printf("the growth bound: the worst case used %.0f %% of it along, %.0f %% across\n",
              100.0 * worst_along, 100.0 * worst_across);
}

TEST(SafetyFilter, AbsurdPeerDataGivesAFiniteCommandWithinTheLimit) {
  // What the inbound checks let through is bounded, but the filter does not rely on it.
  const SafetyFilter f = make_filter();
  const control::RobotMeasurement own{0, 0, 0, 0.8, 0.1};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::vector<SafetyPeer>> cases = {
      {{1, {2.5, 0, M_PI, 1e9, 1e9}, 0.02, {}}},
      {{1, {1e12, -1e12, 1e6, -1e6, 3.0}, 1e9, {}}},
      {{1, {nan, 0, 0, 0, 0}, 0.02, {}}, {2, {2.6, 0.5, 0, 0, 0}, -5.0, {}}},
  };
  for (const auto& peers : cases) {
    const SafetyResult r = f.filter(own, {4.0, 4.0}, peers);
    EXPECT_TRUE(std::isfinite(r.torque.left_nm) && std::isfinite(r.torque.right_nm));
    EXPECT_LE(std::abs(r.torque.left_nm), 5.0);
    EXPECT_LE(std::abs(r.torque.right_nm), 5.0);
  }
}

TEST(SafetyFilter, BrakingDeceleratesAtTheRateItPromises) {
  // On the simulator: from 1.2 m/s the brake policy stops the robot in u / a and u^2 / (2 a),
  // within the motor limit, without reversing.
  const auto& m = test::robot();
  sim::World world({m}, {at(0, 0, 0)}, sim::InputMode::kTorque);
  // Bring it to speed first.
  for (int k = 0; k < 300; ++k) {
    const auto own = test::measure(world.state(0));
    const auto tq = control::velocity_loop(test::velocity_loop_params(), own, {1.2, 0, 0, 0});
    world.set_torque(0, {tq.left_nm, tq.right_nm});
    for (int s = 0; s < kSub; ++s) world.step(kDt / kSub);
  }
  const SafetyFilter f = make_filter();
  const auto start = test::measure(world.state(0));
  ASSERT_NEAR(start.speed_mps, 1.2, 1e-3);
  double t = 0.0, min_speed = 1e9;
  control::RobotMeasurement now = start;
  while (now.speed_mps > 1e-3 && t < 5.0) {
    const auto tq = f.brake(now);
    EXPECT_LE(std::abs(tq.left_nm), m.max_torque_nm());
    world.set_torque(0, {tq.left_nm, tq.right_nm});
    for (int s = 0; s < kSub; ++s) world.step(kDt / kSub);
    now = test::measure(world.state(0));
    min_speed = std::min(min_speed, now.speed_mps);
    t += kDt;
  }
  EXPECT_NEAR(t, 1.2 / 1.5, 2 * kDt);
  EXPECT_NEAR(now.x_m - start.x_m, 1.2 * 1.2 / (2 * 1.5), 0.03);
  EXPECT_GE(min_speed, -1e-3);
}

}  // namespace
}  // namespace echelon::formation
