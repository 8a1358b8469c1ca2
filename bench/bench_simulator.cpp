// Cost of one robot-step (RK4, torque mode) for worlds of 1 to 10000 robots, and, in the same
// binary and run, one MuJoCo step of the same robot and one step of a bare structure-of-arrays
// RK4 kernel (docs/benchmarks.md).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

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

// The baseline World::step is measured against: the same reduced dynamics and RK4 for N
// robots, written plainly for speed and independently of the simulator library. One array per
// quantity, one shared model, held torques, no disturbances, the heading's cosine and sine by
// a polynomial once a step and turned through the stages by a small-angle series. It leaves
// out what World must have: robots of different models, the linear torque profile, friction,
// disturbances, and the fallbacks for increments beyond the series (|w| dt >= 0.01; the
// benchmark's robots turn slowly) and headings beyond 1e6 rad.
namespace soa {

// sin and cos: x = k pi/2 + r with |r| <= pi/4 (pi/2 in three parts: k * part is exact for
// |k| < 2^21), Taylor series in r to r^15 and r^16, then the quadrant k mod 4 by swapping and
// negating. Absolute error below 2.5e-16 for |x| < 1e6.
inline void sincos(double x, double& sin_x, double& cos_x) {
  const double shift = 0x1.8p52;  // adding it rounds to an integer, held in the low bits
  const double t = x * 0x1.45f306dc9c883p-1 + shift;
  const double k = t - shift;
  const auto quadrant = std::bit_cast<std::uint64_t>(t);
  const double r = ((x - k * 0x1.921fb544p+0) - k * 0x1.0b4611a6p-34) - k * 0x1.3198a2e037073p-69;
  const double z = r * r;
  double ps = -1.0 / 1307674368000.0;  // -1/15!
  for (const double a : {1.0 / 6227020800.0, -1.0 / 39916800.0, 1.0 / 362880.0, -1.0 / 5040.0,
                         1.0 / 120.0, -1.0 / 6.0})
    ps = a + z * ps;
  double pc = 1.0 / 20922789888000.0;  // 1/16!
  for (const double a : {-1.0 / 87178291200.0, 1.0 / 479001600.0, -1.0 / 3628800.0, 1.0 / 40320.0,
                         -1.0 / 720.0, 1.0 / 24.0})
    pc = a + z * pc;
  const double s = r + r * z * ps;
  const double half = 0.5 * z;
  const double one_minus = 1.0 - half;
  const double c = one_minus + (((1.0 - one_minus) - half) + z * z * pc);
  // Selected with bit masks, not `?:`, which GCC 12 does not vectorize here.
  const std::uint64_t odd = std::uint64_t{0} - (quadrant & 1);
  const std::uint64_t sin_sign = (quadrant & 2) << 62;
  const std::uint64_t cos_sign = ((quadrant + 1) & 2) << 62;
  const auto sb = std::bit_cast<std::uint64_t>(s);
  const auto cb = std::bit_cast<std::uint64_t>(c);
  sin_x = std::bit_cast<double>((odd & cb) ^ (~odd & sb) ^ sin_sign);
  cos_x = std::bit_cast<double>((odd & sb) ^ (~odd & cb) ^ cos_sign);
}

struct Robots {
  std::vector<double> x, y, phi, theta_l, theta_r, wl, wr, tau_l, tau_r;
  explicit Robots(std::size_t n)
      : x(n), y(n), phi(n), theta_l(n), theta_r(n), wl(n), wr(n), tau_l(n), tau_r(n) {}
};

struct Constants {
  double half_r, r_over_2b, inv_r, b_over_r, inv_mass_u, inv_inertia_w, mcd, b;
};

struct Rate {
  double dx, dy, dphi, dwl, dwr;
};

// u' = ((tau_l + tau_r) / r + m_c d w^2) / mass_u, w' = (b (tau_r - tau_l) / r - m_c d u w) /
// inertia_w, wheel accelerations (u' -+ b w') / r.
inline Rate rate(const Constants& k, double c, double s, double wl, double wr, double force,
                 double torque) {
  const double u = k.half_r * (wl + wr);
  const double w = k.r_over_2b * (wr - wl);
  const double du = (force + k.mcd * w * w) * k.inv_mass_u;
  const double dw = (torque - k.mcd * u * w) * k.inv_inertia_w;
  return {u * c, u * s, w, (du - k.b * dw) * k.inv_r, (du + k.b * dw) * k.inv_r};
}

// (c, s) of the heading turned by d, |d| < 0.01: Taylor to d^5 and d^6 (truncation < 3e-18).
inline void turn(double c1, double s1, double d, double& c, double& s) {
  const double d2 = d * d;
  const double sd = d - d * d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0));
  const double cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0)));
  c = c1 * cd - s1 * sd;
  s = s1 * cd + c1 * sd;
}

