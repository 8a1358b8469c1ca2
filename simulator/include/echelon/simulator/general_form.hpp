// The general form of the paper's equations in generalized coordinates
// q = [xc, yc, phi, theta_l, theta_r] (Eqs. (4)-(10)), with Eigen matrices.
//
// Slow and literal on purpose: it is the reference the fast reduced form of dynamics.hpp is
// tested against, and the place a reader can check each matrix against the paper.
#pragma once

#include <Eigen/Dense>

#include "echelon/simulator/dynamics.hpp"

namespace echelon::sim::general {

using Vector5 = Eigen::Matrix<double, 5, 1>;
using Matrix5 = Eigen::Matrix<double, 5, 5>;
using Matrix3x5 = Eigen::Matrix<double, 3, 5>;
using Matrix5x2 = Eigen::Matrix<double, 5, 2>;

// Constraint matrix of Eqs. (1)-(3): A(q) q' = 0.
Matrix3x5 constraint_matrix(const RobotModel& model, const Vector5& q);

// Null-space basis with v = [theta_l', theta_r'], derived from (1)-(3) (docs/errata.md, erratum 2:
// its third row is [-c, c], not the printed [c, -c]).
Matrix5x2 null_space_basis(const RobotModel& model, const Vector5& q);
Matrix5x2 null_space_basis_rate(const RobotModel& model, const Vector5& q, double phi_dot);

// Mass matrix M(q) and velocity forces V(q, q') of the variant's Lagrangian.
Matrix5 mass_matrix(const RobotModel& model, const Vector5& q);
Vector5 velocity_forces(const RobotModel& model, const Vector5& q, const Vector5& q_dot);

// Generalized forces: wheel torques on theta_l, theta_r (E(q) tau, minus viscous friction),
// the external wrench on xc, yc, phi.
Vector5 generalized_forces(const RobotModel& model, const Eigen::Vector2d& v, WheelTorque tau,
                           const Wrench& wrench);

// v' = (S^T M S)^-1 (S^T xi - S^T M S' v - S^T V), the second half of Eq. (10).
Eigen::Vector2d wheel_acceleration(const RobotModel& model, const Vector5& q,
                                   const Eigen::Vector2d& v, WheelTorque tau, const Wrench& wrench);

// q of a reduced state (xc, yc from p0 and the heading).
Vector5 generalized_coordinates(const RobotModel& model, const RobotState& state);

}  // namespace echelon::sim::general
