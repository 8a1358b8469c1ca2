#include "echelon/simulator/dynamics.hpp"

namespace echelon::sim {

// Reduced equations (docs/dynamics.md), with u the forward speed of p0 and w the yaw rate:
//   mass_u    du/dt = (tau_l + tau_r)/r + F_long + m_c d w^2
//   inertia_w dw/dt = b (tau_r - tau_l)/r + M_z + d F_lat - m_c d u w
// F_long, F_lat are the external force at pc in the body frame; its lateral part acts on the
// yaw through the lever d (the constraint force at the axle takes the rest).
WheelAcceleration wheel_acceleration(const RobotModel& model, double phi, double wl, double wr,
                                     WheelTorque tau, const Wrench& wrench) {
  const RobotParams& p = model.params();
  const ReducedConstants& k = model.reduced();
  const double r = p.wheel_radius_m;
  const double b = p.half_track_m;
  const double inv_r = 1.0 / r;
  const double tl = tau.left_nm - p.wheel_viscous_nms * wl;
  const double tr = tau.right_nm - p.wheel_viscous_nms * wr;
  const double u = 0.5 * r * (wl + wr);
  const double w = 0.5 * r * (wr - wl) / b;

  double force_u = (tl + tr) * inv_r + k.mcd * w * w;
  double torque_w = b * (tr - tl) * inv_r - k.mcd * u * w;
  if (wrench.fx_n != 0.0 || wrench.fy_n != 0.0 || wrench.mz_nm != 0.0) {
    const double c = std::cos(phi);
    const double s = std::sin(phi);
    force_u += wrench.fx_n * c + wrench.fy_n * s;
    torque_w += wrench.mz_nm + p.com_offset_m * (-wrench.fx_n * s + wrench.fy_n * c);
  }
  const double du = force_u / k.mass_u;
  const double dw = torque_w / k.inertia_w;
  return {(du - b * dw) * inv_r, (du + b * dw) * inv_r};
}

Wrench total_wrench(std::span<const Disturbance> disturbances, double t) {
  Wrench sum;
  for (const Disturbance& d : disturbances) {
    if (!d.active(t)) continue;
    sum.fx_n += d.wrench.fx_n;
    sum.fy_n += d.wrench.fy_n;
    sum.mz_nm += d.wrench.mz_nm;
  }
  return sum;
}

namespace {

struct Rate {
  double dx, dy, dphi, dwl, dwr;
};

inline Rate rate(const RobotModel& model, double phi, double wl, double wr, WheelTorque tau,
                 const Wrench& wrench) {
  const double r = model.r();
  const double u = 0.5 * r * (wl + wr);
  const double w = 0.5 * r * (wr - wl) / model.b();
  const WheelAcceleration a = wheel_acceleration(model, phi, wl, wr, tau, wrench);
  return {u * std::cos(phi), u * std::sin(phi), w, a.dwl, a.dwr};
}

inline WheelTorque lerp(const TorqueSegment& seg, double fraction) {
  return {seg.begin.left_nm + (seg.end.left_nm - seg.begin.left_nm) * fraction,
          seg.begin.right_nm + (seg.end.right_nm - seg.begin.right_nm) * fraction};
}

}  // namespace

void step_torque(const RobotModel& model, RobotState& s, const TorqueSegment& torque,
                 std::span<const Disturbance> disturbances, double t, double dt) {
  const double h = dt;
  const double h2 = 0.5 * dt;
  const WheelTorque tau0 = torque.begin;
  const WheelTorque tau_mid = lerp(torque, 0.5);
  const WheelTorque tau1 = torque.end;
  const Wrench f0 = total_wrench(disturbances, t);
  const Wrench f_mid = total_wrench(disturbances, t + h2);
  const Wrench f1 = total_wrench(disturbances, t + h);

  // Classical RK4 on (x0, y0, phi, wl, wr); wheel angles follow from the rates' stages.
  const Rate k1 = rate(model, s.phi_rad, s.wl_radps, s.wr_radps, tau0, f0);
  const Rate k2 = rate(model, s.phi_rad + h2 * k1.dphi, s.wl_radps + h2 * k1.dwl,
                       s.wr_radps + h2 * k1.dwr, tau_mid, f_mid);
  const Rate k3 = rate(model, s.phi_rad + h2 * k2.dphi, s.wl_radps + h2 * k2.dwl,
                       s.wr_radps + h2 * k2.dwr, tau_mid, f_mid);
  const Rate k4 = rate(model, s.phi_rad + h * k3.dphi, s.wl_radps + h * k3.dwl,
                       s.wr_radps + h * k3.dwr, tau1, f1);

  const double sixth = h / 6.0;
  // Wheel angle rates at the stages are the stage wheel rates themselves.
  const double wl2 = s.wl_radps + h2 * k1.dwl;
  const double wl3 = s.wl_radps + h2 * k2.dwl;
  const double wl4 = s.wl_radps + h * k3.dwl;
  const double wr2 = s.wr_radps + h2 * k1.dwr;
  const double wr3 = s.wr_radps + h2 * k2.dwr;
  const double wr4 = s.wr_radps + h * k3.dwr;
  s.theta_l_rad += sixth * (s.wl_radps + 2.0 * wl2 + 2.0 * wl3 + wl4);
  s.theta_r_rad += sixth * (s.wr_radps + 2.0 * wr2 + 2.0 * wr3 + wr4);
  s.x0_m += sixth * (k1.dx + 2.0 * k2.dx + 2.0 * k3.dx + k4.dx);
  s.y0_m += sixth * (k1.dy + 2.0 * k2.dy + 2.0 * k3.dy + k4.dy);
  s.phi_rad += sixth * (k1.dphi + 2.0 * k2.dphi + 2.0 * k3.dphi + k4.dphi);
  s.wl_radps += sixth * (k1.dwl + 2.0 * k2.dwl + 2.0 * k3.dwl + k4.dwl);
  s.wr_radps += sixth * (k1.dwr + 2.0 * k2.dwr + 2.0 * k3.dwr + k4.dwr);
}

void step_wheel_speed(const RobotModel& model, RobotState& s, double wl, double wr, double dt) {
  const double r = model.r();
  const double u = 0.5 * r * (wl + wr);
  const double w = 0.5 * r * (wr - wl) / model.b();
  // Exact arc for constant (u, w): the chord has length u dt sinc(w dt / 2) and points along the
  // mid-step heading. The sinc form stays exact as w -> 0.
  const double half = 0.5 * w * dt;
  const double sinc = std::abs(half) < 1e-4 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double chord = u * dt * sinc;
  const double mid = s.phi_rad + half;
  s.x0_m += chord * std::cos(mid);
  s.y0_m += chord * std::sin(mid);
  s.phi_rad += w * dt;
  s.theta_l_rad += wl * dt;
  s.theta_r_rad += wr * dt;
  s.wl_radps = wl;
  s.wr_radps = wr;
}

}  // namespace echelon::sim
