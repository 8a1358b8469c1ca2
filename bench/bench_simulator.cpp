// Cost of one robot-step (RK4, torque mode) for worlds of 1 to 10000 robots, and, in the same
// binary and run, one MuJoCo step of the same robot (docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>

#include "echelon/simulator/open_loop.hpp"
#include "echelon/simulator/world.hpp"
#include "echelon/validation/mujoco_robot.hpp"

namespace {

using namespace echelon;

void BM_WorldStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const sim::RobotModel model(sim::RobotParams::table1());
  sim::World world(std::vector<sim::RobotModel>(n, model), std::vector<sim::RobotState>(n),
                   sim::InputMode::kTorque);
  for (std::size_t i = 0; i < n; ++i)
    world.set_torque(i, {0.3 + 0.001 * static_cast<double>(i % 100), 0.4});
  for (auto _ : state) {
    world.step(0.001);
    benchmark::DoNotOptimize(world.states().data());
  }
  state.counters["robot_steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WorldStep)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000);

void BM_MujocoStep(benchmark::State& state) {
  auto options =
      validation::MujocoOptions::defaults(state.range(0) ? validation::ContactApproach::kDirect
                                                         : validation::ContactApproach::kIndirect);
  options.timestep_s = 0.001;
  validation::MujocoRobot robot(sim::RobotParams::table1(), options, sim::InputMode::kTorque);
  robot.settle(0.2);
  robot.set_torque({0.3, 0.4});
  for (auto _ : state) robot.step();
  state.counters["robot_steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MujocoStep)->Arg(0)->Arg(1)->ArgName("direct");

// Accuracy at the benchmarked steps against the closed form of equal constant torques:
// x0(t) = a t^2 / 2 with a = 2 tau / (r mass_u).
void print_accuracy() {
  const sim::RobotParams params = sim::RobotParams::table1();
  const sim::RobotModel model(params);
  sim::OpenLoopInput in;
  in.torque.rows = {{0.0, {0.5, 0.5}}};
  const double t = 10.0;
  const double exact = 0.5 * (2.0 * 0.5 / (0.1 * model.reduced().mass_u)) * t * t;
  std::printf("accuracy after %.0f s of tau_l = tau_r = 0.5 N m (exact x0 = %.9f m):\n", t, exact);
  for (double dt : {0.001, 0.01}) {
    const auto ours = sim::run_open_loop(model, in, t, dt, t);
    std::printf("  echelon RK4 dt=%-6g |x0 error| = %.3e m\n", dt,
                std::abs(ours.samples.back().x0_m - exact));
  }
  for (double dt : {0.001, 0.0005}) {
    auto options = validation::MujocoOptions::defaults(validation::ContactApproach::kIndirect);
    options.timestep_s = dt;
    const auto engine = validation::run_mujoco_open_loop(params, options, in, t, t);
    std::printf("  MuJoCo       dt=%-6g |x0 error| = %.3e m\n", dt,
                std::abs(engine.samples.back().x0_m - exact));
  }
}

}  // namespace

int main(int argc, char** argv) {
  print_accuracy();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
