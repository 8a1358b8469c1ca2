// The formation core's bookkeeping: outline clearance (collision checks), plans in force and
// the shapes' patterns.
#include <gtest/gtest.h>

#include <cmath>

#include "echelon/formation/footprint.hpp"
#include "echelon/formation/plan.hpp"

namespace echelon::formation {
namespace {

const Footprint kTable1{2.0, 1.5};  // 2 m long, 1.5 m wide, centred on the axle midpoint

TEST(FootprintClearance, SideBySideIsTheLateralGapMinusTheWidth) {
  // Parallel, centres 2 m apart sideways: 2 - 2 x 0.75 = 0.5 m.
  EXPECT_NEAR(footprint_clearance(kTable1, 0, 0, 0, 0, 2.0, 0), 0.5, 1e-12);
  // Nose to tail, 3 m apart: 3 - 2 x 1 = 1 m (either direction of travel).
  EXPECT_NEAR(footprint_clearance(kTable1, 0, 0, 0, 3.0, 0, M_PI), 1.0, 1e-12);
}

TEST(FootprintClearance, CrossedRobotsUseTheirOwnExtents) {
  // B at 2.5 m ahead, turned 90 deg: A reaches x = 1, B's side reaches x = 2.5 - 0.75.
  EXPECT_NEAR(footprint_clearance(kTable1, 0, 0, 0, 2.5, 0, M_PI / 2), 0.75, 1e-12);
}

TEST(FootprintClearance, DiagonalNeighboursMeetCornerToCorner) {
  // Corners (1, 0.75) and (2, 2.25): hypot(1, 1.5).
  EXPECT_NEAR(footprint_clearance(kTable1, 0, 0, 0, 3, 3, 0), std::hypot(1.0, 1.5), 1e-12);
}

TEST(FootprintClearance, OverlapIsZeroAndTheMeasureIsSymmetric) {
  EXPECT_EQ(footprint_clearance(kTable1, 0, 0, 0, 1.0, 0.5, 0.3), 0.0);
  // B turned 45 deg reaches x = 2.2 - (1 + 0.75) / sqrt(2) = 0.963 < 1 with its corner at
  // y = -0.18: that corner is inside A, a collision although no edge crosses A's nose.
  EXPECT_EQ(footprint_clearance(kTable1, 0, 0, 0, 2.2, 0, M_PI / 4), 0.0);
  for (double phi = -3.0; phi < 3.0; phi += 0.37) {
    const double ab = footprint_clearance(kTable1, 0.2, -0.1, 0.4, 2.9, 1.7, phi);
    const double ba = footprint_clearance(kTable1, 2.9, 1.7, phi, 0.2, -0.1, 0.4);
    EXPECT_NEAR(ab, ba, 1e-12);
    // Never more than the distance between centres allows, never less than the bounding
    // circles (radius hypot(1, 0.75) = 1.25 m) allow.
    const double d = std::hypot(2.7, 1.8);
    EXPECT_LE(ab, d - 2 * 0.75 + 1e-12);
    EXPECT_GE(ab, d - 2 * 1.25 - 1e-12);
  }
}

TEST(PlanAt, TheLatestStartedPlanHoldsAndALaterEpochWinsATie) {
  std::vector<Plan> plans(3);
  plans[0].epoch = 1, plans[0].switch_time_s = 0.0;
  plans[1].epoch = 2, plans[1].switch_time_s = 20.0;
  plans[2].epoch = 3, plans[2].switch_time_s = 20.0;
  EXPECT_EQ(plan_at(plans, 19.99)->epoch, 1u);
  EXPECT_EQ(plan_at(plans, 20.0)->epoch, 3u);
  EXPECT_EQ(plan_at({}, 5.0), nullptr);
}

TEST(Resolve, RefusesTooFewSlotsAndDuplicateRobots) {
  Shape s{"pair",
          "",
          {{Slot::Reference::kLeader, 3.5, M_PI}, {Slot::Reference::kPrevious, 3.5, M_PI}},
          std::nullopt};
  EXPECT_FALSE(resolve(s, 0, {1, 2, 3}, 1, 0).plan);
  EXPECT_FALSE(resolve(s, 0, {1, 1}, 1, 0).plan);
  const auto r = resolve(s, 0, {4, 7}, 1, 0);
  ASSERT_TRUE(r.plan);
  EXPECT_EQ(r.plan->find(7)->reference_id, 4u);  // "previous" = the robot in the slot before
  EXPECT_EQ(r.plan->find(4)->reference_id, 0u);
}

// Where a slot puts its follower in the leader's frame (ahead, left), chained slots added to
// the slot before (the robots all heading as the leader).
std::vector<std::pair<double, double>> places(const std::vector<Slot>& slots) {
  std::vector<std::pair<double, double>> out;
  for (const Slot& s : slots) {
    const auto base = s.reference == Slot::Reference::kPrevious && !out.empty()
                          ? out.back()
                          : std::pair<double, double>{0.0, 0.0};
    out.push_back({base.first + s.distance_m * std::cos(s.angle_rad),
                   base.second + s.distance_m * std::sin(s.angle_rad)});
  }
  return out;
}

TEST(Pattern, AGridFillsRowsBehindTheLeaderCentredOnItsTrack) {
  Shape grid{"grid", "", {}, Pattern{Pattern::Kind::kGrid, 3.5, 4, 0.0}};
  const auto p = places(grid.slots_for(10));
  ASSERT_EQ(p.size(), 10u);
  // Rows of 4, 4 and 2, left first: (-3.5, 5.25), (-3.5, 1.75), ... the short row centred.
  const double expected[10][2] = {{-3.5, 5.25},  {-3.5, 1.75},  {-3.5, -1.75}, {-3.5, -5.25},
                                  {-7.0, 5.25},  {-7.0, 1.75},  {-7.0, -1.75}, {-7.0, -5.25},
                                  {-10.5, 1.75}, {-10.5, -1.75}};
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_NEAR(p[i].first, expected[i][0], 1e-12) << i;
    EXPECT_NEAR(p[i].second, expected[i][1], 1e-12) << i;
  }
  // Any size: 1000 followers, no two slots closer than the spacing, none on the leader.
  const auto big = places(grid.slots_for(1000));
  ASSERT_EQ(big.size(), 1000u);
  double closest = 1e9;
  for (std::size_t i = 0; i < big.size(); ++i) {
    closest = std::min(closest, std::hypot(big[i].first, big[i].second));
    for (std::size_t j = i + 1; j < big.size(); ++j)
      closest =
          std::min(closest, std::hypot(big[i].first - big[j].first, big[i].second - big[j].second));
  }
  EXPECT_NEAR(closest, 3.5, 1e-9);
  EXPECT_EQ(grid.size_text(), "any size");
}

TEST(Pattern, AVeeAChainAColumnAndALineOfAnyLength) {
  const double s = 4.95, a = 135.0 * M_PI / 180.0;
  const auto vee = places(Shape{"v", "", {}, Pattern{Pattern::Kind::kVee, s, 1, a}}.slots_for(5));
  ASSERT_EQ(vee.size(), 5u);
  for (std::size_t i = 0; i < vee.size(); ++i) {
    const double rank = static_cast<double>(i / 2 + 1), side = i % 2 ? -1.0 : 1.0;
    EXPECT_NEAR(vee[i].first, rank * s * std::cos(a), 1e-12);
    EXPECT_NEAR(vee[i].second, side * rank * s * std::sin(a), 1e-12);
  }
  const auto chain = Shape{"c", "", {}, Pattern{Pattern::Kind::kChain, 3.5, 1, 0}}.slots_for(300);
  ASSERT_EQ(chain.size(), 300u);
  EXPECT_NEAR(places(chain).back().first, -3.5 * 300, 1e-9);
  const auto r =
      resolve(Shape{"c", "", {}, Pattern{Pattern::Kind::kChain, 3.5, 1, 0}}, 0, {5, 6, 7}, 1, 0);
  ASSERT_TRUE(r.plan);
  EXPECT_EQ(r.plan->find(5)->reference_id, 0u);  // the first one follows the leader
  EXPECT_EQ(r.plan->find(7)->reference_id, 6u);
  const auto column =
      places(Shape{"col", "", {}, Pattern{Pattern::Kind::kColumn, 3.5, 1, 0}}.slots_for(3));
  EXPECT_NEAR(column[2].first, -10.5, 1e-12);
  EXPECT_NEAR(column[2].second, 0.0, 1e-12);
  const auto line =
      places(Shape{"l", "", {}, Pattern{Pattern::Kind::kLine, 3.5, 1, 0}}.slots_for(3));
  EXPECT_NEAR(line[0].second, 3.5, 1e-12);
  EXPECT_NEAR(line[1].second, -3.5, 1e-12);
  EXPECT_NEAR(line[2].second, 7.0, 1e-12);
  EXPECT_NEAR(line[2].first, 0.0, 1e-12);
}

}  // namespace
}  // namespace echelon::formation
