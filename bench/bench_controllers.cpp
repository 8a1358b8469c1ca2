// One full follower update (geometry, planner, five fuzzy systems, torque split) against the
// same five systems evaluated by fuzzylite 6.0 in the same run (docs/benchmarks.md).
#include <benchmark/benchmark.h>
#include <fl/Headers.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "echelon/controllers/follower.hpp"

namespace {

using namespace echelon;

const std::string kRules = std::string(ECHELON_CONFIG_DIR) + "/rules";
const char* kFiles[] = {"co_md.fll", "co_k.fll", "tau_mag.fll", "tau_diff.fll", "co_m.fll"};

// Inputs recorded from a plausible spread of situations (seeded), reused by every benchmark.
struct Situation {
  control::RobotMeasurement own, leader;
};
std::vector<Situation> situations() {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Situation> out(1024);
  for (auto& s : out) {
    s.own = {3 * u(rng), 3 * u(rng), M_PI * u(rng), 0.8 * u(rng), 0.3 * u(rng)};
    s.leader = {4 + 3 * u(rng), 3 * u(rng), 0.5 * u(rng), 0.5 + 0.3 * u(rng), 0.1 * u(rng)};
  }
  return out;
}

control::FollowerController make_follower() {
  return {{5.0, 0.5, 20.0, 20.0, {0.1, 0.05, true, 2.0, 0.05}},
          control::FollowerRules::load(kRules)};
}

void BM_FollowerUpdate(benchmark::State& state) {
  auto c = make_follower();
  const auto s = situations();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& x = s[i++ & 1023];
    benchmark::DoNotOptimize(c.update(x.own, x.leader, 0.0, {3.5, M_PI}, 0.02));
  }
}
BENCHMARK(BM_FollowerUpdate);

// The five systems alone in our engine, on the inputs a follower update feeds them.
struct FiveInputs {
  double v_r, K, l_e, dl_e, e_theta, de_theta;
};
std::vector<FiveInputs> five_inputs() {
  auto c = make_follower();
  std::vector<FiveInputs> out;
  for (const auto& x : situations()) {
    const auto p = c.update(x.own, x.leader, 0.0, {3.5, M_PI}, 0.02).diagnostics.plan;
    out.push_back({std::abs(p.v_ref), p.K, p.l_e, p.dl_e, p.e_theta, p.de_theta});
  }
  return out;
}

struct Ours {
  std::vector<fuzzy::SugenoSystem> fis;
  Ours() {
    for (const char* f : kFiles) fis.push_back(fuzzy::SugenoSystem::load(kRules + "/" + f));
  }
  std::array<double, 5> eval(const FiveInputs& x) const {
    const double a[] = {x.v_r}, b[] = {x.K}, c[] = {x.l_e, x.dl_e}, d[] = {x.e_theta, x.de_theta},
                 e[] = {std::abs(x.e_theta), x.K};
    return {fis[0].evaluate(a), fis[1].evaluate(b), fis[2].evaluate(c), fis[3].evaluate(d),
            fis[4].evaluate(e)};
  }
};

struct Theirs {
  std::vector<std::unique_ptr<fl::Engine>> engines;
  std::vector<std::vector<fl::InputVariable*>> in;
  std::vector<fl::OutputVariable*> out;
  Theirs() {
    for (const char* f : kFiles) {
      engines.emplace_back(fl::FllImporter().fromFile(kRules + "/" + f));
      in.emplace_back();
      for (std::size_t i = 0; i < engines.back()->numberOfInputVariables(); ++i)
        in.back().push_back(engines.back()->getInputVariable(i));
      out.push_back(engines.back()->getOutputVariable(0));
    }
  }
  double run(std::size_t k, std::initializer_list<double> values) {
    std::size_t i = 0;
    for (double v : values) in[k][i++]->setValue(v);
    engines[k]->process();
    return out[k]->getValue();
  }
  std::array<double, 5> eval(const FiveInputs& x) {
    return {run(0, {x.v_r}), run(1, {x.K}), run(2, {x.l_e, x.dl_e}),
            run(3, {x.e_theta, x.de_theta}), run(4, {std::abs(x.e_theta), x.K})};
  }
};

void BM_FiveSystemsEchelon(benchmark::State& state) {
  const Ours ours;
  const auto in = five_inputs();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ours.eval(in[i++ & 1023]));
}
BENCHMARK(BM_FiveSystemsEchelon);

void BM_FiveSystemsFuzzylite(benchmark::State& state) {
  Theirs theirs;
  const auto in = five_inputs();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(theirs.eval(in[i++ & 1023]));
}
BENCHMARK(BM_FiveSystemsFuzzylite);

void check_identical() {
  const Ours ours;
  Theirs theirs;
  double worst = 0.0;
  for (const auto& x : five_inputs()) {
    const auto a = ours.eval(x), b = theirs.eval(x);
    for (int k = 0; k < 5; ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
  }
  std::printf(
      "outputs of the five systems, echelon vs fuzzylite, 1024 situations: max |diff| = %.3g\n",
      worst);
}

}  // namespace

int main(int argc, char** argv) {
  check_identical();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
