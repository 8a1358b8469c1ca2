// Bad input to the simulator: refused with a reason, counted, never integrated.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "echelon/simulator/open_loop.hpp"
#include "echelon/simulator/world.hpp"

namespace echelon::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string construction_error(const RobotParams& p) {
  try {
    RobotModel m(p);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(RobotModel, RefusesNonPhysicalParametersNamingEachOne) {
  RobotParams p = RobotParams::table1();
  p.platform_mass_kg = 0.0;
  p.wheel_radius_m = -0.1;
  p.half_track_m = kNaN;
  const std::string message = construction_error(p);
  EXPECT_NE(message.find("platform_mass_kg"), std::string::npos) << message;
  EXPECT_NE(message.find("wheel_radius_m"), std::string::npos) << message;
  EXPECT_NE(message.find("half_track_m"), std::string::npos) << message;
  EXPECT_EQ(message.find("wheel_mass_kg"), std::string::npos) << message;  // valid: not named
}

TEST(RobotModel, AcceptsTable1) { EXPECT_TRUE(RobotParams::table1().validate().empty()); }

TEST(World, RefusesNonFiniteTorquesCountsThemAndAppliesZero) {
  const RobotModel m(RobotParams::table1());
  World world({m, m}, {RobotState{}, RobotState{}}, InputMode::kTorque);
  EXPECT_EQ(world.set_torque(0, {0.5, 0.5}), CommandResult::kAccepted);
  for (int k = 0; k < 100; ++k) world.step(0.001);
  EXPECT_EQ(world.set_torque(0, {kNaN, 0.5}), CommandResult::kRefused);
  EXPECT_EQ(world.set_torque(1, {0.1, kInf}), CommandResult::kRefused);
  EXPECT_EQ(world.applied_torque(0).left_nm, 0.0);
  EXPECT_EQ(world.applied_torque(0).right_nm, 0.0);
  const double speed = forward_speed(m, world.state(0));
  for (int k = 0; k < 100; ++k) world.step(0.001);
  // Zero torque, no friction: the robot coasts at the speed it had; nothing became NaN.
  EXPECT_DOUBLE_EQ(forward_speed(m, world.state(0)), speed);
  EXPECT_EQ(world.state(1).x0_m, 0.0);
  EXPECT_EQ(world.counters(0).refused, 1u);
  EXPECT_EQ(world.counters(0).accepted, 1u);
  EXPECT_EQ(world.counters(1).refused, 1u);
}

TEST(World, SaturatesTorquesBeyondTheLimitAndCountsThem) {
  const RobotModel m(RobotParams::table1());
  World world({m}, {RobotState{}}, InputMode::kTorque);
  EXPECT_EQ(world.set_torque(0, {12.0, -7.0}), CommandResult::kSaturated);
  EXPECT_EQ(world.applied_torque(0).left_nm, 5.0);
  EXPECT_EQ(world.applied_torque(0).right_nm, -5.0);
  EXPECT_EQ(world.counters(0).saturated, 1u);
}

TEST(World, RefusesNonFiniteWheelSpeedsAndHoldsTheLastOnes) {
  const RobotModel m(RobotParams::table1());
  World world({m}, {RobotState{}}, InputMode::kWheelSpeed);
  world.set_wheel_speed(0, 5.0, 5.0);
  EXPECT_EQ(world.set_wheel_speed(0, kNaN, 1.0), CommandResult::kRefused);
  world.step(1.0);
  EXPECT_NEAR(world.state(0).x0_m, 0.5, 1e-12);
  EXPECT_EQ(world.counters(0).refused, 1u);
}

TEST(World, UnknownRobotIsAnError) {
  const RobotModel m(RobotParams::table1());
  World world({m}, {RobotState{}}, InputMode::kTorque);
  EXPECT_THROW(world.set_torque(3, {}), std::out_of_range);
}

TEST(World, StepsEveryRobotLikeTheSingleRobotIntegrator) {
  const RobotModel m(RobotParams::table1());
  World world({m, m, m}, std::vector<RobotState>(3), InputMode::kTorque);
  world.set_torque(0, {0.2, 0.4});
  world.set_torque(1, {0.4, 0.2});
  world.set_torque(2, {0.3, 0.3});
  RobotState alone;
  for (int k = 0; k < 500; ++k) {
    world.step(0.002);
    step_torque(m, alone, {{0.2, 0.4}, {0.2, 0.4}}, {}, 0.0, 0.002);
  }
  EXPECT_EQ(world.state(0).x0_m, alone.x0_m);
  EXPECT_EQ(world.state(0).phi_rad, alone.phi_rad);
  EXPECT_EQ(world.state(1).phi_rad, -alone.phi_rad);
}

TEST(OpenLoop, RejectsBadTimingAndSchedules) {
  const RobotModel m(RobotParams::table1());
  OpenLoopInput in;
  in.torque.rows = {{0.0, {0.1, 0.1}}};
  EXPECT_THROW(run_open_loop(m, in, 0.0, 0.001, 0.01), std::invalid_argument);
  EXPECT_THROW(run_open_loop(m, in, 1.0, 0.001, 0.0015), std::invalid_argument);
  in.torque.rows = {{0.0, {0.1, 0.1}}, {0.0, {0.2, 0.2}}};
  EXPECT_THROW(run_open_loop(m, in, 1.0, 0.001, 0.01), std::invalid_argument);
  in.torque.rows = {{0.0, {kNaN, 0.1}}};
  EXPECT_THROW(run_open_loop(m, in, 1.0, 0.001, 0.01), std::invalid_argument);
}

TEST(OpenLoop, SamplesStartAtZeroAndComeEverySamplePeriod) {
  const RobotModel m(RobotParams::table1());
  OpenLoopInput in;
  in.torque.rows = {{0.0, {0.1, 0.1}}};
  const auto run = run_open_loop(m, in, 1.0, 0.001, 0.01);
  ASSERT_EQ(run.samples.size(), 101u);
  EXPECT_EQ(run.samples.front().t_s, 0.0);
  EXPECT_NEAR(run.samples[37].t_s, 0.37, 1e-12);
}

TEST(OpenLoop, PrescribedWheelRatesHoldFromTheFirstSample) {
  const RobotModel m(RobotParams::table1());
  OpenLoopInput in;
  in.mode = InputMode::kWheelSpeed;
  in.wheel_rates = {2.0, 5.0};
  const auto run = run_open_loop(m, in, 1.0, 0.001, 0.01);
  for (const auto& s : {run.samples.front(), run.samples.back()}) {
    EXPECT_EQ(s.wl_radps, 2.0) << "t = " << s.t_s;
    EXPECT_EQ(s.wr_radps, 5.0) << "t = " << s.t_s;
  }
}

}  // namespace
}  // namespace echelon::sim
