// Robot loss and leader failover in process (tests/data/failover.yaml): the leader's agent dies
// at 15 s, robot 2's hangs from 30 s to 40 s. A follower is promoted within a second, the
// formation re-forms on it, the hung robot rejoins and settles, and the whole run repeats bit
// for bit. No contact is checked for this seed (7) only: over seeds 301-330 outlines touch in
// 14 of 30 (tools/failover_seeds.sh; docs/architecture.md, "Failures").
#include <gtest/gtest.h>

#include <map>
#include <vector>

#include "echelon/common/scenario.hpp"
#include "echelon/experiment/run.hpp"

namespace echelon {
namespace {

using Kind = formation::Supervisor::Event::Kind;

struct Failover : ::testing::Test {
  Scenario sc = load_scenario(std::string(ECHELON_SOURCE_DIR) + "/tests/data/failover.yaml");
  std::vector<formation::Supervisor::Event> events;
  std::vector<experiment::TrajectoryRow> rows =
      experiment::run_in_process(sc.run, {}, {}, [this](const auto& e) { events.push_back(e); });
  const formation::Supervisor::Event* first(Kind kind, std::uint32_t robot) const {
    for (const auto& e : events)
      if (e.kind == kind && e.robot == robot) return &e;
    return nullptr;
  }
  double worst_error(std::uint32_t robot, double from_s, double to_s) const {
    double worst = 0;
    for (const auto& r : rows)
      if (r.robot == robot && r.t_s >= from_s && r.t_s < to_s) worst = std::max(worst, r.error_m);
    return worst;
  }
};

TEST_F(Failover, AFollowerIsPromotedWithinOneSecondOfTheLeadersDeath) {
  const auto* lost = first(Kind::kLost, 0);
  const auto* promoted = first(Kind::kPromoted, 1);  // the first follower by rank
  ASSERT_TRUE(lost && promoted);
  EXPECT_NEAR(lost->t_s, 15.0 + sc.run.supervisor.loss_after_s, 1e-9);
  EXPECT_LE(promoted->t_s - 15.0, 1.0);
  // From then on robot 1 leads on the path (late and aside), the others keep their slots on it.
  EXPECT_LT(worst_error(1, 25.0, 60.0), 0.05);
  EXPECT_LT(worst_error(3, 30.0, 60.0), 0.15);
}

TEST_F(Failover, TheFormationReformsWithoutContactBesideTheStoppedLeader) {
  const auto contact = experiment::smallest_clearance(rows, sc.metrics.footprint);
  EXPECT_GT(contact.distance_m, 0.3)
      << "robots " << contact.a << " and " << contact.b << " at " << contact.t_s << " s";
  // The dead leader's drivers braked it to rest where it died.
  for (const auto& r : rows) {
    if (r.robot == 0 && r.t_s > 17.0) {
      EXPECT_LT(std::abs(r.speed_mps), 1e-3) << r.t_s;
    }
  }
}

TEST_F(Failover, AHungRobotIsLostThenRejoinsItsSlot) {
  ASSERT_TRUE(first(Kind::kLost, 2));
  const auto* back = first(Kind::kBack, 2);
  ASSERT_TRUE(back);
  EXPECT_NEAR(back->t_s, 40.0, 0.03);
  EXPECT_LT(worst_error(2, 58.0, 60.1), 0.1);  // on its slot again by the end
}

TEST_F(Failover, ALockstepRunWithFaultsRepeatsExactly) {
  const auto again = experiment::run_in_process(sc.run);
  ASSERT_EQ(again.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    ASSERT_EQ(again[i].x_m, rows[i].x_m) << i;
    ASSERT_EQ(again[i].tau_l_nm, rows[i].tau_l_nm) << i;
  }
}

double speed_at(const std::vector<experiment::TrajectoryRow>& rows, std::uint32_t robot, double t) {
  for (const auto& r : rows)
    if (r.robot == robot && std::abs(r.t_s - t) < 1e-9) return r.speed_mps;
  return -1.0;
}

TEST_F(Failover, WithoutTheSupervisorTheFleetParksBehindItsDeadLeader) {
  EXPECT_GT(speed_at(rows, 3, 50.0), 0.3);  // with it: the formation drives on
  sc.run.supervisor.enabled = false;
  events.clear();
  rows = experiment::run_in_process(sc.run, {}, {}, [this](const auto& e) { events.push_back(e); });
  EXPECT_TRUE(events.empty());
  EXPECT_LT(std::abs(speed_at(rows, 3, 50.0)), 0.05);
}

}  // namespace
}  // namespace echelon
