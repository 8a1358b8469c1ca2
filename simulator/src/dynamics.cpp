#include "echelon/simulator/dynamics.hpp"

namespace echelon::sim {

namespace {

struct Rate {
  double dx, dy, dphi, dwl, dwr;
};

// Reduced equations (docs/dynamics.md), with u the forward speed of p0 and w the yaw rate:
//   mass_u    du/dt = (tau_l + tau_r)/r + F_long + m_c d w^2
//   inertia_w dw/dt = b (tau_r - tau_l)/r + M_z + d F_lat - m_c d u w
// F_long, F_lat are the external force at pc in the body frame; its lateral part acts on the
// yaw through the lever d (the constraint force at the axle takes the rest). (c, s) are the
// cosine and sine of the heading.
inline Rate rate(const StepCoefficients& k, double c, double s, double wl, double wr,
                 WheelTorque tau, const Wrench& f) {
  const double u = k.half_r * (wl + wr);
  const double w = k.r_over_2b * (wr - wl);
  const double tl = tau.left_nm - k.viscous * wl;
  const double tr = tau.right_nm - k.viscous * wr;
  double force_u = (tl + tr) * k.inv_r + k.mcd * w * w;
  double torque_w = (tr - tl) * k.b_over_r - k.mcd * u * w;
  if (f.fx_n != 0.0 || f.fy_n != 0.0 || f.mz_nm != 0.0) {  // rare: a disturbance window
    force_u += f.fx_n * c + f.fy_n * s;
    torque_w += f.mz_nm + k.d * (f.fy_n * c - f.fx_n * s);
  }
  const double du = force_u * k.inv_mass_u;
  const double dw = torque_w * k.inv_inertia_w;
  return {u * c, u * s, w, (du - k.b * dw) * k.inv_r, (du + k.b * dw) * k.inv_r};
}

// cos and sin of phi + delta from those of phi. The stage offsets of an RK4 step are small,
// and for |delta| < 0.05 these Taylor series are exact to rounding (the first omitted terms are
// below 1e-19), which saves three of the four sin/cos pairs of a step.
inline void rotate(double c, double s, double delta, double& c_out, double& s_out) {
  double cd, sd;
  if (std::abs(delta) < 0.05) {
    const double d2 = delta * delta;
    // Multiplications by the reciprocals: a division would lengthen the dependency chain.
    sd = delta * (1.0 - d2 * (1.0 / 6.0) *
                            (1.0 - d2 * (1.0 / 20.0) *
                                       (1.0 - d2 * (1.0 / 42.0) * (1.0 - d2 * (1.0 / 72.0)))));
    cd =
        1.0 - d2 * 0.5 *
                  (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))));
  } else {
    sd = std::sin(delta);
    cd = std::cos(delta);
  }
  c_out = c * cd - s * sd;
  s_out = s * cd + c * sd;
}

inline WheelTorque lerp(const TorqueSegment& seg, double fraction) {
  return {seg.begin.left_nm + (seg.end.left_nm - seg.begin.left_nm) * fraction,
          seg.begin.right_nm + (seg.end.right_nm - seg.begin.right_nm) * fraction};
}

}  // namespace