// Compiled for AVX2 as well as the baseline, as World::step's loop is (no FMA).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__AVX2__)
__attribute__((target_clones("avx2", "default")))
#endif
void step_arrays(std::size_t n, double* __restrict x, double* __restrict y,
                 double* __restrict phi, double* __restrict theta_l, double* __restrict theta_r,
                 double* __restrict wl, double* __restrict wr, const double* __restrict tau_l,
                 const double* __restrict tau_r, const Constants k, double dt) {
  const double h2 = 0.5 * dt;
  const double sixth = dt / 6.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double force = (tau_l[i] + tau_r[i]) * k.inv_r;
    const double torque = (tau_r[i] - tau_l[i]) * k.b_over_r;
    double c1, s1, c, s;
    sincos(phi[i], s1, c1);
    const double l1 = wl[i], r1 = wr[i];
    const Rate a = rate(k, c1, s1, l1, r1, force, torque);
    turn(c1, s1, h2 * a.dphi, c, s);
    const double l2 = l1 + h2 * a.dwl, r2 = r1 + h2 * a.dwr;
    const Rate b = rate(k, c, s, l2, r2, force, torque);
    turn(c1, s1, h2 * b.dphi, c, s);
    const double l3 = l1 + h2 * b.dwl, r3 = r1 + h2 * b.dwr;
    const Rate e = rate(k, c, s, l3, r3, force, torque);
    turn(c1, s1, dt * e.dphi, c, s);
    const double l4 = l1 + dt * e.dwl, r4 = r1 + dt * e.dwr;
    const Rate f = rate(k, c, s, l4, r4, force, torque);
    x[i] += sixth * (a.dx + 2.0 * (b.dx + e.dx) + f.dx);
    y[i] += sixth * (a.dy + 2.0 * (b.dy + e.dy) + f.dy);
    phi[i] += sixth * (a.dphi + 2.0 * (b.dphi + e.dphi) + f.dphi);
    wl[i] = l1 + sixth * (a.dwl + 2.0 * (b.dwl + e.dwl) + f.dwl);
    wr[i] = r1 + sixth * (a.dwr + 2.0 * (b.dwr + e.dwr) + f.dwr);
    theta_l[i] += sixth * (l1 + 2.0 * (l2 + l3) + l4);
    theta_r[i] += sixth * (r1 + 2.0 * (r2 + r3) + r4);
  }
}

void step(Robots& r, const Constants& k, double dt) {
  step_arrays(r.x.size(), r.x.data(), r.y.data(), r.phi.data(), r.theta_l.data(), r.theta_r.data(),
              r.wl.data(), r.wr.data(), r.tau_l.data(), r.tau_r.data(), k, dt);
}

Constants constants_of(const sim::RobotParams& p) {
  const double r = p.wheel_radius_m, b = p.half_track_m, d = p.com_offset_m;
  const double mc = p.platform_mass_kg, mw = p.wheel_mass_kg, iw = p.wheel_spin_inertia_kgm2;
  // First principles (docs/dynamics.md): J = I_c + 2 I_m + 2 m_w b^2.
  const double mass_u = mc + 2.0 * mw + 2.0 * iw / (r * r);
  const double inertia_w = p.platform_inertia_kgm2 + 2.0 * p.wheel_yaw_inertia_kgm2 +
                           2.0 * mw * b * b + mc * d * d + 2.0 * iw * b * b / (r * r);
  return {0.5 * r, r / (2.0 * b), 1.0 / r, b / r, 1.0 / mass_u, 1.0 / inertia_w, mc * d, b};
}

// The benchmark's torques, those of BM_WorldStep.
sim::WheelTorque bench_torque(std::size_t i) {
  return {0.3 + 0.001 * static_cast<double>(i % 100), 0.4};
}

}  // namespace soa

void BM_SoaReferenceStep(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const soa::Constants k = soa::constants_of(sim::RobotParams::table1());
  soa::Robots robots(n);
  for (std::size_t i = 0; i < n; ++i) {
    robots.tau_l[i] = soa::bench_torque(i).left_nm;
    robots.tau_r[i] = soa::bench_torque(i).right_nm;
  }
  for (auto _ : state) {
    soa::step(robots, k, 0.001);
    benchmark::DoNotOptimize(robots.x.data());
  }
  state.counters["robot_steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SoaReferenceStep)->Arg(1)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000);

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

// The baseline integrates what World::step does: the same 60 s of the benchmark's robots
// by both (the world with each sincos), largest distance between their positions.
void print_reference_agreement() {
  const std::size_t n = 4;
  const sim::RobotModel model(sim::RobotParams::table1());
  for (const sim::SinCos sincos : {sim::SinCos::kPolynomial, sim::SinCos::kLibm}) {
    sim::World world(std::vector<sim::RobotModel>(n, model), std::vector<sim::RobotState>(n),
                     sim::InputMode::kTorque, sim::TorqueProfile::kHeld, sincos);
    soa::Robots robots(n);
    for (std::size_t i = 0; i < n; ++i) {
      world.set_torque(i, soa::bench_torque(i));
      robots.tau_l[i] = soa::bench_torque(i).left_nm;
      robots.tau_r[i] = soa::bench_torque(i).right_nm;
    }
    const soa::Constants k = soa::constants_of(sim::RobotParams::table1());
    double worst = 0.0;
    for (int step = 0; step < 60000; ++step) {
      world.step(0.001);
      soa::step(robots, k, 0.001);
      for (std::size_t i = 0; i < n; ++i)
        worst = std::max({worst, std::abs(world.state(i).x0_m - robots.x[i]),
                          std::abs(world.state(i).y0_m - robots.y[i])});
    }
    std::printf(
        "SoA reference against World::step (%s), 60 s of %zu robots: max |d position| = "
        "%.3g m\n",
        sincos == sim::SinCos::kLibm ? "libm" : "polynomial", n, worst);
  }
}

}  // namespace

int main(int argc, char** argv) {
  print_accuracy();
  print_reference_agreement();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
