// The model agrees with an independent multi-body robot in MuJoCo (the paper's Section 3).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "echelon/validation/cases.hpp"
#include "echelon/validation/mujoco_robot.hpp"

#include <mujoco/mujoco.h>

namespace echelon::validation {
namespace {

// Deviations measured with `echelon validate` are below 2.1 mm and 0.8 mrad on every case; the
// test allows 5x that. The residual comes from MuJoCo's soft contacts (about 0.01 mm of
// penetration, i.e. a 1e-4 relative change of the rolling radius) and the small creep a soft
// friction cone allows (docs/validation.md).
constexpr double kPositionTolerance = 0.01;
constexpr double kHeadingTolerance = 0.005;

class MujocoAgreement : public ::testing::TestWithParam<ContactApproach> {};

TEST_P(MujocoAgreement, ModelMatchesMujocoOnEveryPaperCase) {
  const sim::RobotParams params = sim::RobotParams::table1();
  const sim::RobotModel model(params);
  const auto options = MujocoOptions::defaults(GetParam());
  for (const auto& c : paper_cases()) {
    const auto ours = sim::run_open_loop(model, c.input, c.duration_s, options.timestep_s, 0.01);
    const auto theirs = run_mujoco_open_loop(params, options, c.input, c.duration_s, 0.01);
    const Deviation dev = compare(ours.samples, theirs.samples);
    EXPECT_LT(dev.max_position_m, kPositionTolerance) << c.name;
    EXPECT_LT(dev.max_heading_rad, kHeadingTolerance) << c.name;
    // The comparison is not vacuous: the robot really went somewhere.
    EXPECT_GT(std::hypot(ours.samples.back().x0_m, ours.samples.back().y0_m), 1.0) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Approaches, MujocoAgreement,
                         ::testing::Values(ContactApproach::kIndirect, ContactApproach::kDirect),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(MujocoAgreement, PaperLagrangianDeviatesMoreThanFirstPrinciples) {
  // docs/errata.md, erratum 3: an independent multi-body simulation sides with first
  // principles. On the unequal-torque case Eq. (5)'s extra yaw inertia leaves ~6 cm after
  // 10 s, first principles ~2 mm.
  const sim::RobotParams params = sim::RobotParams::table1();
  const auto options = MujocoOptions::defaults(ContactApproach::kIndirect);
  const ValidationCase c = paper_cases().back();
  ASSERT_EQ(c.name, "unequal-torque");
  const auto engine = run_mujoco_open_loop(params, options, c.input, c.duration_s, 0.01);
  auto deviation = [&](sim::ModelVariant v) {
    const sim::RobotModel m(params, v);
    return compare(sim::run_open_loop(m, c.input, c.duration_s, options.timestep_s, 0.01).samples,
                   engine.samples)
        .max_position_m;
  };
  EXPECT_GT(deviation(sim::ModelVariant::kPaperEq5),
            5.0 * deviation(sim::ModelVariant::kFirstPrinciples));
}

TEST(MujocoAgreement, AReferenceRunThatMujocoWarnsAboutIsRefused) {
  // Every agreement above is checked on runs that raised no MuJoCo warning (run_mujoco_open_loop
  // throws otherwise). The check itself: a NaN command is MuJoCo's "bad ctrl". (MuJoCo would
  // also print it and write MUJOCO_LOG.TXT: not from a test.)
  void (*const printing)(const char*) = mju_user_warning;
  mju_user_warning = [](const char*) {};
  const sim::RobotParams params = sim::RobotParams::table1();
  const auto options = MujocoOptions::defaults(ContactApproach::kIndirect);
  MujocoRobot robot(params, options, sim::InputMode::kTorque);
  robot.settle(0.1);
  EXPECT_EQ(robot.warnings(), 0);
  robot.set_torque({std::nan(""), 0.0});
  robot.step();
  EXPECT_GT(robot.warnings(), 0);
  EXPECT_EQ(robot.first_warning(), "bad ctrl");
  sim::OpenLoopInput input;
  input.torque.rows = {{0.0, {std::nan(""), 0.0}}};
  EXPECT_THROW(run_mujoco_open_loop(params, options, input, 0.1, 0.01), std::runtime_error);
  mju_user_warning = printing;
}

}  // namespace
}  // namespace echelon::validation
