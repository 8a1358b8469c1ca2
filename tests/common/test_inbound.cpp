// What a service does with a sample or request it must not use: the plan check of the core,
// the per-topic checks of the services (inbound.hpp) and the manager's request desk. The fuzz
// targets (tests/fuzz) feed the same code arbitrary bytes; these tests pin the reasons.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "echelon/common/convert.hpp"
#include "echelon/common/inbound.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/experiment/fleet.hpp"
#include "echelon/formation/agent.hpp"
#include "request_desk.hpp"

namespace echelon {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Inbound : ::testing::Test {
  Scenario sc = load_scenario(std::string(ECHELON_SOURCE_DIR) + "/scenarios/line-to-column.yaml");
  inbound::Bounds bounds = inbound::Bounds::of(sc);
  formation::Plan column() const {
    return *formation::resolve(sc.shapes.at("column"), 0, {1, 2, 3}, 5, 10.0).plan;
  }
};

TEST_F(Inbound, EveryShapeAndEverySupervisorPlanPassesThePlanCheck) {
  for (const auto& [name, shape] : sc.shapes) {
    const auto r = formation::resolve(shape, sc.run.leader_id, sc.follower_ids, 2, 1.0);
    if (!r.plan) continue;  // more followers than slots
    EXPECT_FALSE(formation::check_plan(*r.plan, bounds.robots)) << name;
  }
  // The supervisor's plans: the leader lost at 1 s, then robot 2 too.
  experiment::Fleet fleet(sc.run);
  std::vector<double> silent(fleet.size(), 0.0);
  int replans = 0;
  for (std::uint64_t k = 0; k < 200; ++k) {
    for (std::size_t i = 0; i < fleet.size(); ++i)
      silent[i] = (fleet.id(i) == 0 && k > 50) || (fleet.id(i) == 2 && k > 120) ? 1.0 : 0.0;
    if (const auto plan = fleet.supervise(k, &silent)) {
      ++replans;
      const auto problem = formation::check_plan(*plan, bounds.robots);
      EXPECT_FALSE(problem) << "tick " << k << ": " << problem.value_or("");
    }
  }
  EXPECT_EQ(replans, 2);
}

TEST_F(Inbound, APlanTheFleetCannotUseIsRefusedWithItsReason) {
  auto refused = [&](auto edit) {
    formation::Plan p = column();
    edit(p);
    return formation::check_plan(p, bounds.robots).value_or("(accepted)");
  };
  EXPECT_EQ(refused([](auto&) {}), "(accepted)");
  EXPECT_EQ(refused([](auto& p) { p.assignments[0].offset.distance_m = kNaN; }),
            "follower 1: offset (nan m, 3.141593 rad) is not a finite offset");
  EXPECT_EQ(refused([](auto& p) { p.assignments[1].offset.distance_m = 1e300; }).substr(0, 21),
            "follower 2: offset (1");
  EXPECT_EQ(refused([](auto& p) { p.leader_id = 9; }), "leader 9 is not a robot of this run");
  EXPECT_EQ(refused([](auto& p) { p.assignments[0].reference_id = 1; }),
            "follower 1 follows itself");
  EXPECT_EQ(refused([](auto& p) { p.assignments.push_back(p.assignments[0]); }),
            "follower 1 is listed twice");
  EXPECT_EQ(refused([](auto& p) { p.assignments[0].follower_id = 0; }), "follower 0 is the leader");
  EXPECT_EQ(refused([](auto& p) {
              p.assignments[0].reference_id = 2;  // 1 -> 2 -> 1
              p.assignments[1].reference_id = 1;
            }),
            "follower 1: its references go round in a loop");
  EXPECT_EQ(refused([](auto& p) {
              p.assignments.erase(p.assignments.begin() + 1);
              p.assignments[1].reference_id = 2;
            }),
            "follower 3: robot 2 is neither the leader nor a follower of the plan");
  EXPECT_EQ(refused([](auto& p) { p.switch_time_s = -1; }),
            "switch time -1.000000 s is not a time of the run");
  EXPECT_EQ(refused([](auto& p) { p.path_delay_s = kInf; }),
            "path delay inf s is not a finite delay");
}

TEST_F(Inbound, TorquesPosesAndWorldSamplesOutOfRangeAreRefused) {
  msg::WheelTorque t;
  t.robot_id(1);
  t.tick(3);
  t.tau_l(5.0);
  t.tau_r(-5.0);
  EXPECT_FALSE(inbound::check(t, bounds));  // at the limit
  t.tau_r(kNaN);
  EXPECT_TRUE(inbound::check(t, bounds));
  t.status(experiment::kNoCommandStatus);  // no command: its values are not read
  EXPECT_FALSE(inbound::check(t, bounds));
  t.status(0);
  t.tau_r(5.01);
  EXPECT_EQ(*inbound::check(t, bounds), "torque not finite or beyond the 5.000000 N m limit");
  t.tau_r(0.0);
  t.robot_id(42);
  EXPECT_EQ(*inbound::check(t, bounds), "no robot 42 in this run");
  t.robot_id(1);
  t.tick(bounds.final_tick + 1);
  EXPECT_TRUE(inbound::check(t, bounds));

  formation::PoseSample s;
  s.robot = 2;
  s.tick = 10;
  s.state = {1.0, 2.0, 0.5, 0.4, 0.0};
  msg::RobotPose pose = convert::to_msg(s, 0.2, 0);
  EXPECT_FALSE(inbound::check(pose, bounds));
  pose.state().x(kInf);
  EXPECT_EQ(*inbound::check(pose, bounds), "state: a value is not a finite number");
  pose.state().x(1e9);
  EXPECT_EQ(*inbound::check(pose, bounds), "state: position or heading out of range");
  pose.state().x(1.0);
  pose.tick(UINT64_MAX);  // would sit in the peer's buffer for ever
  EXPECT_TRUE(inbound::check(pose, bounds));

  msg::WorldState w;
  w.tick(bounds.final_tick + 7);
  w.t(1.0);
  EXPECT_TRUE(inbound::check(w, bounds));
  w.tick(3);
  EXPECT_FALSE(inbound::check(w, bounds));
  w.t(kNaN);
  EXPECT_TRUE(inbound::check(w, bounds));
}

TEST_F(Inbound, LatencyFromAnyStampIsANumberOrNaNWithoutOverflow) {
  EXPECT_DOUBLE_EQ(inbound::latency_ms(2'000'000, 1'000'000), 1.0);
  EXPECT_TRUE(std::isnan(inbound::latency_ms(1'000'000'000'000'000'000, INT64_MIN)));
  EXPECT_TRUE(std::isnan(inbound::latency_ms(INT64_MIN + 5, INT64_MAX)));
}

TEST_F(Inbound, TheRequestDeskRefusesWithTheReasonAndAnswersARepeatOnce) {
  manager::RequestDesk desk(sc, 1);
  const auto a = desk.handle({"op", 1, "set", "column", 30.0}, 5.0);
  ASSERT_TRUE(a.accepted) << a.reason;
  ASSERT_TRUE(a.plan);
  EXPECT_EQ(a.plan->epoch, 2u);
  EXPECT_DOUBLE_EQ(a.plan->switch_time_s, 30.0);
  const auto again = desk.handle({"op", 1, "set", "column", 30.0}, 6.0);
  EXPECT_TRUE(again.accepted && again.repeated && !again.plan);
  EXPECT_EQ(again.reason, a.reason);
  EXPECT_EQ(desk.handle({"op", 2, "set", "circle", -1}, 5.0).reason,
            "unknown formation 'circle' (known: chain, column, column-chain, diamond, grid, line, "
            "vee, wedge)");
  EXPECT_NE(desk.handle({"op", 3, "set", "column", 1e300}, 5.0)
                .reason.find("s is after the run's end (50.000000 s)"),
            std::string::npos);
  EXPECT_EQ(desk.handle({"op", 4, "set", "column", kNaN}, 5.0).reason,
            "switch time nan is not a number of seconds");
  EXPECT_EQ(desk.handle({"op", 6, "set", "column", 2.0}, 5.0).reason,
            "time 2.000000 s has passed (sim time 5.000000 s)");
  EXPECT_EQ(desk.handle({"op", 7, "jump", "", 0}, 5.0).reason,
            "unknown command 'jump' (set or list)");
  EXPECT_EQ(desk.handle({"op", 8, "list", "", 0}, 5.0).accepted, true);
  EXPECT_EQ(desk.epoch(), 2u);  // refusals hand out no epoch
}

TEST_F(Inbound, AnAgentWhoseOwnSensingIsNotANumberBrakesAndNeverSendsANaN) {
  // Found by tests/fuzz/fuzz_samples.cpp: status ok and a NaN torque.
  const formation::AgentSpec* spec = nullptr;
  for (const auto& a : sc.run.agents)
    if (a.id == 1) spec = &a;
  formation::RobotAgent agent(*spec);
  formation::PeerView view(1, bounds.robots, sc.run.network, sc.run.control_period_s);
  for (const double bad : {kNaN, kInf}) {
    const formation::Decision d = agent.decide(
        3, 0.06, sc.run.control_period_s, {1.0, 2.0, 0.3, bad, 0.0}, view, &sc.run.plans.front());
    EXPECT_EQ(d.status, control::CommandStatus::kBrakingInvalidInput);
    EXPECT_EQ(d.torque.left_nm, 0.0);
    EXPECT_EQ(d.torque.right_nm, 0.0);
  }
}

}  // namespace
}  // namespace echelon
