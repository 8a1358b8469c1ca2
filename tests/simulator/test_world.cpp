// Bad input to the simulator: refused with a reason, counted, never integrated.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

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

// The fast path of World::step (issue 16): SoA lanes, the polynomial sincos, the general path
// kept for what the lanes do not cover.

TEST(SinCos, PolynomialIsLibmToRounding) {
  std::mt19937_64 rng(16);
  double worst = 0.0;
  for (const double range : {0.8, 4.0, 100.0, 1e4, 9.9e5}) {
    std::uniform_real_distribution<double> u(-range, range);
    for (int i = 0; i < 200000; ++i) {
      const double x = u(rng);
      double s, c;
      sincos_polynomial(x, s, c);
      worst = std::max({worst, std::abs(s - std::sin(x)), std::abs(c - std::cos(x))});
    }
  }
  EXPECT_LT(worst, 3e-16);  // both within about 2 ulp of the exact value
  // Beyond its range, and at the edge cases, it is libm.
  for (const double x : {1e6, -3e7, 1e300, kInf, kNaN, 0.0, -0.0}) {
    double s, c;
    sincos_polynomial(x, s, c);
    EXPECT_EQ(std::isnan(s), std::isnan(std::sin(x))) << x;
    if (!std::isnan(s)) {
      EXPECT_EQ(s, std::sin(x)) << x;
      EXPECT_EQ(c, std::cos(x)) << x;
    }
  }
}

// Torques that turn the robot both ways, several turns over the minute, a new command every
// control period (20 ms) as a controller would send.
WheelTorque turning_torque(double t, std::size_t i) {
  const double a = 0.7 * static_cast<double>(i);
  return {0.3 + 3.0 * std::sin(0.35 * t + a), 0.3 + 3.0 * std::cos(0.23 * t + 0.4 + a)};
}

TEST(World, PolynomialAndLibmPathsAgreeOverAMinuteOfTurning) {
  RobotParams viscous = RobotParams::table1();
  viscous.wheel_viscous_nms = 0.02;
  const std::vector<RobotModel> models{RobotModel(RobotParams::table1()), RobotModel(viscous),
                                       RobotModel(RobotParams::table1(), ModelVariant::kPaperEq5)};
  for (const TorqueProfile profile : {TorqueProfile::kHeld, TorqueProfile::kLinear}) {
    World libm(models, std::vector<RobotState>(3), InputMode::kTorque, profile, SinCos::kLibm);
    World poly(models, std::vector<RobotState>(3), InputMode::kTorque, profile,
               SinCos::kPolynomial);
    double worst = 0.0, phi_min = 0.0, phi_max = 0.0;
    for (int k = 0; k < 60000; ++k) {
      if (k % 20 == 0)
        for (std::size_t i = 0; i < 3; ++i) {
          libm.set_torque(i, turning_torque(k * 0.001, i));
          poly.set_torque(i, turning_torque(k * 0.001, i));
        }
      libm.step(0.001);
      poly.step(0.001);
      for (std::size_t i = 0; i < 3; ++i) {
        worst = std::max({worst, std::abs(libm.state(i).x0_m - poly.state(i).x0_m),
                          std::abs(libm.state(i).y0_m - poly.state(i).y0_m)});
        phi_min = std::min(phi_min, libm.state(i).phi_rad);
        phi_max = std::max(phi_max, libm.state(i).phi_rad);
      }
    }
    EXPECT_GT(phi_max - phi_min, 4.0 * M_PI);  // it does turn, both ways and around
    EXPECT_LT(worst, 1e-9);                    // the oracle's tolerance
    std::printf(
        "libm against polynomial, 60 s, %s torques, headings over %.1f rad: "
        "max |d position| = %.3g m\n",
        profile == TorqueProfile::kHeld ? "held" : "linear", phi_max - phi_min, worst);
    RecordProperty(profile == TorqueProfile::kHeld ? "held_max_diff_m" : "linear_max_diff_m",
                   std::to_string(worst));
  }
}

bool same_bits(const RobotState& a, const RobotState& b) {
  return a.x0_m == b.x0_m && a.y0_m == b.y0_m && a.phi_rad == b.phi_rad &&
         a.theta_l_rad == b.theta_l_rad && a.theta_r_rad == b.theta_r_rad &&
         a.wl_radps == b.wl_radps && a.wr_radps == b.wr_radps;
}

