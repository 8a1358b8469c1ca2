// The safety filter's cost per tick (formation/safety.hpp) against one follower update in the
// same run: a robot in formation (peers 3.5 m away: nothing within reach), a peer within reach
// that the command keeps clear of (one braking rollout), and a command that must be changed
// (the search). docs/benchmarks.md has the figures.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "echelon/controllers/follower.hpp"
#include "echelon/formation/safety.hpp"
#include "echelon/simulator/robot_model.hpp"

namespace {

using namespace echelon;

control::VelocityLoopParams table1_loop() {
  const sim::RobotModel m(sim::RobotParams::table1());
  const auto& k = m.reduced();
  return {k.mass_u, k.inertia_w, k.mcd, m.r(), m.b(), m.max_torque_nm(), 4.0, 4.0};
}

formation::SafetyFilter make_filter() {
  formation::SafetyParams p;
  p.enabled = true;
  return formation::SafetyFilter(p, table1_loop(), {2.0, 1.5}, 0.02);
}

void run(benchmark::State& state, const control::RobotMeasurement& own,
         const control::WheelTorqueCommand& nominal,
         const std::vector<formation::SafetyPeer>& peers, bool expect_filtered) {
  const auto f = make_filter();
  if (f.filter(own, nominal, peers).filtered != expect_filtered) {
    state.SkipWithError("the case is not what it says");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(f.filter(own, nominal, peers));
}

void BM_SafetyInFormation(benchmark::State& state) {
  run(state, {0, 0, 0, 0.6, 0.05}, {1.0, 1.1},
      {{1, {3.5, 0, 0, 0.6, 0.05}, 0.02, {}},
       {2, {-3.5, 0, 0, 0.6, 0.05}, 0.02, {}},
       {3, {0, 3.5, 0, 0.6, 0.05}, 0.02, {}}},
      false);
}

void BM_SafetyPeerInReach(benchmark::State& state) {
  // Side by side, 2.3 m apart (0.8 m between outlines), both at 0.6 m/s: checked, safe.
  run(state, {0, 0, 0, 0.6, 0.0}, {0.5, 0.5}, {{1, {0, 2.3, 0, 0.6, 0.0}, 0.02, {}}}, false);
}

void BM_SafetyChangesTheCommand(benchmark::State& state) {
  // Head on, 3.2 m apart at 1 m/s each, the command still accelerating: the search.
  run(state, {0, 0, 0, 1.0, 0.0}, {2.0, 2.0}, {{1, {3.2, 0.1, M_PI, 1.0, 0.0}, 0.02, {}}}, true);
}

void BM_FollowerUpdate(benchmark::State& state) {
  control::FollowerController c({5.0, 0.5, 20.0, 20.0, {0.1, 0.05, true, 2.0, 0.05}},
                                control::FollowerRules::load(ECHELON_CONFIG_DIR "/rules"));
  const control::RobotMeasurement own{0.3, -0.2, 0.1, 0.5, 0.02}, leader{4.0, 0.3, 0.05, 0.6, 0.03};
  for (auto _ : state) benchmark::DoNotOptimize(c.update(own, leader, 0.0, {3.5, M_PI}, 0.02));
}

}  // namespace

BENCHMARK(BM_FollowerUpdate);
BENCHMARK(BM_SafetyInFormation);
BENCHMARK(BM_SafetyPeerInReach);
BENCHMARK(BM_SafetyChangesTheCommand);
BENCHMARK_MAIN();
