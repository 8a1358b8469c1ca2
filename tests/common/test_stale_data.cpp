// The stale-data brake in whole runs (in process): a follower whose newest reference sample is
// older than the limit brakes and says so, whatever its controller. The limit is the follower's
// max_reference_age_s (config/controllers.yaml, 0.5 s), or with delay compensation the age it
// extrapolates over (network.compensation.max_age_s). Younger data is followed.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>

#include "echelon/common/scenario.hpp"
#include "echelon/experiment/run.hpp"

namespace echelon {
namespace {

constexpr auto kStale = static_cast<std::uint8_t>(control::CommandStatus::kBrakingStaleInput);

// Line abreast behind a straight leader (3 followers), every robot-to-robot link delayed by
// delay_ms; compensation up to max_age_s when given.
Scenario delayed(double delay_ms, std::optional<double> max_age_s, formation::ControllerKind kind) {
  Scenario sc = load_scenario(std::string(ECHELON_SOURCE_DIR) + "/tests/data/switch.yaml");
  formation::LinkImpairment im;
  im.delay_ms = delay_ms;
  sc.run.network.links = {{std::nullopt, std::nullopt, im}};
  for (auto& a : sc.run.agents) {
    a.compensation.reset();
    if (max_age_s) a.compensation = formation::CompensationParams{*max_age_s};
    if (a.id != sc.run.leader_id) a.controller = kind;
  }
  sc.run.duration_s = 10.0;
  return sc;
}

struct Follower {
  int stale = 0, ticks = 0;
  double x0 = 0, x_end = 0, error_end = 0;
};

std::map<std::uint32_t, Follower> followers(const Scenario& sc) {
  std::map<std::uint32_t, Follower> out;
  for (const auto& r : experiment::run_in_process(sc.run)) {
    if (r.robot == sc.run.leader_id) continue;
    Follower& f = out[r.robot];
    if (f.ticks++ == 0) f.x0 = r.x_m;
    f.stale += r.status == kStale;
    f.x_end = r.x_m;
    f.error_end = r.error_m;
  }
  return out;
}

TEST(StaleData, AReferenceOlderThanTheLimitBrakesTheFollower) {
  // 600 ms of delay: every sample is at least 0.6 s old when it arrives. The followers have
  // nothing to follow for the first 0.6 s (holding still, status ok), then brake on every tick
  // and stay where they started.
  for (const auto kind : {formation::ControllerKind::kFuzzy, formation::ControllerKind::kDesai})
    for (const std::optional<double> compensation : {std::optional<double>{}, std::optional(0.5)}) {
      const auto got = followers(delayed(600, compensation, kind));
      ASSERT_EQ(got.size(), 3u);
      for (const auto& [robot, f] : got) {
        EXPECT_GE(f.stale, f.ticks - 32)
            << "robot " << robot << ", compensation " << compensation.has_value();
        EXPECT_GT(f.stale, 400) << "robot " << robot;
        EXPECT_LT(std::abs(f.x_end - f.x0), 0.5) << "robot " << robot << " should not have moved";
      }
    }
}

TEST(StaleData, AYoungerReferenceIsFollowed) {
  // 400 ms without compensation, and 600 ms with compensation up to 1 s: never stale, and the
  // followers keep up with the leader (which drives 4 m in these 10 s).
  for (const auto& [delay_ms, compensation] :
       {std::pair{400.0, std::optional<double>{}}, std::pair{600.0, std::optional(1.0)}}) {
    const auto got = followers(delayed(delay_ms, compensation, formation::ControllerKind::kFuzzy));
    ASSERT_EQ(got.size(), 3u);
    for (const auto& [robot, f] : got) {
      EXPECT_EQ(f.stale, 0) << "robot " << robot << ", delay " << delay_ms;
      EXPECT_GT(f.x_end - f.x0, 3.0) << "robot " << robot << ", delay " << delay_ms;
      EXPECT_LT(f.error_end, 0.5) << "robot " << robot << ", delay " << delay_ms;
    }
  }
}

}  // namespace
}  // namespace echelon
