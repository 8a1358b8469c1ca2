// The motor drivers' command watchdog, tested as physics: a command passes through untouched;
// without commands the robot first gets zero torque, then is braked to rest at the configured
// deceleration, without reversing, its kinetic energy only falling.
#include <gtest/gtest.h>

#include <cmath>

#include "echelon/simulator/motor_driver.hpp"
#include "echelon/simulator/world.hpp"

namespace echelon::sim {
namespace {

constexpr double kPeriod = 0.02;  // the control period the drivers see
constexpr int kSubsteps = 20;

struct Rolling {
  RobotModel model{RobotParams::table1()};
  WatchdogParams params;
  World world;
  MotorDriver driver;
  // A robot rolling at `speed` (m/s) with a yaw rate (rad/s), its agent silent from t = 0.
  Rolling(double speed, double yaw_rate, WatchdogParams p = {})
      : params(p), world({model}, {start(speed, yaw_rate)}, InputMode::kTorque), driver(model, p) {}
  RobotState start(double speed, double yaw_rate) const {
    RobotState s;
    const double b = model.params().half_track_m, r = model.r();
    s.wl_radps = (speed - b * yaw_rate) / r;
    s.wr_radps = (speed + b * yaw_rate) / r;
    return s;
  }
  void tick(const std::optional<WheelTorque>& command = std::nullopt) {
    world.set_torque(0, driver.apply(command, world.state(0), kPeriod));
    for (int j = 0; j < kSubsteps; ++j) world.step(kPeriod / kSubsteps);
  }
  double speed() const { return forward_speed(model, world.state(0)); }
  double energy() const {
    return model.kinetic_energy(world.state(0).wl_radps, world.state(0).wr_radps);
  }
};

TEST(MotorDriver, PassesACommandThroughBitForBit) {
  Rolling r(0.5, 0.0);
  const WheelTorque c{0.123456789012345, -4.99999999};
  const WheelTorque out = r.driver.apply(c, r.world.state(0), kPeriod);
  EXPECT_EQ(out.left_nm, c.left_nm);
  EXPECT_EQ(out.right_nm, c.right_nm);
  EXPECT_FALSE(r.driver.braking());
}

TEST(MotorDriver, BrakeTorqueGivesTheConfiguredDecelerationWithinTheMotorLimit) {
  const RobotModel m(RobotParams::table1());
  const MotorDriver d(m, {0.1, 1.0, 0.05});
  EXPECT_NEAR(d.brake_torque_nm(), 1.0 * m.reduced().mass_u * m.r() / 2.0, 1e-12);
  const MotorDriver hard(m, {0.1, 100.0, 0.05});  // more than the motors can give
  EXPECT_EQ(hard.brake_torque_nm(), m.params().max_torque_nm);
}

TEST(MotorDriver, CoastsThroughTheTimeoutThenBrakesToRestWithoutReversing) {
  const double v0 = 0.6, a = 1.0, timeout = 0.1;
  Rolling r(v0, 0.0, {timeout, a, 0.05});
  const double x_start = r.world.state(0).x0_m;
  // Within the timeout: zero torque; this model has no friction, so the speed holds.
  for (int k = 0; k < 5; ++k) r.tick();
  EXPECT_FALSE(r.driver.braking());
  EXPECT_NEAR(r.speed(), v0, 1e-9);
  // Then the brake: while it saturates the platform decelerates at a.
  r.tick();
  ASSERT_TRUE(r.driver.braking());
  double before = r.speed(), energy = r.energy();
  for (int k = 0; k < 10; ++k) {
    r.tick();
    EXPECT_NEAR((before - r.speed()) / kPeriod, a, 0.01 * a) << "tick " << k;
    before = r.speed();
  }
  // It comes to rest, never rolls backward, and only loses energy.
  int ticks = 16;
  while (r.speed() > 1e-4 && ticks < 500) {
    r.tick();
    ++ticks;
    EXPECT_GE(r.speed(), 0.0);
    EXPECT_LE(r.energy(), energy + 1e-12);
    energy = r.energy();
  }
  const double stopped_after = ticks * kPeriod;
  EXPECT_LT(stopped_after, timeout + v0 / a + 0.5) << "slow to stop";
  // Distance: the coast over the timeout plus v0^2 / 2a, and a short tail in the linear band.
  const double distance = r.world.state(0).x0_m - x_start;
  const double ideal = v0 * timeout + v0 * v0 / (2 * a);
  EXPECT_GT(distance, ideal - 0.01);
  EXPECT_LT(distance, ideal + 0.06);
  for (int k = 0; k < 50; ++k) r.tick();  // held at rest
  EXPECT_LT(std::abs(r.speed()), 1e-4);
}

TEST(MotorDriver, StopsATurningRobotsWheelsAndItsYaw) {
  Rolling r(0.5, 0.4);
  for (int k = 0; k < 200; ++k) r.tick();
  EXPECT_LT(std::abs(r.world.state(0).wl_radps), 1e-3);
  EXPECT_LT(std::abs(r.world.state(0).wr_radps), 1e-3);
  EXPECT_LT(std::abs(yaw_rate(r.model, r.world.state(0))), 1e-4);
}

TEST(MotorDriver, ACommandReleasesTheBrake) {
  Rolling r(0.5, 0.0);
  for (int k = 0; k < 10; ++k) r.tick();
  ASSERT_TRUE(r.driver.braking());
  r.tick(WheelTorque{1.0, 1.0});
  EXPECT_FALSE(r.driver.braking());
  EXPECT_EQ(r.world.applied_torque(0).left_nm, 1.0);
}

}  // namespace
}  // namespace echelon::sim
