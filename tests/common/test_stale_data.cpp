// The stale-data brake in whole runs (in process): a follower whose newest reference sample is
// older than the follower's max_reference_age_s (config/controllers.yaml, 0.5 s) brakes and
// says so, with or without delay compensation and whatever its controller; younger data is
// followed.
#include <gtest/gtest.h>

#include <map>

#include "echelon/common/scenario.hpp"
#include "echelon/formation/run.hpp"

namespace echelon {
namespace {

constexpr auto kStale = static_cast<std::uint8_t>(control::CommandStatus::kBrakingStaleInput);

// Line abreast behind a straight leader, every robot-to-robot link delayed by delay_ms.
Scenario delayed(double delay_ms, bool compensation, formation::ControllerKind kind) {
  Scenario sc = load_scenario(std::string(ECHELON_SOURCE_DIR) + "/tests/data/switch.yaml");
  formation::LinkImpairment im;
  im.delay_ms = delay_ms;
  sc.run.network.links = {{std::nullopt, std::nullopt, im}};
  for (auto& a : sc.run.agents) {
    a.compensation.reset();
    if (compensation) a.compensation = formation::CompensationParams{10.0};
    if (a.id != sc.run.leader_id) a.controller = kind;
  }
  sc.run.duration_s = 10.0;
  return sc;
}

// Per follower: how many of its ticks braked on stale data, and how many it had.
std::map<std::uint32_t, std::pair<int, int>> stale_ticks(const Scenario& sc) {
  std::map<std::uint32_t, std::pair<int, int>> out;
  for (const auto& r : formation::run_in_process(sc.run)) {
    if (r.robot == sc.run.leader_id) continue;
    out[r.robot].first += r.status == kStale;
    ++out[r.robot].second;
  }
  return out;
}

TEST(StaleData, AReferenceOlderThanTheLimitBrakesTheFollower) {
  // 600 ms of delay: every sample is at least 0.6 s old when it arrives. The followers have
  // nothing to follow for the first 0.6 s (holding still, status ok), then brake on every tick.
  for (const auto kind : {formation::ControllerKind::kFuzzy, formation::ControllerKind::kDesai})
    for (const bool compensation : {false, true})
      for (const auto& [robot, n] : stale_ticks(delayed(600, compensation, kind))) {
        EXPECT_GE(n.first, n.second - 32) << "robot " << robot << ", compensation " << compensation;
        EXPECT_GT(n.first, 400) << "robot " << robot;
      }
}

TEST(StaleData, AYoungerReferenceIsFollowed) {
  for (const bool compensation : {false, true})
    for (const auto& [robot, n] :
         stale_ticks(delayed(400, compensation, formation::ControllerKind::kFuzzy)))
      EXPECT_EQ(n.first, 0) << "robot " << robot << ", compensation " << compensation;
}

}  // namespace
}  // namespace echelon
