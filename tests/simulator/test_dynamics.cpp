// Physics of the robot model, tested as physics: closed forms, invariants, energy, symmetry,
// and two independent ways of computing the same dynamics.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "echelon/simulator/general_form.hpp"
#include "echelon/simulator/open_loop.hpp"
#include "echelon/simulator/world.hpp"

namespace echelon::sim {
namespace {

const RobotModel kRobot{RobotParams::table1()};

OpenLoopInput torque(double left, double right) {
  OpenLoopInput in;
  in.torque.rows = {{0.0, {left, right}}};
  return in;
}

OpenLoopInput speeds(double left, double right) {
  OpenLoopInput in;
  in.mode = InputMode::kWheelSpeed;
  in.wheel_rates = {left, right};
  return in;
}

// Smooth time-varying torques that turn both ways (used where a rich trajectory is needed).
OpenLoopInput wavy_torque(double duration) {
  OpenLoopInput in;
  for (double t = 0.0; t <= duration + 1e-9; t += 0.001)
    in.torque.rows.push_back(
        {t, {0.5 + 0.8 * std::sin(0.9 * t), 0.4 + 0.8 * std::cos(0.6 * t + 0.3)}});
  return in;
}

TEST(Dynamics, EqualConstantTorquesAccelerateStraightInClosedForm) {
  // From rest with tau_l = tau_r = tau: w stays 0 (b (tau_r - tau_l) / r = 0 and m_c d u w = 0),
  // so du/dt = 2 tau / (r mass_u) with mass_u = m_c + 2 m_w + 2 I_w / r^2 = 30 + 2 + 1 = 33 kg.
  // tau = 0.5: a = 1 / (0.1 * 33) = 0.30303 m/s^2, x0(t) = a t^2 / 2. RK4 is exact on this
  // polynomial, so only rounding remains.
  const double a = 2.0 * 0.5 / (0.1 * 33.0);
  const auto run = run_open_loop(kRobot, torque(0.5, 0.5), 10.0, 0.001, 0.5);
  for (const auto& s : run.samples) {
    EXPECT_NEAR(s.x0_m, 0.5 * a * s.t_s * s.t_s, 1e-9) << "t=" << s.t_s;
    EXPECT_EQ(s.y0_m, 0.0);
    EXPECT_EQ(s.phi_rad, 0.0);
    EXPECT_NEAR(s.wl_radps, a * s.t_s / 0.1, 1e-9);
    EXPECT_DOUBLE_EQ(s.xc_m, s.x0_m + 0.3);  // pc = p0 + d (cos phi, sin phi)
  }
}

TEST(Dynamics, LinearTorqueRampIsIntegratedExactly) {
  // tau_l = tau_r = k t  ->  u(t) = 2 k t^2 / (2 r m) = k t^2 / (r m), x0 = k t^3 / (3 r m).
  // The integrator interpolates the torque linearly inside a step, so RK4 is exact here too.
  OpenLoopInput in;
  const double k = 0.2;
  in.torque.rows = {{0.0, {0.0, 0.0}}, {10.0, {k * 10.0, k * 10.0}}};
  const auto run = run_open_loop(kRobot, in, 10.0, 0.01, 1.0);
  for (const auto& s : run.samples)
    EXPECT_NEAR(s.x0_m, k * std::pow(s.t_s, 3) / (3.0 * 0.1 * 33.0), 1e-9) << "t=" << s.t_s;
}

TEST(Dynamics, EqualWheelSpeedsDriveStraight) {
  // u = r (wl + wr) / 2 = 0.1 * 5 = 0.5 m/s, w = 0.
  const auto run = run_open_loop(kRobot, speeds(5.0, 5.0), 10.0, 0.001, 0.1);
  for (const auto& s : run.samples) {
    EXPECT_NEAR(s.x0_m, 0.5 * s.t_s, 1e-12);
    EXPECT_EQ(s.y0_m, 0.0);
    EXPECT_EQ(s.phi_rad, 0.0);
  }
}

TEST(Dynamics, UnequalWheelSpeedsDriveTheCircleOfRadiusBTimesSumOverDifference) {
  // R = b (wr + wl) / (wr - wl) = 0.75 * 7 / 3 = 1.75 m, centred at (0, R) (a left turn since
  // wr > wl); the heading grows as w t with w = r (wr - wl) / (2 b) = 0.2 rad/s.
  const double radius = 0.75 * 7.0 / 3.0;
  const auto run = run_open_loop(kRobot, speeds(2.0, 5.0), 40.0, 0.001, 0.05);
  for (const auto& s : run.samples) {
    EXPECT_NEAR(std::hypot(s.x0_m, s.y0_m - radius), radius, 1e-9) << "t=" << s.t_s;
    EXPECT_NEAR(s.phi_rad, 0.2 * s.t_s, 1e-10);  // rounding over 40000 steps
  }
  // After one period 2 pi / w the robot is back at the origin.
  const auto lap = run_open_loop(kRobot, speeds(2.0, 5.0), 10.0 * M_PI, 0.0005 * M_PI, 0.5 * M_PI);
  EXPECT_NEAR(lap.samples.back().x0_m, 0.0, 1e-9);
  EXPECT_NEAR(lap.samples.back().y0_m, 0.0, 1e-9);
}

TEST(Dynamics, NullSpaceBasisAnnihilatesTheConstraints) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-10.0, 10.0);
  for (int i = 0; i < 100; ++i) {
    general::Vector5 q;
    q << angle(rng), angle(rng), angle(rng), angle(rng), angle(rng);
    // Evaluated here: an Eigen product kept as `auto` refers to the two temporaries after they
    // are gone (AddressSanitizer: stack-use-after-scope).
    const auto product =
        (general::constraint_matrix(kRobot, q) * general::null_space_basis(kRobot, q)).eval();
    EXPECT_LT(product.cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(Dynamics, ConstraintsHoldAlongATorqueDrivenTrajectory) {
  // The state is integrated in reduced coordinates, so A(q) q' = 0 holds by construction; check
  // it on the trajectory itself: central differences of the sampled q must satisfy (1)-(3) up to
  // their O(h^2) truncation error, and phi = r (theta_r - theta_l) / (2 b) (the integrable
  // combination of (2)-(3)) holds to rounding.
  const RobotModel& m = kRobot;
  const double dt = 0.001;
  RobotState s;
  std::vector<general::Vector5> qs;
  const OpenLoopInput in = wavy_torque(20.0);
  for (int k = 0; k < 20000; ++k) {
    const double t = k * dt;
    step_torque(m, s, {in.torque.at(t), in.torque.at(t + dt)}, {}, t, dt);
    qs.push_back(general::generalized_coordinates(m, s));
    EXPECT_NEAR(s.phi_rad, m.r() * (s.theta_r_rad - s.theta_l_rad) / (2.0 * m.b()), 1e-10);
  }
  double worst = 0.0;
  for (std::size_t k = 1; k + 1 < qs.size(); ++k) {
    const general::Vector5 q_dot = (qs[k + 1] - qs[k - 1]) / (2.0 * dt);
    worst = std::max(worst, (general::constraint_matrix(m, qs[k]) * q_dot).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-5);  // speeds of order 1 m/s, so ~1e-6 relative: the O(h^2) term
}

double simpson(const std::vector<double>& f, double h) {
  // Composite Simpson on an even number of intervals.
  double sum = f.front() + f.back();
  for (std::size_t i = 1; i + 1 < f.size(); ++i) sum += (i % 2 ? 4.0 : 2.0) * f[i];
  return sum * h / 3.0;
}

void expect_energy_balance(const RobotModel& m) {
  // d(KE)/dt = tau_l wl + tau_r wr - c (wl^2 + wr^2): the velocity terms (m_c d w^2 on u and
  // -m_c d u w on w) do no work, u * m_c d w^2 - w * m_c d u w = 0.
  const double dt = 0.001;
  const OpenLoopInput in = wavy_torque(20.0);
  const double c = m.params().wheel_viscous_nms;
  RobotState s;
  std::vector<double> power;
  for (int k = 0; k <= 20000; ++k) {
    const double t = k * dt;
    const WheelTorque tau = in.torque.at(t);
    power.push_back(tau.left_nm * s.wl_radps + tau.right_nm * s.wr_radps -
                    c * (s.wl_radps * s.wl_radps + s.wr_radps * s.wr_radps));
    if (k < 20000) step_torque(m, s, {tau, in.torque.at(t + dt)}, {}, t, dt);
  }
  const double work = simpson(power, dt);
  const double energy = m.kinetic_energy(s.wl_radps, s.wr_radps);
  EXPECT_GT(energy, 1.0);  // the run is not trivial
  EXPECT_NEAR(energy, work, 1e-7 * energy);
}

TEST(Dynamics, KineticEnergyEqualsTheWorkOfTheTorques) { expect_energy_balance(kRobot); }

TEST(Dynamics, ViscousFrictionDissipatesExactlyItsPower) {
  RobotParams p = RobotParams::table1();
  p.wheel_viscous_nms = 0.05;
  expect_energy_balance(RobotModel(p));
}

TEST(Dynamics, KineticEnergyMatchesTheGeneralMassMatrix) {
  // KE = q'^T M(q) q' / 2 with q' = S v.
  const general::Vector5 q = (general::Vector5() << 1.0, -2.0, 0.7, 3.0, 4.0).finished();
  const Eigen::Vector2d v(1.3, -0.4);
  const general::Vector5 q_dot = general::null_space_basis(kRobot, q) * v;
  EXPECT_NEAR(0.5 * q_dot.dot(general::mass_matrix(kRobot, q) * q_dot),
              kRobot.kinetic_energy(v(0), v(1)), 1e-12);
}

TEST(Dynamics, MirroredTorquesGiveMirroredPaths) {
  // Swapping the wheels mirrors the motion about the x axis: y -> -y, phi -> -phi.
  OpenLoopInput in = wavy_torque(15.0);
  OpenLoopInput mirrored = in;
  for (auto& row : mirrored.torque.rows) std::swap(row.torque.left_nm, row.torque.right_nm);
  const auto a = run_open_loop(kRobot, in, 15.0, 0.001, 0.1);
  const auto b = run_open_loop(kRobot, mirrored, 15.0, 0.001, 0.1);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  EXPECT_GT(std::abs(a.samples.back().phi_rad), 0.5);  // it does turn
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_NEAR(a.samples[i].x0_m, b.samples[i].x0_m, 1e-10);
    EXPECT_NEAR(a.samples[i].y0_m, -b.samples[i].y0_m, 1e-10);
    EXPECT_NEAR(a.samples[i].phi_rad, -b.samples[i].phi_rad, 1e-12);
    EXPECT_NEAR(a.samples[i].wl_radps, b.samples[i].wr_radps, 1e-10);
  }
}

TEST(Dynamics, RightTorqueAboveLeftTurnsCounterClockwise) {
  const auto run = run_open_loop(kRobot, torque(0.3, 0.6), 5.0, 0.001, 1.0);
  EXPECT_GT(run.samples.back().phi_rad, 0.0);
  EXPECT_GT(run.samples.back().y0_m, 0.0);
}

TEST(Dynamics, FastReducedFormEqualsTheGeneralFormOfEq10) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto variant : {ModelVariant::kFirstPrinciples, ModelVariant::kPaperEq5}) {
    RobotParams p = RobotParams::table1();
    p.wheel_viscous_nms = 0.02;
    const RobotModel m(p, variant);
    for (int i = 0; i < 1000; ++i) {
      RobotState s{u(rng), u(rng), 4.0 * u(rng), u(rng), u(rng), 20.0 * u(rng), 20.0 * u(rng)};
      const WheelTorque tau{5.0 * u(rng), 5.0 * u(rng)};
      const Wrench f{50.0 * u(rng), 50.0 * u(rng), 10.0 * u(rng)};
      const auto fast = wheel_acceleration(m, s.phi_rad, s.wl_radps, s.wr_radps, tau, f);
      const Eigen::Vector2d slow = general::wheel_acceleration(
          m, general::generalized_coordinates(m, s), {s.wl_radps, s.wr_radps}, tau, f);
      const double scale = 1.0 + slow.cwiseAbs().maxCoeff();
      EXPECT_NEAR(fast.dwl, slow(0), 1e-12 * scale);
      EXPECT_NEAR(fast.dwr, slow(1), 1e-12 * scale);
    }
  }
}

TEST(Dynamics, VelocityForcesAreTheChristoffelTermsOfTheMassMatrix) {
  // V_i = sum_jk (dM_ij/dq_k - dM_jk/dq_i / 2) q'_j q'_k, with dM/dq by central differences.
  const general::Vector5 q = (general::Vector5() << 0.3, 0.2, 1.1, 0.0, 0.0).finished();
  const general::Vector5 qd = (general::Vector5() << 0.4, -0.3, 0.8, 2.0, -1.0).finished();
  const double h = 1e-6;
  std::array<general::Matrix5, 5> dm;
  for (int k = 0; k < 5; ++k) {
    general::Vector5 e = general::Vector5::Zero();
    e(k) = h;
    dm[k] = (general::mass_matrix(kRobot, q + e) - general::mass_matrix(kRobot, q - e)) / (2 * h);
  }
  const general::Vector5 v = general::velocity_forces(kRobot, q, qd);
  for (int i = 0; i < 5; ++i) {
    double expected = 0.0;
    for (int j = 0; j < 5; ++j)
      for (int k = 0; k < 5; ++k) expected += (dm[k](i, j) - 0.5 * dm[i](j, k)) * qd(j) * qd(k);
    EXPECT_NEAR(v(i), expected, 1e-8) << "row " << i;
  }
}

TEST(Dynamics, PaperVariantDiffersOnlyInYawInertiaByTwoMwD2MinusIm) {
  const RobotModel fp(RobotParams::table1(), ModelVariant::kFirstPrinciples);
  const RobotModel paper(RobotParams::table1(), ModelVariant::kPaperEq5);
  // docs/errata.md, erratum 3: Eq. (5) adds 2 m_w d^2 and counts I_m once:
  // 2 * 1 * 0.09 - 0.0025 = 0.1775.
  EXPECT_NEAR(paper.reduced().inertia_w - fp.reduced().inertia_w, 0.1775, 1e-12);
  EXPECT_EQ(paper.reduced().mass_u, fp.reduced().mass_u);
  EXPECT_EQ(paper.reduced().mcd, fp.reduced().mcd);
  // First principles: I_c + m_c d^2 + 2 m_w b^2 + 2 I_m + 2 I_w b^2 / r^2
  //   = 15.625 + 2.7 + 1.125 + 0.005 + 0.5625 = 20.0175 kg m^2.
  EXPECT_NEAR(fp.reduced().inertia_w, 20.0175, 1e-12);

  // Straight runs never feel the yaw inertia: identical to the last bit.
  const auto a = run_open_loop(fp, torque(0.5, 0.5), 5.0, 0.001, 0.5);
  const auto b = run_open_loop(paper, torque(0.5, 0.5), 5.0, 0.001, 0.5);
  for (std::size_t i = 0; i < a.samples.size(); ++i)
    EXPECT_EQ(a.samples[i].x0_m, b.samples[i].x0_m);

  // From rest (u = 0, no coupling) the yaw accelerations are in the inverse inertia ratio.
  const WheelTorque turn{-0.5, 0.5};
  const auto da = wheel_acceleration(fp, 0.0, 0.0, 0.0, turn, {});
  const auto db = wheel_acceleration(paper, 0.0, 0.0, 0.0, turn, {});
  EXPECT_NEAR(da.dwr / db.dwr, paper.reduced().inertia_w / fp.reduced().inertia_w, 1e-14);
}

TEST(Dynamics, ExternalForceAndYawTorqueActThroughTheCentreOfMass) {
  // From rest, phi = 0: a force F along x accelerates p0 at F / mass_u; a lateral force F at pc
  // (lever d ahead of the axle) turns the robot at d F / inertia_w; a yaw torque M at M /
  // inertia_w. Wheel accelerations follow from du = r (dwl + dwr) / 2, dw = r (dwr - dwl) / (2b).
  const auto& k = kRobot.reduced();
  auto accel = [&](Wrench f) {
    const auto a = wheel_acceleration(kRobot, 0.0, 0.0, 0.0, {}, f);
    return std::pair{0.1 * (a.dwl + a.dwr) / 2.0, 0.1 * (a.dwr - a.dwl) / 1.5};
  };
  EXPECT_NEAR(accel({10.0, 0.0, 0.0}).first, 10.0 / k.mass_u, 1e-12);
  EXPECT_NEAR(accel({0.0, 10.0, 0.0}).second, 0.3 * 10.0 / k.inertia_w, 1e-12);
  EXPECT_NEAR(accel({0.0, 10.0, 0.0}).first, 0.0, 1e-15);
  EXPECT_NEAR(accel({0.0, 0.0, 4.0}).second, 4.0 / k.inertia_w, 1e-12);
}

TEST(Dynamics, DisturbanceActsOnlyInsideItsWindow) {
  World world({kRobot}, {RobotState{}}, InputMode::kTorque);
  world.add_disturbance(0, {1.0, 2.0, {33.0, 0.0, 0.0}});  // 33 N on 33 kg: 1 m/s^2
  for (int k = 0; k < 3000; ++k) world.step(0.001);
  // Pushed for exactly one second: u = 1 m/s afterwards, x0 = 0.5 (inside) + 1 * 1 (after).
  EXPECT_NEAR(forward_speed(kRobot, world.state(0)), 1.0, 1e-3);  // edges: O(dt) of impulse
  EXPECT_NEAR(world.state(0).x0_m, 1.5, 2e-3);  // window edges fall inside a step: O(dt)
}

}  // namespace
}  // namespace echelon::sim
