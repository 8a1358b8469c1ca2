// The paper's follower controller: signs, symmetry, robustness, and closed-loop convergence on
// the simulator (seeded random starts). Thresholds are stated in docs/controller-design.md.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "alloc_counter.hpp"
#include "closed_loop.hpp"

namespace echelon::control {
namespace {

using test::follower_params;
using test::rules_dir;

FollowerController make() { return {follower_params(), FollowerRules::load(rules_dir())}; }

// A leader at rest at (x, y) heading 0, the follower at the origin heading 0, offset zero:
// the virtual follower is the leader's point itself.
FollowerCommand one_update(double x, double y, double heading = 0.0) {
  FollowerController c = make();
  const RobotMeasurement own{0, 0, heading, 0, 0};
  const RobotMeasurement leader{x, y, 0, 0, 0};
  c.update(own, leader, 0.0, {0.0, 0.0}, 0.02);  // primes the derivatives
  return c.update(own, leader, 0.0, {0.0, 0.0}, 0.02);
}

TEST(Follower, TargetAheadAccelerates) {
  const auto cmd = one_update(2.0, 0.0);
  EXPECT_GT(cmd.diagnostics.plan.l_e, 0.0);
  EXPECT_GT(cmd.torque.left_nm + cmd.torque.right_nm, 0.5);
  EXPECT_NEAR(cmd.torque.left_nm, cmd.torque.right_nm, 1e-12);  // straight ahead: no steering
}

TEST(Follower, TargetBehindBrakesOrBacksUp) {
  const auto cmd = one_update(-2.0, 0.0);
  EXPECT_LT(cmd.torque.left_nm + cmd.torque.right_nm, -0.5);
}

TEST(Follower, PositiveHeadingErrorTurnsCounterClockwise) {
  const auto cmd = one_update(2.0, 2.0);
  EXPECT_GT(cmd.diagnostics.plan.e_theta, 0.1);
  EXPECT_GT(cmd.torque.right_nm, cmd.torque.left_nm);
  // And the robot does turn counter-clockwise on the simulator.
  sim::World world({test::robot()}, {sim::RobotState{}}, sim::InputMode::kTorque);
  FollowerController c = make();
  for (int k = 0; k < 50; ++k) {
    const auto t = c.update(test::measure(world.state(0)), {2, 2, 0, 0, 0}, 0.0, {0, 0}, 0.02);
    world.set_torque(0, {t.torque.left_nm, t.torque.right_nm});
    for (int j = 0; j < 20; ++j) world.step(0.001);
  }
  EXPECT_GT(world.state(0).phi_rad, 0.05);
}

TEST(Follower, MirroredSituationGivesMirroredTorques) {
  const auto a = one_update(1.5, 1.0, 0.2);
  const auto b = one_update(1.5, -1.0, -0.2);
  EXPECT_NEAR(a.torque.left_nm, b.torque.right_nm, 1e-12);
  EXPECT_NEAR(a.torque.right_nm, b.torque.left_nm, 1e-12);
}

TEST(Follower, NonFiniteInputBrakesAndIsFlagged) {
  FollowerController c = make();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const RobotMeasurement moving{0, 0, 0, 1.0, 0.2};
  const auto cmd = c.update(moving, {nan, 0, 0, 0, 0}, 0.0, {3.5, M_PI}, 0.02);
  EXPECT_EQ(cmd.status, CommandStatus::kBrakingInvalidInput);
  EXPECT_TRUE(std::isfinite(cmd.torque.left_nm) && std::isfinite(cmd.torque.right_nm));
  // Braking opposes the motion: forward speed -> negative torque sum; left turn -> tau_r < tau_l.
  EXPECT_LT(cmd.torque.left_nm + cmd.torque.right_nm, 0.0);
  EXPECT_LT(cmd.torque.right_nm, cmd.torque.left_nm);
  const auto bad_dt = c.update(moving, {5, 0, 0, 0, 0}, 0.0, {3.5, M_PI}, 0.0);
  EXPECT_EQ(bad_dt.status, CommandStatus::kBrakingInvalidInput);
  const auto own_nan = c.update({nan, 0, 0, nan, 0}, {5, 0, 0, 0, 0}, 0.0, {3.5, M_PI}, 0.02);
  EXPECT_EQ(own_nan.status, CommandStatus::kBrakingInvalidInput);
  EXPECT_TRUE(std::isfinite(own_nan.torque.left_nm) && std::isfinite(own_nan.torque.right_nm));
}

TEST(Follower, StaleReferenceBrakesAndIsFlagged) {
  FollowerController c = make();
  const auto cmd = c.update({0, 0, 0, 0.5, 0}, {5, 0, 0, 0, 0}, 0.6, {3.5, M_PI}, 0.02);
  EXPECT_EQ(cmd.status, CommandStatus::kBrakingStaleInput);
  EXPECT_LT(cmd.torque.left_nm + cmd.torque.right_nm, 0.0);
}

TEST(Follower, UpdateNeverAllocates) {
  FollowerController c = make();
  RobotMeasurement own{0, 0, 0, 0, 0};
  const auto before = test::allocation_count();
  double sum = 0.0;
  for (int k = 0; k < 1000; ++k) {
    own.x_m = 0.001 * k;
    const auto cmd = c.update(own, {5, 1, 0.1, 0.5, 0.05}, 0.0, {3.5, M_PI}, 0.02);
    sum += cmd.torque.left_nm;
  }
  EXPECT_EQ(test::allocation_count(), before);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(Follower, RejectsInvalidParametersNamingThem) {
  auto p = follower_params();
  p.max_torque_nm = 0.0;
  p.planner.derivative_time_constant_s = -1.0;
  try {
    FollowerController c(p, FollowerRules::load(rules_dir()));
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("max_torque_nm"), std::string::npos);
    EXPECT_NE(m.find("derivative_time_constant_s"), std::string::npos);
  }
}

// Closed loop from 20 seeded random starts within 3 m of the desired pose, heading anywhere.
struct Convergence {
  double worst_settling_s = 0.0;  // last time the error exceeded 0.1 m
  double worst_rms_m = 0.0;       // from 25 s to the end
  double worst_torque_nm = 0.0;
};

Convergence converge(const ReferencePath& path, FormationOffset offset, double duration,
                     test::LoopSetup base = {test::line_path(0.5), {}, {}, 0, 0, 0, 0, 1}) {
  Convergence c;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    test::LoopSetup setup = base;
    setup.path = path;
    setup.offset = offset;
    setup.duration_s = duration;
    setup.seed = seed;
    const auto start = path.sample(0.0);
    const auto vf = virtual_follower({start.x_m, start.y_m, start.heading_rad, 0, 0}, offset, 0.05);
    setup.follower_start = test::random_start(rng, vf.x_m, vf.y_m, 3.0);
    const auto run = test::run(setup, test::fuzzy_follower(offset));
    c.worst_settling_s = std::max(c.worst_settling_s, test::settling_time(run, 0.1));
    c.worst_rms_m = std::max(c.worst_rms_m, test::rms_after(run, 25.0));
    for (const auto& s : run)
      c.worst_torque_nm = std::max({c.worst_torque_nm, std::abs(s.tau_l), std::abs(s.tau_r)});
  }
  std::printf(
      "[ measured ] worst of 20 seeds: settling (0.1 m) %.2f s, RMS after 25 s %.4f m, "
      "max |tau| %.2f N m\n",
      c.worst_settling_s, c.worst_rms_m, c.worst_torque_nm);
  return c;
}

TEST(FollowerClosedLoop, ConvergesBehindALeaderOnAStraightLine) {
  const auto c = converge(test::line_path(0.5), {3.5, M_PI}, 60.0);
  EXPECT_LT(c.worst_settling_s, 20.0);
  EXPECT_LT(c.worst_rms_m, 0.05);
  EXPECT_LE(c.worst_torque_nm, 5.0);
}

TEST(FollowerClosedLoop, ConvergesBehindALeaderOnACircle) {
  // Radius 8 m at 0.5 m/s; the virtual follower 3.5 m behind moves on a wider circle and its
  // feasible heading differs from the leader's by atan(3.5 / 8) = 24 deg.
  const auto c = converge(test::circle_path(8.0, 0.5), {3.5, M_PI}, 60.0);
  EXPECT_LT(c.worst_settling_s, 20.0);
  EXPECT_LT(c.worst_rms_m, 0.05);
}

TEST(FollowerClosedLoop, ConvergesBesideALeaderOnACircle) {
  for (double side : {M_PI / 2, -M_PI / 2}) {  // inside and outside of the turn
    const auto c = converge(test::circle_path(8.0, 0.5), {3.5, side}, 60.0);
    EXPECT_LT(c.worst_settling_s, 25.0) << side;
    EXPECT_LT(c.worst_rms_m, 0.05) << side;
  }
}

TEST(FollowerClosedLoop, TracksALeaderDrivingBackward) {
  // The leader reverses along a line at 0.5 m/s from the start: the follower, 3.5 m "behind"
  // (on the side the leader is backing towards), must back up as well.
  control::GeometrySpec g;
  g.length_m = 100.0;
  const ReferencePath backward(g, {{{0.0, 0.0}, {2.0, -0.5}}});
  const auto c = converge(backward, {3.5, M_PI}, 60.0);
  EXPECT_LT(c.worst_settling_s, 25.0);
  EXPECT_LT(c.worst_rms_m, 0.05);
}

TEST(FollowerClosedLoop, NoisyLeaderDataKeepsErrorAndTorquesBounded) {
  // Gaussian noise on the leader state the follower receives (each tick, independent):
  // 5 cm on position, 0.02 rad on heading, 0.05 m/s on speed.
  test::LoopSetup noisy{test::line_path(0.5), {}, {}, 0, 0.05, 0.02, 0.05, 1};
  const auto c = converge(test::circle_path(8.0, 0.5), {3.5, M_PI}, 60.0, noisy);
  EXPECT_LT(c.worst_rms_m, 0.08);
  EXPECT_LE(c.worst_torque_nm, 5.0);
}

}  // namespace
}  // namespace echelon::control
