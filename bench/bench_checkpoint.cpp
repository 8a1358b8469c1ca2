// The simulator's per-tick checkpoint (services/common/checkpoint.hpp) against the tick it
// belongs to: one control period of the fleet's physics (20 RK4 steps a robot) in the same run.
// The ratio is the share of the simulator's own work the checkpoint adds (docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <filesystem>

#include "echelon/common/checkpoint.hpp"
#include "echelon/common/scenario.hpp"

namespace {

using namespace echelon;

// The README scenario's robots, `n` of them (the followers repeated).
experiment::RunSpec fleet_of(std::size_t n) {
  static const Scenario sc = load_scenario(ECHELON_SOURCE_DIR "/scenarios/circle-column.yaml");
  experiment::RunSpec spec = sc.run;
  while (spec.robots.size() < n) {
    auto r = spec.robots.back();
    r.id += 1;
    r.initial.x0_m += 2.0;
    spec.robots.push_back(r);
  }
  spec.robots.resize(n);
  return spec;
}

void BM_FleetTick(benchmark::State& state) {
  experiment::Fleet fleet(fleet_of(static_cast<std::size_t>(state.range(0))));
  for (auto _ : state) {
    for (std::size_t i = 0; i < fleet.size(); ++i) fleet.set_torque(i, sim::WheelTorque{0.5, 0.6});
    fleet.step();
    benchmark::DoNotOptimize(fleet.world().state(0));
  }
}

void BM_CheckpointWrite(benchmark::State& state) {
  experiment::Fleet fleet(fleet_of(static_cast<std::size_t>(state.range(0))));
  const auto dir =
      std::filesystem::temp_directory_path() / ("echelon-bench-cp-" + std::to_string(::getpid()));
  checkpoint::Writer writer(dir.string());
  std::uint64_t k = 0;
  for (auto _ : state) writer.write(fleet.checkpoint(k++));
  std::filesystem::remove_all(dir);
}

}  // namespace

BENCHMARK(BM_FleetTick)->Arg(4)->Arg(20)->Arg(100);
BENCHMARK(BM_CheckpointWrite)->Arg(4)->Arg(20)->Arg(100);
BENCHMARK_MAIN();
