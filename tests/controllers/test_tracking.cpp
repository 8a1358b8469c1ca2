// Reference paths, the leader's tracker, and the baselines in closed loop on the simulator.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "closed_loop.hpp"

namespace echelon::control {
namespace {

using K = GeometrySpec::Kind;

ReferencePath make(K kind, SpeedProfile speed, auto&& fill) {
  GeometrySpec g;
  g.kind = kind;
  fill(g);
  return ReferencePath(g, speed);
}

const SpeedProfile kCruise{{{0.0, 0.0}, {2.0, 0.5}}};

TEST(Paths, CircleSamplesLieOnTheCircleWithTangentHeadingAndKnownYawRate) {
  const auto p = test::circle_path(8.0, 0.5);
  for (double t = 3.0; t < 300.0; t += 7.3) {  // several laps: the circle repeats
    const auto s = p.sample(t);
    EXPECT_NEAR(std::hypot(s.x_m, s.y_m - 8.0), 8.0, 1e-4) << t;
    // Counter-clockwise around (0, 8): the tangent is the radius direction turned by +90 deg.
    const double radial = std::atan2(s.y_m - 8.0, s.x_m);
    EXPECT_NEAR(wrap_angle(s.heading_rad - radial - M_PI / 2), 0.0, 1e-4) << t;
    EXPECT_NEAR(s.yaw_rate_radps, 0.5 / 8.0, 1e-9) << t;
  }
  // Arc length: 0.5 (1 s of ramp) + 0.5 (t - 2) after the ramp.
  EXPECT_NEAR(p.sample(10.0).arc_length_m, 0.5 + 0.5 * 8.0, 1e-12);
}

TEST(Paths, PolylineFilletsAreTangentArcs) {
  const auto p = make(K::kPolyline, kCruise, [](GeometrySpec& g) {
    g.points = {{20.0, 0.0}, {20.0, 20.0}};
    g.radius_m = 4.0;
  });
  // A 90 degree corner with a 4 m fillet: 16 + 2 pi 4 / 4 + 16 m long.
  EXPECT_NEAR(p.length_m(), 32.0 + 2.0 * M_PI, 0.02);
  const auto mid = p.sample(2.0 + (16.0 + M_PI - 0.5) / 0.5);  // the middle of the arc
  EXPECT_NEAR(mid.heading_rad, M_PI / 4, 0.01);
  EXPECT_NEAR(mid.yaw_rate_radps, 0.5 / 4.0, 1e-3);
}

TEST(Paths, RefusesBadSpecsNamingTheField) {
  EXPECT_THROW(make(K::kCircle, kCruise, [](GeometrySpec&) {}), std::invalid_argument);
  EXPECT_THROW(ReferencePath(GeometrySpec{K::kLine, 0, 0, 0, 0, 10.0, 0, 0, {}}, SpeedProfile{}),
               std::invalid_argument);
}

double tracking_rms(const ReferencePath& path, double duration, double* worst = nullptr,
                    double start_offset_m = 0.0) {
  // The leader alone: the loop's follower is parked far away and never moves.
  test::LoopSetup setup{path, {0, 0}, {}, duration, 0, 0, 0, 1};
  setup.follower_start.x0_m = 1000.0;
  setup.leader_offset_m = start_offset_m;
  const auto run =
      test::run(setup, [](const auto&, const auto&, double) { return WheelTorqueCommand{}; });
  double sum = 0.0, peak = 0.0;
  int n = 0;
  for (const auto& s : run) {
    const auto ref = path.sample(s.t);
    const double e = std::hypot(ref.x_m - s.leader.x_m, ref.y_m - s.leader.y_m);
    if (s.t >= 10.0) sum += e * e, ++n, peak = std::max(peak, e);
  }
  if (worst) *worst = peak;
  return std::sqrt(sum / n);
}

TEST(Tracker, FollowsEveryReferencePath) {
  const std::vector<std::pair<std::string, ReferencePath>> paths = {
      {"line", test::line_path(0.8)},
      {"circle", test::circle_path(8.0, 0.5)},
      {"lemniscate", make(K::kLemniscate, kCruise, [](GeometrySpec& g) { g.amplitude_m = 12.0; })},
      {"s-curves", make(K::kSine, kCruise,
                        [](GeometrySpec& g) {
                          g.length_m = 100.0, g.amplitude_m = 3.0, g.wavelength_m = 25.0;
                        })},
      {"ramp", make(K::kPolyline, kCruise,
                    [](GeometrySpec& g) {
                      g.points = {{15.0, 0.0}, {35.0, 8.0}, {60.0, 8.0}};
                      g.radius_m = 6.0;
                    })},
      {"backward", make(K::kLine, {{{0, 0}, {2, 0.5}, {15, 0.5}, {19, -0.5}}},
                        [](GeometrySpec& g) { g.length_m = 50.0; })},
  };
  for (const auto& [name, path] : paths) {
    double worst = 0.0;
    const double rms = tracking_rms(path, 60.0, &worst);
    std::printf("[ measured ] tracker on %-10s RMS %.2e m, max %.2e m (after 10 s)\n", name.c_str(),
                rms, worst);
    EXPECT_LT(rms, 0.02) << name;
    EXPECT_LT(worst, 0.05) << name;
    // Started 1 m to the left of the path, heading along it: it joins the path.
    const double joined = tracking_rms(path, 60.0, &worst, 1.0);
    std::printf("[ measured ] tracker on %-10s from 1 m off: RMS %.2e m, max %.2e m\n",
                name.c_str(), joined, worst);
    EXPECT_LT(joined, 0.05) << name;
  }
}

// The baselines on a circle, forward: both must hold the formation too (they are fair
// comparisons, not strawmen).
TEST(Baselines, KinematicFuzzyReconstructionConvergesOnACircle) {
  const auto& m = test::robot();
  const FormationOffset offset{3.5, M_PI};
  auto kin = std::make_shared<KinematicFuzzyFollower>(
      KinematicParams{{0.1, 0.05, false, 2.0, 0.05}, true, 30.0, m.r(), m.b()},
      KinematicRules::load(test::rules_dir()));
  const auto loop = test::velocity_loop_params();
  test::LoopSetup setup{test::circle_path(8.0, 0.5), offset, {}, 60.0, 0, 0, 0, 1};
  setup.follower_start.x0_m = -5.0;
  setup.follower_start.y0_m = 1.0;
  const auto run = test::run(setup, [&](const auto& own, const auto& ref, double dt) {
    const auto plan = kin->update(own, ref, offset, dt);
    return velocity_loop(loop, own, from_wheel_speeds(plan.wheels, m.r(), m.b()));
  });
  std::printf("[ measured ] kinematic baseline: settling %.2f s, RMS after 25 s %.4f m\n",
              test::settling_time(run, 0.1), test::rms_after(run, 25.0));
  EXPECT_LT(test::rms_after(run, 25.0), 0.1);
}

TEST(Baselines, DesaiLPsiConvergesOnACircle) {
  const auto& m = test::robot();
  const FormationOffset offset{3.5, M_PI};
  const DesaiFollower desai({0.5, 0.05, 1.0, 1.0, 30.0, m.r(), m.b()});
  const auto loop = test::velocity_loop_params();
  test::LoopSetup setup{test::circle_path(8.0, 0.5), offset, {}, 60.0, 0, 0, 0, 1};
  setup.follower_start.x0_m = -5.0;
  setup.follower_start.y0_m = 1.0;
  const auto run = test::run(setup, [&](const auto& own, const auto& ref, double) {
    const auto plan = desai.update(own, ref, offset);
    return velocity_loop(loop, own, from_wheel_speeds(plan.wheels, m.r(), m.b()));
  });
  std::printf("[ measured ] Desai l-psi: settling %.2f s, RMS after 25 s %.4f m\n",
              test::settling_time(run, 0.1), test::rms_after(run, 25.0));
  EXPECT_LT(test::rms_after(run, 25.0), 0.05);
}

TEST(InverseDynamics, TheModelsTorquesProduceThePlannedAccelerations) {
  // The feedforward of planned transitions: torques from the reduced equations for (a, alpha)
  // at (u, w), applied to the simulator's robot over one short step, must give back a and
  // alpha (the simulator integrates the full model; to first order in the step they agree).
  // Wheel rates from (u, w): u = r (wl + wr) / 2, w = r (wr - wl) / (2 b).
  const sim::RobotModel& m = test::robot();
  const VelocityLoopParams p = test::velocity_loop_params();
  for (const auto [u, w, a, alpha] :
       {std::array{0.0, 0.0, 0.5, 0.0}, std::array{0.8, 0.3, 0.4, -0.5},
        std::array{-1.2, -0.4, -0.6, 0.9}, std::array{0.5, 0.8, 0.0, 0.0}}) {
    sim::RobotState s;
    s.wl_radps = (u - w * m.b()) / m.r();
    s.wr_radps = (u + w * m.b()) / m.r();
    const TorquePair need = inverse_dynamics(p, u, w, a, alpha);
    sim::World world({m}, {s}, sim::InputMode::kTorque);
    world.set_torque(
        0, {0.5 * (need.sum_nm - need.difference_nm), 0.5 * (need.sum_nm + need.difference_nm)});
    constexpr double kStep = 1e-5;
    world.step(kStep);
    const auto after = test::measure(world.state(0));
    EXPECT_NEAR((after.speed_mps - u) / kStep, a, 1e-3) << u << " " << w;
    EXPECT_NEAR((after.yaw_rate_radps - w) / kStep, alpha, 1e-3) << u << " " << w;
  }
}

}  // namespace
}  // namespace echelon::control