WheelAcceleration wheel_acceleration(const RobotModel& model, double phi, double wl, double wr,
                                     WheelTorque tau, const Wrench& wrench) {
  const Rate r = rate(model.coefficients(), std::cos(phi), std::sin(phi), wl, wr, tau, wrench);
  return {r.dwl, r.dwr};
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

// Classical RK4 on (x0, y0, phi, wl, wr) for N robots at once; wheel angles follow from the
// rates' stages. Every lane does exactly the arithmetic of a lone robot (so results do not
// depend on N), but N independent dependency chains overlap in the pipeline: a single robot's
// step is a serial chain of four stages.
struct Lane {
  const StepCoefficients* k;
  RobotState* s;
  WheelTorque tau[3];  // start, middle, end of the step
  Wrench f[3];
};

template <std::size_t N>
void rk4(Lane* lanes, double dt) {
  const double h = dt;
  const double h2 = 0.5 * dt;
  double c1[N], s1[N], c[N], sn[N];
  Rate k1[N], k2[N], k3[N], k4[N];
  for (std::size_t j = 0; j < N; ++j) {
    c1[j] = std::cos(lanes[j].s->phi_rad);
    s1[j] = std::sin(lanes[j].s->phi_rad);
  }
  for (std::size_t j = 0; j < N; ++j) {
    const RobotState& s = *lanes[j].s;
    k1[j] = rate(*lanes[j].k, c1[j], s1[j], s.wl_radps, s.wr_radps, lanes[j].tau[0], lanes[j].f[0]);
  }
  for (std::size_t j = 0; j < N; ++j) {
    const RobotState& s = *lanes[j].s;
    rotate(c1[j], s1[j], h2 * k1[j].dphi, c[j], sn[j]);
    k2[j] = rate(*lanes[j].k, c[j], sn[j], s.wl_radps + h2 * k1[j].dwl, s.wr_radps + h2 * k1[j].dwr,
                 lanes[j].tau[1], lanes[j].f[1]);
  }
  for (std::size_t j = 0; j < N; ++j) {
    const RobotState& s = *lanes[j].s;
    rotate(c1[j], s1[j], h2 * k2[j].dphi, c[j], sn[j]);
    k3[j] = rate(*lanes[j].k, c[j], sn[j], s.wl_radps + h2 * k2[j].dwl, s.wr_radps + h2 * k2[j].dwr,
                 lanes[j].tau[1], lanes[j].f[1]);
  }
  for (std::size_t j = 0; j < N; ++j) {
    const RobotState& s = *lanes[j].s;
    rotate(c1[j], s1[j], h * k3[j].dphi, c[j], sn[j]);
    k4[j] = rate(*lanes[j].k, c[j], sn[j], s.wl_radps + h * k3[j].dwl, s.wr_radps + h * k3[j].dwr,
                 lanes[j].tau[2], lanes[j].f[2]);
  }
  const double sixth = h * (1.0 / 6.0);
  for (std::size_t j = 0; j < N; ++j) {
    RobotState& s = *lanes[j].s;
    // Wheel angle rates at the stages are the stage wheel rates themselves.
    const double wl2 = s.wl_radps + h2 * k1[j].dwl;
    const double wl3 = s.wl_radps + h2 * k2[j].dwl;
    const double wl4 = s.wl_radps + h * k3[j].dwl;
    const double wr2 = s.wr_radps + h2 * k1[j].dwr;
    const double wr3 = s.wr_radps + h2 * k2[j].dwr;
    const double wr4 = s.wr_radps + h * k3[j].dwr;
    s.theta_l_rad += sixth * (s.wl_radps + 2.0 * wl2 + 2.0 * wl3 + wl4);
    s.theta_r_rad += sixth * (s.wr_radps + 2.0 * wr2 + 2.0 * wr3 + wr4);
    s.x0_m += sixth * (k1[j].dx + 2.0 * k2[j].dx + 2.0 * k3[j].dx + k4[j].dx);
    s.y0_m += sixth * (k1[j].dy + 2.0 * k2[j].dy + 2.0 * k3[j].dy + k4[j].dy);
    s.phi_rad += sixth * (k1[j].dphi + 2.0 * k2[j].dphi + 2.0 * k3[j].dphi + k4[j].dphi);
    s.wl_radps += sixth * (k1[j].dwl + 2.0 * k2[j].dwl + 2.0 * k3[j].dwl + k4[j].dwl);
    s.wr_radps += sixth * (k1[j].dwr + 2.0 * k2[j].dwr + 2.0 * k3[j].dwr + k4[j].dwr);
  }
}

Lane make_lane(const StepRequest& r, double t, double dt) {
  return Lane{&r.model->coefficients(),
              r.state,
              {r.torque.begin, lerp(r.torque, 0.5), r.torque.end},
              {total_wrench(r.disturbances, t), total_wrench(r.disturbances, t + 0.5 * dt),
               total_wrench(r.disturbances, t + dt)}};
}

}  // namespace

void step_torque(const RobotModel& model, RobotState& s, const TorqueSegment& torque,
                 std::span<const Disturbance> disturbances, double t, double dt) {
  Lane lane = make_lane({&model, &s, torque, disturbances}, t, dt);
  rk4<1>(&lane, dt);
}

void step_torque(std::span<const StepRequest> robots, double t, double dt) {
  constexpr std::size_t kBlock = 4;
  std::size_t i = 0;
  for (; i + kBlock <= robots.size(); i += kBlock) {
    Lane lanes[kBlock];
    for (std::size_t j = 0; j < kBlock; ++j) lanes[j] = make_lane(robots[i + j], t, dt);
    rk4<kBlock>(lanes, dt);
  }
  for (; i < robots.size(); ++i) {
    Lane lane = make_lane(robots[i], t, dt);
    rk4<1>(&lane, dt);
  }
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
