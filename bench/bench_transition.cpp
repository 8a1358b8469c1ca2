// Planning a formation transition (formation/transition.hpp), which every follower's agent does
// once at a switch inside one control tick, against the follower's own per-tick update (the
// paper's controller) in the same run: the ratio says how many ticks of computing a switch
// costs (docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

#include "echelon/controllers/follower.hpp"
#include "echelon/formation/transition.hpp"

namespace {

using namespace echelon;

constexpr double kBlend = 0.05;

formation::Plan star(std::uint32_t epoch, std::initializer_list<std::pair<double, double>> slots) {
  formation::Plan p;
  p.epoch = epoch;
  std::uint32_t id = 1;
  for (const auto& [distance, angle_deg] : slots)
    p.assignments.push_back({id++, 0, {distance, angle_deg * M_PI / 180.0}});
  return p;
}

// The leader and the followers on the slots of `from`, then the plan into `to`.
void plan_switch(benchmark::State& state, const control::RobotMeasurement& leader,
                 const formation::Plan& from, const formation::Plan& to) {
  std::map<std::uint32_t, control::RobotMeasurement> states{{0, leader}};
  for (const auto& a : from.assignments) {
    const auto vf = control::virtual_follower(leader, a.offset, kBlend);
    // A settled follower's heading is off its slot's by a little (0.01 rad), as in the runs.
    states[a.follower_id] = {vf.x_m, vf.y_m, vf.heading_rad + 0.01, vf.speed_mps,
                             leader.yaw_rate_radps};
  }
  const formation::StateLookup lookup = [&](std::uint32_t id) -> const control::RobotMeasurement* {
    const auto it = states.find(id);
    return it == states.end() ? nullptr : &it->second;
  };
  const formation::TransitionParams params;
  for (auto _ : state) {
    auto tr = formation::plan_transition(to, 20.0, lookup, params, kBlend);
    if (!tr) state.SkipWithError("no plan");
    benchmark::DoNotOptimize(tr);
  }
}

const control::RobotMeasurement kStraight{10.0, 0.0, 0.0, 0.5, 0.0};
const control::RobotMeasurement kCircling{8.0, 8.0, M_PI / 2, 0.5, 0.0625};
const formation::Plan kLine = star(1, {{3.5, 90}, {3.5, -90}, {7.0, 90}});
const formation::Plan kColumn = star(2, {{3.5, 180}, {7.0, 180}, {10.5, 180}});

// Five followers: one order, the farthest to go first (config/formations/line.yaml, column.yaml).
const formation::Plan kLineFive =
    star(1, {{3.5, 90}, {3.5, -90}, {7.0, 90}, {7.0, -90}, {10.5, 90}});
const formation::Plan kColumnFive =
    star(2, {{3.5, 180}, {7.0, 180}, {10.5, 180}, {14.0, 180}, {17.5, 180}});

void BM_PlanLineToColumn(benchmark::State& s) { plan_switch(s, kStraight, kLine, kColumn); }
void BM_PlanLineToColumnFive(benchmark::State& s) {
  plan_switch(s, kStraight, kLineFive, kColumnFive);
}
BENCHMARK(BM_PlanLineToColumnFive)->Unit(benchmark::kMillisecond);
void BM_PlanColumnToLine(benchmark::State& s) { plan_switch(s, kStraight, kColumn, kLine); }
void BM_PlanLineToColumnOnACircle(benchmark::State& s) {
  plan_switch(s, kCircling, kLine, kColumn);
}
BENCHMARK(BM_PlanLineToColumn)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanColumnToLine)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PlanLineToColumnOnACircle)->Unit(benchmark::kMillisecond);

// Baseline: one tick of the paper's follower (geometry, planner, five fuzzy systems).
void BM_FollowerTick(benchmark::State& state) {
  control::FollowerController c(
      {5.0, 0.5, 20.0, 20.0, {0.1, kBlend, true, 2.0, 0.05}},
      control::FollowerRules::load(std::string(ECHELON_CONFIG_DIR) + "/rules"));
  const control::RobotMeasurement own{6.0, 0.5, 0.1, 0.45, 0.0};
  for (auto _ : state) benchmark::DoNotOptimize(c.update(own, kStraight, 0.0, {3.5, M_PI}, 0.02));
}
BENCHMARK(BM_FollowerTick)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
