// The constant model of one differential-drive robot (paper Section 2, Table 1).
//
// Model and data are separate (as MuJoCo's mjModel/mjData): RobotModel is built once from
// RobotParams, validated, and holds the derived constants the integrator needs; RobotState
// (dynamics.hpp) is the mutable part.
#pragma once

#include <string>
#include <vector>

namespace echelon::sim {

// Which Lagrangian the reduced dynamics come from (docs/dynamics.md derives both).
enum class ModelVariant {
  kFirstPrinciples,  // platform rigid body + two wheels (default)
  kPaperEq5,         // the Lagrangian printed as Eq. (5), with its double-counted wheel term
};

// Parses "first-principles" or "paper"; throws std::invalid_argument otherwise.
ModelVariant parse_model_variant(const std::string& name);
const char* to_string(ModelVariant variant);

// Physical parameters, SI units in the field names. No defaults: a value always comes from a
// file or from table1(), so nothing physical is silently invented.
struct RobotParams {
  double half_track_m;             // b: wheel to longitudinal axis
  double com_offset_m;             // d: axle midpoint p0 to platform centre of mass pc
  double platform_mass_kg;         // m_c
  double wheel_mass_kg;            // m_w (each)
  double platform_inertia_kgm2;    // I_c about the vertical through pc
  double wheel_spin_inertia_kgm2;  // I_w about the axle
  double wheel_yaw_inertia_kgm2;   // I_m about the vertical (each wheel)
  double wheel_radius_m;           // r (missing from Table 1; 0.1 m, see docs/errata.md, erratum 1)
  double max_torque_nm;            // per-wheel actuator limit, commands beyond it saturate
  double wheel_viscous_nms;        // viscous friction on each wheel axle (0 = none)

  // The paper's Table 1 with r = 0.1 m, a 5 N m actuator limit (docs/dynamics.md explains
  // the choice) and no wheel friction.
  static RobotParams table1();

  // Every problem at once, one message each naming the parameter; empty when valid.
  std::vector<std::string> validate() const;

  // Its keys in a robot model file (services/common/src/yaml_fields.hpp).
  template <class Fields>
  void fields(Fields& f) {
    f.positive("half_track_m", half_track_m);
    f.non_negative("com_offset_m", com_offset_m);
    f.positive("platform_mass_kg", platform_mass_kg);
    f.non_negative("wheel_mass_kg", wheel_mass_kg);
    f.positive("platform_inertia_kgm2", platform_inertia_kgm2);
    f.non_negative("wheel_spin_inertia_kgm2", wheel_spin_inertia_kgm2);
    f.non_negative("wheel_yaw_inertia_kgm2", wheel_yaw_inertia_kgm2);
    f.positive("wheel_radius_m", wheel_radius_m);
    f.positive("max_torque_nm", max_torque_nm);
    f.non_negative("wheel_viscous_nms", wheel_viscous_nms, /*optional=*/true);
  }
};

// Constants of the reduced equations in (u, w): u = forward speed of p0, w = yaw rate.
//   mass_u * du/dt - mcd * w^2 = (tau_l + tau_r) / r + F_long
//   inertia_w * dw/dt + mcd * u * w = b (tau_r - tau_l) / r + M_yaw
// S^T M S is constant for this robot (docs/errata.md, erratum 4), so these are plain numbers.
struct ReducedConstants {
  double mass_u;     // m_c + 2 m_w + 2 I_w / r^2
  double inertia_w;  // yaw inertia about p0 incl. wheel spin (variant dependent)
  double mcd;        // m_c d, the only velocity coupling
};

// Products and inverses the integrator uses on every stage (no divisions in the hot path).
struct StepCoefficients {
  double half_r;     // r / 2:       u = half_r (wl + wr)
  double r_over_2b;  // r / (2b):    w = r_over_2b (wr - wl)
  double inv_r;
  double b_over_r;
  double inv_mass_u;
  double inv_inertia_w;
  double mcd;
  double b;
  double d;
  double viscous;
};

class RobotModel {
 public:
  // Throws std::invalid_argument listing every invalid parameter.
  explicit RobotModel(const RobotParams& params,
                      ModelVariant variant = ModelVariant::kFirstPrinciples);

  const RobotParams& params() const { return params_; }
  ModelVariant variant() const { return variant_; }
  const ReducedConstants& reduced() const { return reduced_; }
  const StepCoefficients& coefficients() const { return coefficients_; }

  double r() const { return params_.wheel_radius_m; }
  double b() const { return params_.half_track_m; }
  double d() const { return params_.com_offset_m; }
  double max_torque_nm() const { return params_.max_torque_nm; }

  // Yaw inertia J of the generalized-coordinate Lagrangian (the phi-phi term once the wheel
  // translation about pc is taken out); used by the general form of Eq. (10).
  double lagrangian_yaw_inertia() const { return lagrangian_yaw_inertia_; }

  // Kinetic energy of the whole robot for wheel rates (wl, wr).
  double kinetic_energy(double wl, double wr) const;

 private:
  RobotParams params_;
  ModelVariant variant_;
  ReducedConstants reduced_{};
  StepCoefficients coefficients_{};
  double lagrangian_yaw_inertia_ = 0.0;
};

}  // namespace echelon::sim
