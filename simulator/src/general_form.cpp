#include "echelon/simulator/general_form.hpp"

#include <cmath>

namespace echelon::sim::general {

Matrix3x5 constraint_matrix(const RobotModel& model, const Vector5& q) {
  const double c = std::cos(q(2));
  const double s = std::sin(q(2));
  const double b = model.b();
  const double d = model.d();
  const double r = model.r();
  Matrix3x5 a;
  // (1) no lateral slip of p0; (2) right wheel rolls; (3) left wheel rolls.
  a << -s, c, -d, 0, 0,  //
      c, s, b, 0, -r,    //
      c, s, -b, -r, 0;
  return a;
}

Matrix5x2 null_space_basis(const RobotModel& model, const Vector5& q) {
  const double c = std::cos(q(2));
  const double s = std::sin(q(2));
  const double b = model.b();
  const double d = model.d();
  const double k = model.r() / (2.0 * b);
  Matrix5x2 sm;
  sm << k * (b * c + d * s), k * (b * c - d * s),  //
      k * (b * s - d * c), k * (b * s + d * c),    //
      -k, k,                                       //
      1, 0,                                        //
      0, 1;
  return sm;
}

Matrix5x2 null_space_basis_rate(const RobotModel& model, const Vector5& q, double phi_dot) {
  const double c = std::cos(q(2));
  const double s = std::sin(q(2));
  const double b = model.b();
  const double d = model.d();
  const double k = model.r() / (2.0 * b) * phi_dot;
  Matrix5x2 sd = Matrix5x2::Zero();
  sd << k * (-b * s + d * c), k * (-b * s - d * c),  //
      k * (b * c + d * s), k * (b * c - d * s),      //
      0, 0, 0, 0, 0, 0;
  return sd;
}

// T = m_c |pc'|^2 / 2 + m_w |p0'|^2 + J phi'^2 / 2 + I_w (theta_l'^2 + theta_r'^2) / 2, with
// p0' = (xc' + d phi' sin phi, yc' - d phi' cos phi). J is the variant's yaw inertia.
Matrix5 mass_matrix(const RobotModel& model, const Vector5& q) {
  const RobotParams& p = model.params();
  const double c = std::cos(q(2));
  const double s = std::sin(q(2));
  const double d = p.com_offset_m;
  const double m = p.platform_mass_kg + 2.0 * p.wheel_mass_kg;
  const double mwd = 2.0 * p.wheel_mass_kg * d;
  Matrix5 mm = Matrix5::Zero();
  mm(0, 0) = m;
  mm(1, 1) = m;
  mm(2, 2) = mwd * d + model.lagrangian_yaw_inertia();
  mm(0, 2) = mm(2, 0) = mwd * s;
  mm(1, 2) = mm(2, 1) = -mwd * c;
  mm(3, 3) = p.wheel_spin_inertia_kgm2;
  mm(4, 4) = p.wheel_spin_inertia_kgm2;
  return mm;
}

// V = d/dt(dT/dq') - dT/dq - M q''; only M's dependence on phi contributes:
// V = 2 m_w d phi'^2 [cos phi, sin phi, 0, 0, 0] (the phi row cancels exactly).
Vector5 velocity_forces(const RobotModel& model, const Vector5& q, const Vector5& q_dot) {
  const RobotParams& p = model.params();
  const double mwd = 2.0 * p.wheel_mass_kg * p.com_offset_m;
  const double w2 = q_dot(2) * q_dot(2);
  Vector5 v = Vector5::Zero();
  v(0) = mwd * w2 * std::cos(q(2));
  v(1) = mwd * w2 * std::sin(q(2));
  return v;
}

Vector5 generalized_forces(const RobotModel& model, const Eigen::Vector2d& v, WheelTorque tau,
                           const Wrench& wrench) {
  const double friction = model.params().wheel_viscous_nms;
  Vector5 xi;
  xi << wrench.fx_n, wrench.fy_n, wrench.mz_nm, tau.left_nm - friction * v(0),
      tau.right_nm - friction * v(1);
  return xi;
}

Eigen::Vector2d wheel_acceleration(const RobotModel& model, const Vector5& q,
                                   const Eigen::Vector2d& v, WheelTorque tau,
                                   const Wrench& wrench) {
  const Matrix5x2 s = null_space_basis(model, q);
  const Vector5 q_dot = s * v;
  const Matrix5x2 s_dot = null_space_basis_rate(model, q, q_dot(2));
  const Matrix5 m = mass_matrix(model, q);
  const Eigen::Matrix2d reduced_mass = s.transpose() * m * s;
  const Eigen::Vector2d rhs = s.transpose() * generalized_forces(model, v, tau, wrench) -
                              s.transpose() * m * s_dot * v -
                              s.transpose() * velocity_forces(model, q, q_dot);
  return reduced_mass.ldlt().solve(rhs);
}

Vector5 generalized_coordinates(const RobotModel& model, const RobotState& state) {
  Vector5 q;
  q << com_x(model, state), com_y(model, state), state.phi_rad, state.theta_l_rad,
      state.theta_r_rad;
  return q;
}

}  // namespace echelon::sim::general
