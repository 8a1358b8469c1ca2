// Planned formation transitions: paths a wheeled robot can drive, within the limits, clear of
// one another, starting where the robots are and ending on the new slots.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "../controllers/closed_loop.hpp"
#include "echelon/formation/agent.hpp"
#include "echelon/formation/transition.hpp"

namespace echelon::formation {
namespace {

constexpr double kBlend = 0.05;  // heading_blend_speed_mps of config/controllers.yaml
constexpr double kDeg = M_PI / 180.0;

Plan star(std::uint32_t epoch, std::initializer_list<std::pair<double, double>> slots) {
  Plan p;
  p.epoch = epoch;
  p.leader_id = 0;
  std::uint32_t id = 1;
  for (const auto& [distance, angle_deg] : slots)
    p.assignments.push_back({id++, 0, {distance, angle_deg * kDeg}});
  return p;
}
// config/formations/line.yaml and column.yaml, three followers.
Plan line() { return star(1, {{3.5, 90}, {3.5, -90}, {7.0, 90}}); }
Plan column() { return star(2, {{3.5, 180}, {7.0, 180}, {10.5, 180}}); }

struct Fleet {
  std::map<std::uint32_t, control::RobotMeasurement> states;
  StateLookup lookup() const {
    return [this](std::uint32_t id) -> const control::RobotMeasurement* {
      const auto it = states.find(id);
      return it == states.end() ? nullptr : &it->second;
    };
  }
};

// The leader and every follower exactly on its slot of `plan`, moving with it.
Fleet on_slots(const control::RobotMeasurement& leader, const Plan& plan) {
  Fleet f;
  f.states[0] = leader;
  for (const auto& a : plan.assignments) {
    const auto vf = control::virtual_follower(leader, a.offset, kBlend);
    f.states[a.follower_id] = {vf.x_m, vf.y_m, vf.heading_rad, vf.speed_mps, leader.yaw_rate_radps};
  }
  return f;
}

// The leader of line-to-column at the switch: 10 m along +x at 0.5 m/s.
const control::RobotMeasurement kStraight{10.0, 0.0, 0.0, 0.5, 0.0};
// The circle-column leader (8 m radius at 0.5 m/s, counter-clockwise) a quarter lap on.
const control::RobotMeasurement kCircling{8.0, 8.0, M_PI / 2, 0.5, 0.0625};

// The leader at time t from its state at t0 with constant speed and yaw rate (straight line or
// circular arc), and the slot at `offset` from it: what a plan must end on.
control::VirtualFollower expected_slot(const control::RobotMeasurement& l0, double dt,
                                       const control::FormationOffset& offset) {
  control::RobotMeasurement l = l0;
  if (l0.yaw_rate_radps == 0.0) {
    l.x_m += l0.speed_mps * dt * std::cos(l0.heading_rad);
    l.y_m += l0.speed_mps * dt * std::sin(l0.heading_rad);
  } else {
    // Around the centre of the circle, radius v / w to the left of the heading.
    const double r = l0.speed_mps / l0.yaw_rate_radps;
    const double cx = l0.x_m - r * std::sin(l0.heading_rad),
                 cy = l0.y_m + r * std::cos(l0.heading_rad);
    l.heading_rad = l0.heading_rad + l0.yaw_rate_radps * dt;
    l.x_m = cx + r * std::sin(l.heading_rad);
    l.y_m = cy - r * std::cos(l.heading_rad);
  }
  return control::virtual_follower(l, offset, kBlend);
}

const TransitionParams kParams{};  // the defaults are config/controllers.yaml's

// Checks every planned path of `tr` for `plan` from `fleet` (see the test names below).
void expect_drivable_and_on_slot(const Transition& tr, const Plan& plan, const Fleet& fleet,
                                 const control::RobotMeasurement& leader) {
  const double t0 = tr.t0_s;
  for (const Assignment& a : plan.assignments) {
    const TransitionPath* p = tr.find(a.follower_id);
    ASSERT_NE(p, nullptr) << a.follower_id;
    // It starts where the robot is, moving as it moves.
    const control::RobotMeasurement& s = fleet.states.at(a.follower_id);
    const auto start = p->at(t0);
    EXPECT_NEAR(start.x_m, s.x_m, 1e-9);
    EXPECT_NEAR(start.y_m, s.y_m, 1e-9);
    EXPECT_NEAR(control::wrap_angle(start.heading_rad - s.heading_rad), 0.0, 1e-9);
    EXPECT_NEAR(start.speed_mps, s.speed_mps, 1e-9);
    // It ends on the slot, which moves on with the leader.
    const auto end = p->at(p->end_s()), slot = expected_slot(leader, p->end_s() - t0, a.offset);
    EXPECT_NEAR(end.x_m, slot.x_m, 1e-6) << a.follower_id;
    EXPECT_NEAR(end.y_m, slot.y_m, 1e-6) << a.follower_id;
    EXPECT_NEAR(control::wrap_angle(end.heading_rad - slot.heading_rad), 0.0, 1e-6);
    EXPECT_NEAR(end.speed_mps, slot.speed_mps, 1e-6);
    // Drivable: the position moves only along the heading, at the stated signed speed (no
    // sideways motion, the nonholonomic constraint), continuously, within the limits.
    constexpr double kDt = 1e-3;
    double worst_side = 0.0, worst_along = 0.0, fastest = 0.0, hardest = 0.0, quickest_turn = 0.0;
    for (double t = t0 + kDt; t < p->end_s() - kDt; t += kDt) {
      const auto a0 = p->at(t - kDt), a1 = p->at(t), a2 = p->at(t + kDt);
      const double vx = (a2.x_m - a0.x_m) / (2 * kDt), vy = (a2.y_m - a0.y_m) / (2 * kDt);
      const double c = std::cos(a1.heading_rad), sn = std::sin(a1.heading_rad);
      worst_side = std::max(worst_side, std::abs(-sn * vx + c * vy));
      worst_along = std::max(worst_along, std::abs(c * vx + sn * vy - a1.speed_mps));
      fastest = std::max(fastest, std::abs(a1.speed_mps));
      hardest = std::max(hardest, std::abs(a2.speed_mps - a0.speed_mps) / (2 * kDt));
      quickest_turn =
          std::max(quickest_turn,
                   std::abs(control::wrap_angle(a2.heading_rad - a0.heading_rad)) / (2 * kDt));
    }
    std::printf(
        "[ measured ] robot %u: ends %.2f s after the switch; worst sideways %.1e m/s, "
        "speed mismatch %.1e m/s; fastest %.2f m/s, accel %.2f m/s^2, yaw rate %.2f rad/s\n",
        a.follower_id, p->end_s() - t0, worst_side, worst_along, fastest, hardest, quickest_turn);
    EXPECT_LT(worst_side, 1e-4);  // finite differences over 1 ms
    EXPECT_LT(worst_along, 2e-3);
    EXPECT_LE(fastest, kParams.max_speed_mps + 1e-9);
    // The brake's peak is brake_mps2; the curve's sample intervals have constant acceleration
    // within max_accel_mps2; the merge ramps to the slot's speed over merge_time_s (peak
    // 1.5 v / T).
    EXPECT_LE(hardest, std::max({kParams.brake_mps2, kParams.max_accel_mps2,
                                 1.5 * 0.5 / kParams.merge_time_s}) +
                           0.02);
    if (start.speed_mps != 0.0) {
      EXPECT_GT(hardest, 0.98 * kParams.brake_mps2);  // the brake reaches its peak
    }
    // The curvature cap: yaw rate from heading change per sample interval.
    EXPECT_LE(quickest_turn, kParams.max_yaw_rate_radps * 1.05 + leader.yaw_rate_radps);
  }
}

// The smallest gap between any two planned outlines (and the leader's), sampled every 10 ms.
double smallest_gap(const Transition& tr, const control::RobotMeasurement& leader, double until) {
  double smallest = INFINITY;
  for (double t = tr.t0_s; t <= until; t += 0.01) {
    std::vector<control::VirtualFollower> poses;
    const auto l = expected_slot(leader, t - tr.t0_s, {0.0, 0.0});
    poses.push_back(l);
    for (const auto& p : tr.paths) poses.push_back(p.at(t));
    for (std::size_t i = 0; i < poses.size(); ++i)
      for (std::size_t j = i + 1; j < poses.size(); ++j)
        smallest =
            std::min(smallest, footprint_clearance(kParams.footprint, poses[i].x_m, poses[i].y_m,
                                                   poses[i].heading_rad, poses[j].x_m, poses[j].y_m,
                                                   poses[j].heading_rad));
  }
  return smallest;
}

TEST(Transition, LineToColumnBehindAStraightLeaderIsDrivableAndEndsOnTheSlots) {
  const Fleet fleet = on_slots(kStraight, line());
  const auto tr = plan_transition(column(), 20.0, fleet.lookup(), kParams, kBlend);
  ASSERT_TRUE(tr.has_value());
  expect_drivable_and_on_slot(*tr, column(), fleet, kStraight);
  // The goal is 15 s to within 0.1 m; the plan leaves the controller room.
  EXPECT_LT(tr->end_s - 20.0, 13.0);
  // The far follower (7 m abeam to 10.5 m behind) cannot get there forward in time: the slot
  // is 3 m behind its start 15 s on (0.5 m/s x 15 s - 10.5 m); it reverses.
  EXPECT_LT(tr->find(3)->at(22.0).speed_mps, 0.0);
}

TEST(Transition, PlannedOutlinesKeepTheClearance) {
  const Fleet fleet = on_slots(kStraight, line());
  const auto tr = plan_transition(column(), 20.0, fleet.lookup(), kParams, kBlend);
  ASSERT_TRUE(tr.has_value());
  // The planner checks every check_step_s (0.1 s); between its samples the gap may dip a little
  // below the planned 0.45 m, never to the 0.3 m safety distance.
  const double gap = smallest_gap(*tr, kStraight, tr->end_s + 5.0);
  std::printf("[ measured ] smallest planned gap between outlines %.3f m (planned %.2f m)\n", gap,
              kParams.clearance_m);
  EXPECT_GT(gap, kParams.clearance_m - 0.05);
}

TEST(Transition, ColumnBackToLineIsPlannedToo) {
  const Fleet fleet = on_slots(kStraight, column());
  const auto tr = plan_transition(line(), 20.0, fleet.lookup(), kParams, kBlend);
  ASSERT_TRUE(tr.has_value());
  expect_drivable_and_on_slot(*tr, line(), fleet, kStraight);
  EXPECT_GT(smallest_gap(*tr, kStraight, tr->end_s + 5.0), kParams.clearance_m - 0.05);
}

TEST(Transition, OnACircleTheSlotsArePredictedAlongTheArc) {
  const Fleet fleet = on_slots(kCircling, line());
  const auto tr = plan_transition(column(), 20.0, fleet.lookup(), kParams, kBlend);
  ASSERT_TRUE(tr.has_value());
  expect_drivable_and_on_slot(*tr, column(), fleet, kCircling);
}

TEST(Transition, FollowersAlreadyOnTheirSlotsKeepStation) {
  const Fleet fleet = on_slots(kStraight, line());
  const auto tr = plan_transition(line(), 20.0, fleet.lookup(), kParams, kBlend);
  ASSERT_TRUE(tr.has_value());
  for (const auto& p : tr->paths) EXPECT_EQ(p.kind(), TransitionPath::Kind::kLive) << p.id();
  EXPECT_EQ(tr->end_s, 20.0);
}

TEST(Transition, AFollowerFacingAwayTurnsOnTheSpotFirst) {
  // Follower 1 faces against the leader, reversing at 0.5 m/s (so still moving along the
  // leader): no single S-curve joins its heading to its slot's, so it brakes, turns on the
  // spot to the slot's heading, and then drives its curve.
  Fleet fleet = on_slots(kStraight, line());
  fleet.states[1].heading_rad = M_PI;
  fleet.states[1].speed_mps = -0.5;
  const auto tr = plan_transition(column(), 20.0, fleet.lookup(), kParams, kBlend);
  ASSERT_TRUE(tr.has_value());
  expect_drivable_and_on_slot(*tr, column(), fleet, kStraight);
  const TransitionPath& p = *tr->find(1);
  // The brake takes 1.5 v / brake_mps2 = 0.3 s; then, over the turn, the robot stays put.
  const auto after_brake = p.at(20.0 + 1.5 * 0.5 / kParams.brake_mps2 + 1e-6);
  bool turned = false;
  for (double t = 20.4; t < 23.0; t += 0.1) {
    const auto q = p.at(t);
    EXPECT_NEAR(q.x_m, after_brake.x_m, 1e-9) << t;
    EXPECT_NEAR(q.y_m, after_brake.y_m, 1e-9) << t;
    EXPECT_EQ(q.speed_mps, 0.0) << t;
    turned = turned || std::abs(control::wrap_angle(q.heading_rad - M_PI)) > 1.0;
  }
  EXPECT_TRUE(turned);
}

TEST(Transition, OnItsSlotButFacingAwayIsNotOnItsSlot) {
  // Issue 14's seed 228: 0.12 m from its slot but facing 132 degrees away. Taken for on its
  // slot by distance alone, its live station keeping swung it out across its neighbour; its
  // heading makes it plan a path (turn on the spot, curve, merge) clear of the others. As
  // there, the approach from the starts: the leader at rest.
  const control::RobotMeasurement resting{10.0, 0.0, 0.0, 0.0, 0.0};
  Fleet fleet = on_slots(resting, column());
  fleet.states[2].x_m += 0.12;
  fleet.states[2].heading_rad = 132 * kDeg;
  fleet.states[2].speed_mps = 0.0;
  fleet.states[3].heading_rad += 0.9 * kParams.at_slot_heading_rad;  // within the limit: live
  const auto tr = plan_transition(column(), 20.0, fleet.lookup(), kParams, kBlend);
  ASSERT_TRUE(tr.has_value());
  EXPECT_EQ(tr->find(1)->kind(), TransitionPath::Kind::kLive);
  EXPECT_EQ(tr->find(2)->kind(), TransitionPath::Kind::kPlanned);
  EXPECT_EQ(tr->find(3)->kind(), TransitionPath::Kind::kLive);
  // Its path starts where it is, facing where it faces, and ends on its slot, heading as the
  // slot heads.
  const TransitionPath& p = *tr->find(2);
  const control::RobotMeasurement& s2 = fleet.states.at(2);
  EXPECT_GT(p.end_s(), 20.0);
  EXPECT_NEAR(p.at(20.0).x_m, s2.x_m, 1e-9);
  EXPECT_NEAR(control::wrap_angle(p.at(20.0).heading_rad - s2.heading_rad), 0.0, 1e-9);
  const auto end = p.at(p.end_s()),
             slot = expected_slot(resting, 0.0, column().assignments[1].offset);
  EXPECT_NEAR(end.x_m, slot.x_m, 1e-6);
  EXPECT_NEAR(end.y_m, slot.y_m, 1e-6);
  EXPECT_NEAR(control::wrap_angle(end.heading_rad - slot.heading_rad), 0.0, 1e-6);
  EXPECT_GE(smallest_gap(*tr, resting, p.end_s()), kParams.clearance_m - 1e-6);
}

TEST(Transition, ASmallerClearanceIsTriedBeforeThereIsNoPlan) {
  // Where no path keeps the scenario's clearance the same search runs again with smaller ones
  // (down to min_clearance_m): the plan it finds keeps the one it was made with. A clearance
  // no path of this start can keep (followers 1 and 2 must pass each other on the way) makes
  // the point: with the fallback it is planned at a smaller one, without it there is none.
  Fleet fleet = on_slots(kStraight, line());
  TransitionParams strict = kParams;
  strict.clearance_m = 2.5;
  strict.min_clearance_m = 2.5;  // no fallback
  const auto none = plan_transition(column(), 20.0, fleet.lookup(), strict, kBlend);
  TransitionParams relaxed = strict;
  relaxed.min_clearance_m = kParams.clearance_m;
  const auto tr = plan_transition(column(), 20.0, fleet.lookup(), relaxed, kBlend);
  EXPECT_FALSE(none.has_value());
  ASSERT_TRUE(tr.has_value());
  EXPECT_LT(tr->clearance_m, strict.clearance_m);
  EXPECT_GE(tr->clearance_m, kParams.clearance_m - 1e-9);
  expect_drivable_and_on_slot(*tr, column(), fleet, kStraight);
  EXPECT_GE(smallest_gap(*tr, kStraight, tr->end_s), std::min(tr->clearance_m, 1.0) - 1e-3);
}

TEST(Transition, WithoutTheLeaderThereIsNoPlan) {
  Fleet fleet = on_slots(kStraight, line());
  fleet.states.erase(0);
  EXPECT_FALSE(plan_transition(column(), 20.0, fleet.lookup(), kParams, kBlend).has_value());
}

TEST(Transition, PlansRepeatExactly) {
  // Every agent plans the whole formation from the same world sample: they must agree bit for
  // bit, or their paths would not be the ones checked against each other.
  const Fleet fleet = on_slots(kStraight, line());
  const auto a = plan_transition(column(), 20.0, fleet.lookup(), kParams, kBlend);
  const auto b = plan_transition(column(), 20.0, fleet.lookup(), kParams, kBlend);
  ASSERT_TRUE(a && b);
  for (std::uint32_t id = 1; id <= 3; ++id)
    for (double t = 20.0; t < a->end_s + 1.0; t += 0.37) {
      EXPECT_EQ(a->find(id)->at(t).x_m, b->find(id)->at(t).x_m);
      EXPECT_EQ(a->find(id)->at(t).heading_rad, b->find(id)->at(t).heading_rad);
    }
}

// A follower's agent that plans its transitions (the loader's settings for the fuzzy follower).
RobotAgent planning_agent(std::uint32_t id) {
  AgentSpec spec;
  spec.id = id;
  spec.follower = {5.0, 0.5, 20.0, 20.0, {0.1, kBlend, true, 2.0, 0.05}};
  spec.follower_rules = std::make_shared<control::FollowerRules>(
      control::FollowerRules::load(std::string(ECHELON_CONFIG_DIR) + "/rules"));
  spec.transition = kParams;
  // The robot's own velocity loop (its brake): left zero, it made NaN torques, which the agent
  // now refuses to send.
  spec.loop = test::velocity_loop_params();
  return RobotAgent(spec);
}

// The line at t = 0, the column from t = 20 s (line-to-column's schedule).
std::vector<Plan> line_then_column() {
  std::vector<Plan> plans = {line(), column()};
  plans[1].switch_time_s = 20.0;
  return plans;
}

// The leader (straight, from kStraight at 20 s) and every follower exactly where `tr` has it at t.
Fleet on_paths(const Transition& tr, double t) {
  Fleet f;
  f.states[0] = {kStraight.x_m + (t - 20.0) * kStraight.speed_mps, 0.0, 0.0, kStraight.speed_mps,
                 0.0};
  for (const auto& path : tr.paths) {
    const auto p = path.at(t);
    f.states[path.id()] = {p.x_m, p.y_m, p.heading_rad, p.speed_mps, 0.0};
  }
  return f;
}

// The agent under test and what the others tell it over a perfect network: their pose of
// tick k - 1 reaches it at tick k, offering their state at `input_tick` for `plan`.
struct Harness {
  explicit Harness(std::uint32_t self)
      : agent(planning_agent(self)), view(self, {0, 1, 2, 3}, {}, 0.02), self(self) {}
  void tell(const Fleet& fleet, std::uint64_t k, const Plan& plan, std::uint64_t input_tick,
            const Fleet& input) {
    for (const auto& [id, s] : fleet.states)
      if (id != self) {
        PoseSample p;
        p.robot = id;
        p.tick = k;
        p.state = s;
        p.epoch = plan.epoch;
        p.input_tick = input_tick;
        p.input_state = input.states.at(id);
        // Their state at the switch: the input, while no replan has been asked for.
        const auto switch_tick =
            static_cast<std::uint64_t>(std::llround(plan.switch_time_s / 0.02));
        if (input_tick == switch_tick) at_switch[plan.epoch] = input;
        const auto known = at_switch.find(plan.epoch);
        p.switch_state = (known != at_switch.end() ? known->second : input).states.at(id);
        view.receive(p);
      }
  }
  Decision decide(std::uint64_t k, const Fleet& fleet, const Plan& plan) {
    view.advance(k);
    return agent.decide(k, 0.02 * static_cast<double>(k), 0.02, fleet.states.at(self), view, &plan);
  }
  RobotAgent agent;
  PeerView view;
  std::uint32_t self;
  std::map<std::uint32_t, Fleet> at_switch;  // per epoch: what the others offer of the switch
};

TEST(Transition, AnAgentPlansOnceEveryRobotHasOfferedItsStateAtTheSwitchTick) {
  const std::vector<Plan> plans = line_then_column();
  const Fleet fleet = on_slots(kStraight, line());
  Harness h(3);
  // A plan already in force when the agent starts (here at 19.98 s, tick 999) is not planned:
  // the others planned it from states this agent never offered. It says so.
  EXPECT_EQ(h.decide(999, fleet, plans[0]).switched, Decision::Switch::kMissedSwitchTick);
  h.tell(fleet, 999, plans[0], 0, fleet);
  // The switch tick (20 s): it offers its own state then, and brakes until it has the others'.
  Decision d = h.decide(1000, fleet, plans[1]);
  EXPECT_EQ(d.switched, Decision::Switch::kNone);
  EXPECT_EQ(d.pose.epoch, 2u);
  EXPECT_EQ(d.pose.input_tick, 1000u);
  EXPECT_EQ(d.pose.input_state.x_m, fleet.states.at(3).x_m);
  // One tick later their offers of the switch tick have come: it plans from them.
  h.tell(fleet, 1000, plans[1], 1000, fleet);
  d = h.decide(1001, fleet, plans[1]);
  EXPECT_EQ(d.switched, Decision::Switch::kPlanned);
  const auto expected = plan_transition(plans[1], 20.0, fleet.lookup(), kParams, kBlend);
  EXPECT_EQ(d.on_slot_s, expected->find(3)->end_s());
  EXPECT_EQ(d.plan_end_s, expected->end_s);
  EXPECT_EQ(d.input_tick, 1000u);
  h.tell(fleet, 1001, plans[1], 1000, fleet);
  EXPECT_EQ(h.decide(1002, fleet, plans[1]).switched, Decision::Switch::kNone);  // said once
}

TEST(Transition, AnAgentPlansFromTheOffersNotFromWhatItReadsLater) {
  // The others move on after the switch; the plan still comes from their states at the switch
  // tick, which they keep offering: the same input for every agent, whenever it hears it.
  const std::vector<Plan> plans = line_then_column();
  const Fleet at_switch = on_slots(kStraight, line());
  Fleet later = at_switch;
  for (auto& [id, s] : later.states) s.x_m += 0.3;
  Harness h(3);
  h.decide(999, at_switch, plans[0]);
  h.decide(1000, at_switch, plans[1]);
  h.tell(later, 1004, plans[1], 1000, at_switch);  // the first samples to arrive: tick 1004
  const Decision d = h.decide(1005, later, plans[1]);
  EXPECT_EQ(d.switched, Decision::Switch::kPlanned);
  const auto expected = plan_transition(plans[1], 20.0, at_switch.lookup(), kParams, kBlend);
  EXPECT_EQ(d.plan_end_s, expected->end_s);
}

TEST(Transition, AnAgentStillWaitingForTheSwitchPlansItBeforeAReplanAskedMeanwhile) {
  // Robot 1's first samples of the new plan come late, when robot 3 has already asked for a
  // replan from tick 1040. Robot 1 still plans the switch from everyone's switch-tick states
  // (what the others planned), then the replan: never a plan of its own making.
  const std::vector<Plan> plans = line_then_column();
  const Fleet at_switch = on_slots(kStraight, line());
  Fleet at_1040 = at_switch;
  for (auto& [id, s] : at_1040.states) s.x_m += 0.2;
  Harness h(1);
  h.decide(999, at_switch, plans[0]);
  h.decide(1000, at_switch, plans[1]);
  h.at_switch[2] = at_switch;  // what the others offer of the switch
  h.tell(at_1040, 1050, plans[1], 1040, at_1040);
  Decision d = h.decide(1051, at_1040, plans[1]);
  EXPECT_EQ(d.switched, Decision::Switch::kPlanned);
  EXPECT_EQ(d.input_tick, 1000u);
  EXPECT_EQ(d.plan_end_s,
            plan_transition(plans[1], 20.0, at_switch.lookup(), kParams, kBlend)->end_s);
  EXPECT_EQ(d.pose.input_tick, 1040u);  // and it offers its own state for the replan
  h.tell(at_1040, 1051, plans[1], 1040, at_1040);
  Fleet input = at_1040;
  input.states[1] = d.pose.input_state;  // its own offer: the first state it has after 1040
  d = h.decide(1052, at_1040, plans[1]);
  EXPECT_EQ(d.switched, Decision::Switch::kReplanned);
  EXPECT_EQ(d.input_tick, 1040u);
  const auto again = plan_transition(plans[1], 1040 * 0.02, input.lookup(), kParams, kBlend);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(d.plan_end_s, again->end_s);
}

TEST(Transition, AnAgentPlansTheStartingFormationFromTheFirstTick) {
  // At t = 0 every robot offers its start: the approach from the starts is a transition like
  // any other. Follower 3 starts 2 m short of its slot, at rest.
  std::vector<Plan> plans = {line()};
  Fleet fleet = on_slots({0.0, 0.0, 0.0, 0.0, 0.0}, line());
  fleet.states[3].x_m -= 2.0;
  Harness h(3);
  EXPECT_EQ(h.decide(0, fleet, plans[0]).switched, Decision::Switch::kNone);
  h.tell(fleet, 0, plans[0], 0, fleet);
  const Decision d = h.decide(1, fleet, plans[0]);
  EXPECT_EQ(d.switched, Decision::Switch::kPlanned);
  EXPECT_GT(d.on_slot_s, 0.0);
}

TEST(Transition, AnAgentThatMissedTheSwitchTickSwitchesAtOnceAndStillOffersItsState) {
  // Its states at a later tick are not the ones the others planned from: its own plan would
  // not be the one they checked theirs against. The others wait for its offer, so it makes one.
  const std::vector<Plan> plans = line_then_column();
  const Fleet fleet = on_slots(kStraight, line());
  Harness h(3);
  h.decide(999, fleet, plans[0]);
  const Decision d = h.decide(1002, fleet, plans[1]);
  EXPECT_EQ(d.switched, Decision::Switch::kMissedSwitchTick);
  EXPECT_EQ(d.pose.input_tick, 1000u);
}

TEST(Transition, AnAgentThatNeverHearsEveryOfferSwitchesAtOnceAfterTheLimit) {
  const std::vector<Plan> plans = line_then_column();
  const Fleet fleet = on_slots(kStraight, line());
  Harness h(3);
  h.decide(999, fleet, plans[0]);
  h.decide(1000, fleet, plans[1]);
  // Their poses come, but no offer for the new plan (they say they are on the old one):
  // kParams.input_timeout_s (2 s, 100 ticks) later it gives up.
  std::uint64_t k = 1001;
  Decision d;
  for (; k < 1200; ++k) {
    h.tell(fleet, k - 1, plans[0], 0, fleet);
    d = h.decide(k, fleet, plans[1]);
    if (d.switched != Decision::Switch::kNone) break;
    EXPECT_EQ(d.status, control::CommandStatus::kOk);  // braking, as a planned path begins
  }
  EXPECT_EQ(d.switched, Decision::Switch::kNoInput);
  EXPECT_EQ(k, 1000u + 101u);
}

TEST(Transition, AFollowerPushedOffItsPathIsNamedWithHowFar) {
  const Fleet fleet = on_slots(kStraight, line());
  const auto tr = plan_transition(column(), 20.0, fleet.lookup(), kParams, kBlend);
  ASSERT_TRUE(tr.has_value());
  // Everyone exactly on its path at t = 23 s: nobody strayed.
  const double t = 23.0;
  Fleet moved = on_paths(*tr, t);
  EXPECT_FALSE(tr->strayed(t, moved.lookup(), 0.15).has_value());
  // Robot 2 pushed 0.3 m sideways, robot 3 0.2 m: robot 2 is named, with 0.3 m.
  moved.states[2].y_m += 0.3;
  moved.states[3].x_m -= 0.2;
  const auto stray = tr->strayed(t, moved.lookup(), 0.15);
  ASSERT_TRUE(stray.has_value());
  EXPECT_EQ(stray->id, 2u);
  EXPECT_NEAR(stray->error_m, 0.3, 1e-12);
  // A follower past the end of its path is on its slot, not on a path to stray from.
  EXPECT_FALSE(tr->strayed(tr->end_s + 1.0, moved.lookup(), 0.15).has_value());
}

TEST(Transition, AStrayedFollowerAsksForAReplanAndEveryoneReplansFromThatTick) {
  const std::vector<Plan> plans = line_then_column();
  const Fleet fleet = on_slots(kStraight, line());
  Harness h1(1), h3(3);
  for (Harness* h : {&h1, &h3}) {
    h->decide(999, fleet, plans[0]);
    h->decide(1000, fleet, plans[1]);
    h->tell(fleet, 1000, plans[1], 1000, fleet);
    ASSERT_EQ(h->decide(1001, fleet, plans[1]).switched, Decision::Switch::kPlanned);
  }
  const auto tr = plan_transition(plans[1], 20.0, fleet.lookup(), kParams, kBlend);
  // At 22 s (tick 1100) robot 3 is 0.4 m behind where its path has it (everyone else on theirs).
  Fleet later = on_paths(*tr, 22.0);
  later.states[3].x_m -= 0.4 * std::cos(later.states[3].heading_rad);
  later.states[3].y_m -= 0.4 * std::sin(later.states[3].heading_rad);
  for (Harness* h : {&h1, &h3}) h->tell(later, 1099, plans[1], 1000, fleet);
  // Robot 3 sees it on itself and offers its state of tick 1100; robot 1 does not know yet.
  const Decision asked = h3.decide(1100, later, plans[1]);
  EXPECT_EQ(asked.pose.input_tick, 1100u);
  EXPECT_EQ(h1.decide(1100, later, plans[1]).pose.input_tick, 1000u);
  // Robot 1 hears robot 3's request and offers its state of that tick (kept, not the newest).
  Fleet input = later;  // what everyone offers for tick 1100
  PoseSample from3;
  from3.robot = 3;
  from3.tick = 1100;
  from3.state = later.states.at(3);
  from3.epoch = 2;
  from3.input_tick = 1100;
  from3.input_state = later.states.at(3);
  from3.switch_state = fleet.states.at(3);
  h1.view.receive(from3);
  h1.tell(later, 1100, plans[1], 1000, fleet);  // the others' (robot 3's is in already)
  Fleet moved = later;
  moved.states[1].x_m += 0.01;
  const Decision heard = h1.decide(1101, moved, plans[1]);
  EXPECT_EQ(heard.pose.input_tick, 1100u);
  EXPECT_EQ(heard.pose.input_state.x_m, later.states.at(1).x_m);
  // Once everyone's offers for tick 1100 are in, both replan: the same plan, from that tick.
  h1.tell(moved, 1101, plans[1], 1100, input);
  h3.tell(moved, 1101, plans[1], 1100, input);
  const Decision d1 = h1.decide(1102, moved, plans[1]);
  const Decision d3 = h3.decide(1102, moved, plans[1]);
  EXPECT_EQ(d1.switched, Decision::Switch::kReplanned);
  EXPECT_EQ(d3.switched, Decision::Switch::kReplanned);
  EXPECT_EQ(d3.strayed_id, 3u);  // the one that asked says so, and how far
  EXPECT_NEAR(d3.strayed_m, 0.4, 1e-9);
  const auto again = plan_transition(plans[1], 22.0, input.lookup(), kParams, kBlend);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(d1.plan_end_s, again->end_s);
  EXPECT_EQ(d3.plan_end_s, again->end_s);
  EXPECT_EQ(d1.input_tick, 1100u);
  // Not again within replan_interval_s, however far robot 3 still is.
  h3.tell(moved, 1102, plans[1], 1100, input);
  EXPECT_EQ(h3.decide(1103, later, plans[1]).switched, Decision::Switch::kNone);
}

}  // namespace
}  // namespace echelon::formation
