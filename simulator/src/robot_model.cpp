#include "echelon/simulator/robot_model.hpp"

#include <cmath>
#include <stdexcept>

namespace echelon::sim {

ModelVariant parse_model_variant(const std::string& name) {
  if (name == "first-principles") return ModelVariant::kFirstPrinciples;
  if (name == "paper") return ModelVariant::kPaperEq5;
  throw std::invalid_argument("unknown model variant '" + name +
                              "' (expected first-principles or paper)");
}

const char* to_string(ModelVariant variant) {
  return variant == ModelVariant::kPaperEq5 ? "paper" : "first-principles";
}

RobotParams RobotParams::table1() {
  return RobotParams{
      .half_track_m = 0.75,
      .com_offset_m = 0.30,
      .platform_mass_kg = 30.0,
      .wheel_mass_kg = 1.0,
      .platform_inertia_kgm2 = 15.625,
      .wheel_spin_inertia_kgm2 = 0.005,
      .wheel_yaw_inertia_kgm2 = 0.0025,
      .wheel_radius_m = 0.1,
      .max_torque_nm = 5.0,
      .wheel_viscous_nms = 0.0,
  };
}

std::vector<std::string> RobotParams::validate() const {
  std::vector<std::string> problems;
  auto positive = [&](const char* name, double value) {
    if (!std::isfinite(value) || value <= 0.0)
      problems.push_back(std::string(name) + " must be a finite number > 0 (got " +
                         std::to_string(value) + ")");
  };
  auto non_negative = [&](const char* name, double value) {
    if (!std::isfinite(value) || value < 0.0)
      problems.push_back(std::string(name) + " must be a finite number >= 0 (got " +
                         std::to_string(value) + ")");
  };
  positive("half_track_m", half_track_m);
  non_negative("com_offset_m", com_offset_m);
  positive("platform_mass_kg", platform_mass_kg);
  non_negative("wheel_mass_kg", wheel_mass_kg);
  positive("platform_inertia_kgm2", platform_inertia_kgm2);
  non_negative("wheel_spin_inertia_kgm2", wheel_spin_inertia_kgm2);
  non_negative("wheel_yaw_inertia_kgm2", wheel_yaw_inertia_kgm2);
  positive("wheel_radius_m", wheel_radius_m);
  positive("max_torque_nm", max_torque_nm);
  non_negative("wheel_viscous_nms", wheel_viscous_nms);
  return problems;
}

RobotModel::RobotModel(const RobotParams& params, ModelVariant variant)
    : params_(params), variant_(variant) {
  const auto problems = params.validate();
  if (!problems.empty()) {
    std::string message = "invalid robot parameters:";
    for (const auto& p : problems) message += "\n  " + p;
    throw std::invalid_argument(message);
  }
  const double b = params.half_track_m;
  const double d = params.com_offset_m;
  const double r = params.wheel_radius_m;
  const double mc = params.platform_mass_kg;
  const double mw = params.wheel_mass_kg;
  const double ic = params.platform_inertia_kgm2;
  const double iw = params.wheel_spin_inertia_kgm2;
  const double im = params.wheel_yaw_inertia_kgm2;

  // J is the phi-phi coefficient of the Lagrangian written about pc once the wheels' translation
  // (2 m_w |v_p0|^2 / 2) is taken out (docs/dynamics.md):
  //   first principles: I_c + 2 I_m + 2 m_w b^2  (two wheels, each at b from the axis)
  //   Eq. (5) as printed: I_c + I_m + 2 m_w (d^2 + b^2)
  // They differ by (2 m_w d^2 - I_m), docs/errata.md, erratum 3.
  lagrangian_yaw_inertia_ = variant == ModelVariant::kFirstPrinciples
                                ? ic + 2.0 * im + 2.0 * mw * b * b
                                : ic + im + 2.0 * mw * (d * d + b * b);
  reduced_.mass_u = mc + 2.0 * mw + 2.0 * iw / (r * r);
  reduced_.inertia_w = lagrangian_yaw_inertia_ + mc * d * d + 2.0 * iw * b * b / (r * r);
  reduced_.mcd = mc * d;
  coefficients_ = StepCoefficients{
      .half_r = 0.5 * r,
      .r_over_2b = r / (2.0 * b),
      .inv_r = 1.0 / r,
      .b_over_r = b / r,
      .inv_mass_u = 1.0 / reduced_.mass_u,
      .inv_inertia_w = 1.0 / reduced_.inertia_w,
      .mcd = reduced_.mcd,
      .b = b,
      .d = d,
      .viscous = params.wheel_viscous_nms,
  };
}

double RobotModel::kinetic_energy(double wl, double wr) const {
  const double u = 0.5 * r() * (wl + wr);
  const double w = r() * (wr - wl) / (2.0 * b());
  // The wheel spin part is inside mass_u / inertia_w: I_w (wl^2 + wr^2) / 2 =
  // I_w (u^2 + b^2 w^2) / r^2.
  return 0.5 * reduced_.mass_u * u * u + 0.5 * reduced_.inertia_w * w * w;
}

}  // namespace echelon::sim