// Every robot of a world, whichever path the world takes for it (the vector lanes, their
// fallback for large heading increments or far headings, the general path under a
// disturbance), steps exactly as step_torque steps it alone.
void expect_world_is_the_single_robot_integrator(bool mixed, TorqueProfile profile, SinCos sincos) {
  RobotParams viscous = RobotParams::table1();
  viscous.wheel_viscous_nms = 0.05;
  const RobotModel plain(RobotParams::table1());
  const std::vector<RobotModel> kinds{plain, RobotModel(viscous),
                                      RobotModel(RobotParams::table1(), ModelVariant::kPaperEq5)};
  const std::size_t n = 150;  // two full chunks of lanes and a part
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<RobotModel> models;
  std::vector<RobotState> start;
  for (std::size_t i = 0; i < n; ++i) {
    models.push_back(mixed ? kinds[i % 3] : plain);
    RobotState s{10 * u(rng), 10 * u(rng), 20 * u(rng), u(rng), u(rng), 5 * u(rng), 5 * u(rng)};
    if (i % 37 == 5) s.phi_rad = 7e5 * u(rng);  // far out: the polynomial's edge
    if (i % 41 == 3) {                          // spinning at 60 rad/s: past the series
      s.wl_radps = -450.0;
      s.wr_radps = 450.0;
    }
    start.push_back(s);
  }
  World world(models, start, InputMode::kTorque, profile, sincos);
  world.add_disturbance(17, {0.05, 0.12, {30.0, -20.0, 4.0}});
  world.add_disturbance(90, {0.0, 1.0, {0.0, 10.0, 0.0}});
  std::vector<RobotState> alone = start;
  std::vector<WheelTorque> previous(n), command(n);
  const double dt = 0.002;
  for (int k = 0; k < 100; ++k) {
    const double t = k * dt;
    if (k % 10 == 0)
      for (std::size_t i = 0; i < n; ++i) {
        command[i] = {4.0 * u(rng), 4.0 * u(rng)};
        world.set_torque(i, command[i]);
      }
    world.step(dt);
    const std::vector<Disturbance> none;
    for (std::size_t i = 0; i < n; ++i) {
      const WheelTorque begin = profile == TorqueProfile::kLinear ? previous[i] : command[i];
      std::vector<Disturbance> pushes;
      if (i == 17) pushes = {{0.05, 0.12, {30.0, -20.0, 4.0}}};
      if (i == 90) pushes = {{0.0, 1.0, {0.0, 10.0, 0.0}}};
      step_torque(models[i], alone[i], {begin, command[i]}, pushes, t, dt, sincos);
    }
    previous = command;
  }
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_TRUE(same_bits(world.state(i), alone[i]))
        << "robot " << i << ": x0 " << world.state(i).x0_m << " against " << alone[i].x0_m;
  EXPECT_TRUE(std::equal(world.states().begin(), world.states().end(), alone.begin(), same_bits));
}

TEST(World, EveryPathIsTheSingleRobotIntegratorBitForBit) {
  for (const bool mixed : {false, true})
    for (const TorqueProfile profile : {TorqueProfile::kHeld, TorqueProfile::kLinear})
      for (const SinCos sincos : {SinCos::kPolynomial, SinCos::kLibm}) {
        SCOPED_TRACE(std::string(mixed ? "mixed models, " : "one model, ") +
                     (profile == TorqueProfile::kLinear ? "linear, " : "held, ") +
                     (sincos == SinCos::kLibm ? "libm" : "polynomial"));
        expect_world_is_the_single_robot_integrator(mixed, profile, sincos);
      }
}

TEST(World, RestoredWorldGoesOnExactlyAsTheOriginal) {
  const RobotModel m(RobotParams::table1());
  World a(std::vector<RobotModel>(5, m), std::vector<RobotState>(5), InputMode::kTorque);
  for (std::size_t i = 0; i < 5; ++i) a.set_torque(i, turning_torque(0.0, i));
  for (int k = 0; k < 300; ++k) a.step(0.001);
  World b(std::vector<RobotModel>(5, m), std::vector<RobotState>(5), InputMode::kTorque);
  b.restore(a.snapshot());
  for (int k = 0; k < 300; ++k) {
    a.step(0.001);
    b.step(0.001);
  }
  for (std::size_t i = 0; i < 5; ++i) EXPECT_TRUE(same_bits(a.state(i), b.state(i))) << i;
}

TEST(World, UndisturbedStepRefusesSpansOfDifferentLengths) {
  const RobotModel m(RobotParams::table1());
  std::vector<RobotState> states(3);
  std::vector<double> planes(21);
  const StateArrays arrays{&planes[0],  &planes[3],  &planes[6], &planes[9],
                           &planes[12], &planes[15], &planes[18]};
  const std::vector<StepCoefficients> k(2, m.coefficients());
  const std::vector<WheelTorque> tau(3);
  EXPECT_THROW(step_torque_undisturbed(k, states, arrays, tau, {}, 0.001), std::invalid_argument);
  EXPECT_THROW(step_torque_undisturbed(std::span(k).first(1), states, arrays,
                                       std::span(tau).first(2), {}, 0.001),
               std::invalid_argument);
}

}  // namespace
}  // namespace echelon::sim
