// The monitor's view of the fleet (services/monitor/fleet_view.hpp): what the page is given.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>

#include "echelon/common/error.hpp"
#include "fleet_view.hpp"

namespace {

using echelon::monitor::Clock;
using echelon::monitor::Command;
using echelon::monitor::FleetView;
using nlohmann::json;

echelon::formation::Plan column(std::uint32_t epoch) {
  echelon::formation::Plan p;
  p.shape = "column";
  p.epoch = epoch;
  p.leader_id = 0;
  p.assignments = {{1, 0, {3.0, std::numbers::pi}}, {2, 1, {3.0, std::numbers::pi}}};
  return p;
}

FleetView fleet() {
  FleetView v({2.0, 1.5}, 0, nullptr);
  v.plan(column(1));
  v.world(10, 0.2, 1, {{0, 10, 5, 0, 1, 0}, {1, 7.5, 5, 0, 1, 0}, {2, 4, 5.2, 0, 1, 0}});
  return v;
}

TEST(FleetView, FollowersAreGivenTheirSlotBehindTheirReference) {
  const auto now = Clock::now();
  auto v = fleet();
  for (std::uint32_t id : {0u, 1u, 2u})
    v.command({id, id ? 1 : 0, id ? id - 1 : 0, 0, 0.5, 1, 0}, now);
  const json j = json::parse(v.json(now));
  EXPECT_EQ(j["tick"], 10);
  EXPECT_EQ(j["plan"]["shape"], "column");
  ASSERT_EQ(j["robots"].size(), 3u);
  // No path given: the leader has no desired position; each follower 3 m behind its reference.
  EXPECT_TRUE(j["robots"][0]["desired"].is_null());
  EXPECT_NEAR(j["robots"][1]["desired"][0].get<double>(), 7.0, 1e-6);
  EXPECT_NEAR(j["robots"][1]["desired"][1].get<double>(), 5.0, 1e-6);
  EXPECT_NEAR(j["robots"][2]["desired"][0].get<double>(), 4.5, 1e-6);
  EXPECT_EQ(j["robots"][2]["reference"], 1);
  EXPECT_EQ(j["robots"][2]["role"], 1);
  EXPECT_TRUE(j["robots"][2]["alive"].get<bool>());
}

TEST(FleetView, ARobotSilentFor2sOrUncommandedIsNotAlive) {
  const auto then = Clock::now();
  auto v = fleet();
  v.command({0, 0, 0, 0, 0, 1, 0}, then);
  v.command({1, 1, 0, 255, 0, 1, 0},
            then + std::chrono::seconds(3));  // the simulator's "no command"
  v.command({2, 1, 1, 0, 0, 1, 0}, then + std::chrono::seconds(3));
  const json j = json::parse(v.json(then + std::chrono::milliseconds(3100)));
  EXPECT_FALSE(j["robots"][0]["alive"].get<bool>());  // 3.1 s since its last command
  EXPECT_FALSE(j["robots"][1]["alive"].get<bool>());
  EXPECT_TRUE(j["robots"][2]["alive"].get<bool>());
}

TEST(FleetView, AnOlderWorldSampleDoesNotReplaceANewerOne) {
  auto v = fleet();
  v.world(9, 0.18, 1, {{0, -100, 0, 0, 0, 0}});
  const json j = json::parse(v.json(Clock::now()));
  EXPECT_EQ(j["tick"], 10);
  EXPECT_EQ(j["robots"].size(), 3u);
}

TEST(FleetView, NonFiniteValuesAreNullAndNamesAreEscaped) {
  FleetView v({2.0, 1.5}, 0, nullptr);
  auto p = column(1);
  p.shape = "a \"quoted\"\\ name";
  v.plan(p);
  v.world(1, 0.02, 1, {{0, std::nan(""), 1, 0, 0, 0}});
  const json j = json::parse(v.json(Clock::now()));  // throws if the JSON is malformed
  EXPECT_TRUE(j["robots"][0]["x"].is_null());
  EXPECT_EQ(j["plan"]["shape"], "a \"quoted\"\\ name");
  EXPECT_TRUE(j["robots"][0]["error"].is_null());  // no command heard yet
}

TEST(FleetView, AReplayOfAFolderThatIsNotAResultsFolderIsAnInputError) {
  EXPECT_THROW(echelon::monitor::replay_json("/nonexistent-results", 0.1), echelon::InputError);
}

}  // namespace
