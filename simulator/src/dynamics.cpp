#include "echelon/simulator/dynamics.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <stdexcept>

namespace echelon::sim {

namespace {

// For the helpers of the vectorized loop: inlined whatever the compiler's size heuristics say
// (a call in the loop stops its vectorization).
#if defined(__GNUC__)
#define ECHELON_SIM_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define ECHELON_SIM_ALWAYS_INLINE inline
#endif

// The polynomial sincos without its fallback (|x| < kPolynomialSinCosLimit). Branch-free, so a
// loop of it over a block vectorizes. Quadrant q = round(x 2/pi) mod 4, found by the round-to-
// nearest of adding 1.5 * 2^52 (its low mantissa bits are then those of q); r = x - q pi/2 with
// pi/2 in three parts, the first two of 32 bits so that q * part is exact for |q| < 2^21.
constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
constexpr double kHalfPiHigh = 0x1.921fb544p+0;
constexpr double kHalfPiMid = 0x1.0b4611a6p-34;
constexpr double kHalfPiLow = 0x1.3198a2e037073p-69;
constexpr double kRoundShift = 0x1.8p52;

constexpr double inverse_factorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; ++i) f *= i;
  return 1.0 / f;
}

ECHELON_SIM_ALWAYS_INLINE void polynomial_core(double x, double& sin_x, double& cos_x) {
  const double shifted = x * kTwoOverPi + kRoundShift;
  const std::uint64_t q = std::bit_cast<std::uint64_t>(shifted);
  const double k = shifted - kRoundShift;
  const double r = ((x - k * kHalfPiHigh) - k * kHalfPiMid) - k * kHalfPiLow;
  const double z = r * r;
  constexpr auto f = inverse_factorial;
  // sin r = r - r^3/3! + ... - r^15/15!, cos r = 1 - r^2/2 + ... + r^16/16!; the rounding error
  // of 1 - r^2/2 is put back (both subtractions that find it are exact, Sterbenz).
  const double sp =
      -f(3) + z * (f(5) + z * (-f(7) + z * (f(9) + z * (-f(11) + z * (f(13) + z * -f(15))))));
  const double s = r + r * z * sp;
  const double cp =
      f(4) + z * (-f(6) + z * (f(8) + z * (-f(10) + z * (f(12) + z * (-f(14) + z * f(16))))));
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  const double c = w + (((1.0 - w) - hz) + z * z * cp);
  // Quadrant q: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s); bit masks, since GCC does not
  // vectorize `?:` on doubles here.
  const std::uint64_t swap = std::uint64_t{0} - (q & 1);
  const std::uint64_t sb = std::bit_cast<std::uint64_t>(s);
  const std::uint64_t cb = std::bit_cast<std::uint64_t>(c);
  sin_x = std::bit_cast<double>(((sb & ~swap) | (cb & swap)) ^ ((q & 2) << 62));
  cos_x = std::bit_cast<double>(((cb & ~swap) | (sb & swap)) ^ (((q + 1) & 2) << 62));
}

inline bool polynomial_covers(double x) { return std::abs(x) < kPolynomialSinCosLimit; }

// The integrator's arithmetic for each SinCos mode: how the heading's sine and cosine are found
// at the first stage, and at the other three (the heading turned by the stage's small increment
// delta: a series where it is exact to rounding, else sin/cos of delta).
//
// Classic (SinCos::kLibm) is the integrator of before issue 16, operation for operation. Lean
// (SinCos::kPolynomial) vectorizes and is shorter: the polynomial sincos, and a series of fewer
// terms for |delta| < 0.01 (a 1 ms step's stages turn by up to w dt: 0.01 rad at 10 rad/s;
// beyond, the general path), whose first omitted terms are below 3e-18.
struct Classic {
  static constexpr SinCos kMode = SinCos::kLibm;
  static constexpr double kSeriesLimit = 0.05;
  static void sincos(double x, double& sin_x, double& cos_x) {
    cos_x = std::cos(x);
    sin_x = std::sin(x);
  }
  ECHELON_SIM_ALWAYS_INLINE static void series(double delta, double& sd, double& cd) {
    const double d2 = delta * delta;
    // Multiplications by the reciprocals: a division would lengthen the dependency chain.
    sd = delta * (1.0 - d2 * (1.0 / 6.0) *
                            (1.0 - d2 * (1.0 / 20.0) *
                                       (1.0 - d2 * (1.0 / 42.0) * (1.0 - d2 * (1.0 / 72.0)))));
    cd =
        1.0 - d2 * 0.5 *
                  (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0))));
  }
};

struct Lean {
  static constexpr SinCos kMode = SinCos::kPolynomial;
  static constexpr double kSeriesLimit = 0.01;
  static void sincos(double x, double& sin_x, double& cos_x) {
    if (polynomial_covers(x)) {
      polynomial_core(x, sin_x, cos_x);
    } else {
      cos_x = std::cos(x);
      sin_x = std::sin(x);
    }
  }
  ECHELON_SIM_ALWAYS_INLINE static void series(double delta, double& sd, double& cd) {
    const double d2 = delta * delta;
    sd = delta - delta * d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0));
    cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0)));
  }
};

// k1 + 2 k2 + 2 k3 + k4 of RK4, in this order. (Grouped as k1 + 2 (k2 + k3) + k4 it would save
// an operation, but the heading's rounding would change and positions move by up to 4e-12 m
// over a minute.)
ECHELON_SIM_ALWAYS_INLINE double rk4_sum(double a, double b, double c, double d) {
  return a + 2.0 * b + 2.0 * c + d;
}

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

ECHELON_SIM_ALWAYS_INLINE void rotate_by(double c, double s, double sd, double cd, double& c_out,
                                         double& s_out) {
  c_out = c * cd - s * sd;
  s_out = s * cd + c * sd;
}

// cos and sin of phi + delta from those of phi. The stage offsets of an RK4 step are small, so
// the series saves three of the four sin/cos pairs of a step.
template <class P>
inline void rotate(double c, double s, double delta, double& c_out, double& s_out) {
  double cd, sd;
  if (std::abs(delta) < P::kSeriesLimit)
    P::series(delta, sd, cd);
  else
    P::sincos(delta, sd, cd);
  rotate_by(c, s, sd, cd, c_out, s_out);
}

inline WheelTorque lerp(const TorqueSegment& seg, double fraction) {
  return {seg.begin.left_nm + (seg.end.left_nm - seg.begin.left_nm) * fraction,
          seg.begin.right_nm + (seg.end.right_nm - seg.begin.right_nm) * fraction};
}

}  // namespace

void sincos_polynomial(double x, double& sin_x, double& cos_x) { Lean::sincos(x, sin_x, cos_x); }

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
// step is a serial chain of four stages. The general path: any torque segment, disturbances,
// any heading increment.
struct Lane {
  const StepCoefficients* k;
  RobotState* s;
  WheelTorque tau[3];  // start, middle, end of the step
  Wrench f[3];
};

template <class P, std::size_t N>
void rk4(Lane* lanes, double dt) {
  const double h = dt;
  const double h2 = 0.5 * dt;
  double c1[N], s1[N], c[N], sn[N];
  Rate k1[N], k2[N], k3[N], k4[N];
  for (std::size_t j = 0; j < N; ++j) P::sincos(lanes[j].s->phi_rad, s1[j], c1[j]);
  for (std::size_t j = 0; j < N; ++j) {
    const RobotState& s = *lanes[j].s;
    k1[j] = rate(*lanes[j].k, c1[j], s1[j], s.wl_radps, s.wr_radps, lanes[j].tau[0], lanes[j].f[0]);
  }
  for (std::size_t j = 0; j < N; ++j) {
    const RobotState& s = *lanes[j].s;
    rotate<P>(c1[j], s1[j], h2 * k1[j].dphi, c[j], sn[j]);
    k2[j] = rate(*lanes[j].k, c[j], sn[j], s.wl_radps + h2 * k1[j].dwl, s.wr_radps + h2 * k1[j].dwr,
                 lanes[j].tau[1], lanes[j].f[1]);
  }
  for (std::size_t j = 0; j < N; ++j) {
    const RobotState& s = *lanes[j].s;
    rotate<P>(c1[j], s1[j], h2 * k2[j].dphi, c[j], sn[j]);
    k3[j] = rate(*lanes[j].k, c[j], sn[j], s.wl_radps + h2 * k2[j].dwl, s.wr_radps + h2 * k2[j].dwr,
                 lanes[j].tau[1], lanes[j].f[1]);
  }
  for (std::size_t j = 0; j < N; ++j) {
    const RobotState& s = *lanes[j].s;
    rotate<P>(c1[j], s1[j], h * k3[j].dphi, c[j], sn[j]);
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
    s.theta_l_rad += sixth * rk4_sum(s.wl_radps, wl2, wl3, wl4);
    s.theta_r_rad += sixth * rk4_sum(s.wr_radps, wr2, wr3, wr4);
    s.x0_m += sixth * rk4_sum(k1[j].dx, k2[j].dx, k3[j].dx, k4[j].dx);
    s.y0_m += sixth * rk4_sum(k1[j].dy, k2[j].dy, k3[j].dy, k4[j].dy);
    s.phi_rad += sixth * rk4_sum(k1[j].dphi, k2[j].dphi, k3[j].dphi, k4[j].dphi);
    s.wl_radps += sixth * rk4_sum(k1[j].dwl, k2[j].dwl, k3[j].dwl, k4[j].dwl);
    s.wr_radps += sixth * rk4_sum(k1[j].dwr, k2[j].dwr, k3[j].dwr, k4[j].dwr);
  }
}

template <std::size_t N>
void rk4(SinCos mode, Lane* lanes, double dt) {
  if (mode == SinCos::kPolynomial)
    rk4<Lean, N>(lanes, dt);
  else
    rk4<Classic, N>(lanes, dt);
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
                 std::span<const Disturbance> disturbances, double t, double dt, SinCos sincos) {
  Lane lane = make_lane({&model, &s, torque, disturbances}, t, dt);
  rk4<1>(sincos, &lane, dt);
}

void step_torque(std::span<const StepRequest> robots, double t, double dt, SinCos sincos) {
  constexpr std::size_t kBlock = 4;
  std::size_t i = 0;
  for (; i + kBlock <= robots.size(); i += kBlock) {
    Lane lanes[kBlock];
    for (std::size_t j = 0; j < kBlock; ++j) lanes[j] = make_lane(robots[i + j], t, dt);
    rk4<kBlock>(sincos, lanes, dt);
  }
  for (; i < robots.size(); ++i) {
    Lane lane = make_lane(robots[i], t, dt);
    rk4<1>(sincos, &lane, dt);
  }
}

namespace {

// step_torque_undisturbed runs over the robots in chunks of up to kLanes: a loop over the
// arrays that the compiler vectorizes (one robot a lane), then the chunk's results copied into
// the RobotStates, or the general path for the few lanes it does not cover. Each lane does the
// arithmetic of rate() and rk4() above operation for operation, so results are those of
// step_torque bit for bit; without viscous friction the torque terms are the same at every
// stage and computed once (tau - 0 * w is tau).
constexpr std::size_t kLanes = 64;

// The robots' own coefficients when they are not all the same, a chunk's worth.
struct CoefficientLanes {
  double half_r[kLanes], r_over_2b[kLanes], inv_r[kLanes], b_over_r[kLanes];
  double inv_mass_u[kLanes], inv_inertia_w[kLanes], mcd[kLanes], b[kLanes], viscous[kLanes];
};

// One lane's coefficients: the shared set, or lane j of the chunk's.
struct LaneCoefficients {
  double half_r, r_over_2b, inv_r, b_over_r, inv_mass_u, inv_inertia_w, mcd, b, viscous;
};

template <bool kShared>
ECHELON_SIM_ALWAYS_INLINE LaneCoefficients coefficients_of(const StepCoefficients& shared,
                                                           const CoefficientLanes& l,
                                                           std::size_t j) {
  if constexpr (kShared) {
    return {shared.half_r,   shared.r_over_2b,  shared.inv_r,
            shared.b_over_r, shared.inv_mass_u, shared.inv_inertia_w,
            shared.mcd,      shared.b,          shared.viscous};
  } else {
    return {l.half_r[j],        l.r_over_2b[j], l.inv_r[j], l.b_over_r[j], l.inv_mass_u[j],
            l.inv_inertia_w[j], l.mcd[j],       l.b[j],     l.viscous[j]};
  }
}

// rate() without a wrench, the torque terms given: force_u0 = (tau_l + tau_r) / r and
// torque_w0 = b (tau_r - tau_l) / r (no friction), or computed from the torques (friction).
template <bool kViscous>
ECHELON_SIM_ALWAYS_INLINE Rate lane_rate(const LaneCoefficients& k, double c, double s, double wl,
                                         double wr, double tl, double tr, double force_u0,
                                         double torque_w0) {
  const double u = k.half_r * (wl + wr);
  const double w = k.r_over_2b * (wr - wl);
  double force_u, torque_w;
  if constexpr (kViscous) {
    const double fl = tl - k.viscous * wl;
    const double fr = tr - k.viscous * wr;
    force_u = (fl + fr) * k.inv_r + k.mcd * w * w;
    torque_w = (fr - fl) * k.b_over_r - k.mcd * u * w;
  } else {
    force_u = force_u0 + k.mcd * w * w;
    torque_w = torque_w0 - k.mcd * u * w;
  }
  const double du = force_u * k.inv_mass_u;
  const double dw = torque_w * k.inv_inertia_w;
  return {u * c, u * s, w, (du - k.b * dw) * k.inv_r, (du + k.b * dw) * k.inv_r};
}

// The heading of (c1, s1) turned by delta by the series (the caller checks that it covers
// delta); turn keeps the largest |delta|.
template <class P>
ECHELON_SIM_ALWAYS_INLINE void lane_turn(double c1, double s1, double delta, double& c, double& s,
                                         double& turn) {
  double sd, cd;
  P::series(delta, sd, cd);
  rotate_by(c1, s1, sd, cd, c, s);
  turn = std::max(turn, std::abs(delta));
}

// Lean: a heading at or beyond half the polynomial's range counts as a turn beyond the series
// (|phi| * kFarHeading >= kSeriesLimit), so that the caller sends it to the general path, which
// decides exactly.
constexpr double kFarHeading = 2.0 * Lean::kSeriesLimit / kPolynomialSinCosLimit;

// With GCC on x86-64 the loop below is compiled twice, for the baseline (SSE2: 2 lanes a
// register) and for AVX2 (4 lanes), and the dynamic loader picks the one the machine runs.
// AVX2 without FMA: both versions round every operation alike, so they give the same bits.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__AVX2__)
#define ECHELON_SIM_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ECHELON_SIM_VECTOR_CLONES
#endif

// RK4 of robots 0..m-1 of the arrays in place, as if every heading increment were within the
// series' range and the heading within the polynomial's: the caller takes the general path for
// the lanes that are not (turn[j] >= P::kSeriesLimit). Libm: c1, s1 are the heading's cosine
// and sine, computed beforehand.
template <class P, bool kLinear, bool kViscous, bool kShared>
ECHELON_SIM_VECTOR_CLONES void step_lanes(
    std::size_t m, double dt, const StepCoefficients& shared,
    const CoefficientLanes* __restrict lanes, double* __restrict x, double* __restrict y,
    double* __restrict phi, double* __restrict theta_l, double* __restrict theta_r,
    double* __restrict wl_in, double* __restrict wr_in, const WheelTorque* __restrict begin,
    const WheelTorque* __restrict end, const double* __restrict c1_in,
    const double* __restrict s1_in, double* __restrict turn_out) {
  const double h = dt;
  const double h2 = 0.5 * dt;
  const double sixth = h * (1.0 / 6.0);
  for (std::size_t j = 0; j < m; ++j) {
    const LaneCoefficients k = coefficients_of<kShared>(shared, *lanes, j);
    double turn = 0.0;
    double c1, s1;
    if constexpr (P::kMode == SinCos::kPolynomial) {
      polynomial_core(phi[j], s1, c1);
      turn = std::abs(phi[j]) * kFarHeading;
    } else {
      c1 = c1_in[j];
      s1 = s1_in[j];
    }
    // Torques at the start, middle (lerp(segment, 0.5)) and end of the step.
    const double tl1 = begin[j].left_nm;
    const double tr1 = begin[j].right_nm;
    double tl2 = tl1, tr2 = tr1, tl4 = tl1, tr4 = tr1;
    if constexpr (kLinear) {
      tl4 = end[j].left_nm;
      tr4 = end[j].right_nm;
      tl2 = tl1 + (tl4 - tl1) * 0.5;
      tr2 = tr1 + (tr4 - tr1) * 0.5;
    }
    const double fu1 = (tl1 + tr1) * k.inv_r;
    const double tw1 = (tr1 - tl1) * k.b_over_r;
    double fu2 = fu1, tw2 = tw1, fu4 = fu1, tw4 = tw1;
    if constexpr (kLinear && !kViscous) {
      fu2 = (tl2 + tr2) * k.inv_r;
      tw2 = (tr2 - tl2) * k.b_over_r;
      fu4 = (tl4 + tr4) * k.inv_r;
      tw4 = (tr4 - tl4) * k.b_over_r;
    }
    const double wl = wl_in[j];
    const double wr = wr_in[j];
    const Rate k1 = lane_rate<kViscous>(k, c1, s1, wl, wr, tl1, tr1, fu1, tw1);
    double c, s;
    lane_turn<P>(c1, s1, h2 * k1.dphi, c, s, turn);
    const double wl2 = wl + h2 * k1.dwl;
    const double wr2 = wr + h2 * k1.dwr;
    const Rate k2 = lane_rate<kViscous>(k, c, s, wl2, wr2, tl2, tr2, fu2, tw2);
    lane_turn<P>(c1, s1, h2 * k2.dphi, c, s, turn);
    const double wl3 = wl + h2 * k2.dwl;
    const double wr3 = wr + h2 * k2.dwr;
    const Rate k3 = lane_rate<kViscous>(k, c, s, wl3, wr3, tl2, tr2, fu2, tw2);
    lane_turn<P>(c1, s1, h * k3.dphi, c, s, turn);
    const double wl4 = wl + h * k3.dwl;
    const double wr4 = wr + h * k3.dwr;
    const Rate k4 = lane_rate<kViscous>(k, c, s, wl4, wr4, tl4, tr4, fu4, tw4);
    theta_l[j] += sixth * rk4_sum(wl, wl2, wl3, wl4);
    theta_r[j] += sixth * rk4_sum(wr, wr2, wr3, wr4);
    x[j] += sixth * rk4_sum(k1.dx, k2.dx, k3.dx, k4.dx);
    y[j] += sixth * rk4_sum(k1.dy, k2.dy, k3.dy, k4.dy);
    phi[j] += sixth * rk4_sum(k1.dphi, k2.dphi, k3.dphi, k4.dphi);
    wl_in[j] = wl + sixth * rk4_sum(k1.dwl, k2.dwl, k3.dwl, k4.dwl);
    wr_in[j] = wr + sixth * rk4_sum(k1.dwr, k2.dwr, k3.dwr, k4.dwr);
    turn_out[j] = turn;
  }
}

template <class P, bool kLinear, bool kViscous, bool kShared>
void step_chunks(std::span<const StepCoefficients> k, std::span<RobotState> states,
                 const StateArrays& a, const WheelTorque* begin, const WheelTorque* end,
                 double dt) {
  CoefficientLanes lanes;
  double c1[kLanes], s1[kLanes], turn[kLanes];
  const std::size_t n = states.size();
  for (std::size_t first = 0; first < n; first += kLanes) {
    const std::size_t m = std::min(kLanes, n - first);
    if constexpr (!kShared) {
      for (std::size_t j = 0; j < m; ++j) {
        const StepCoefficients& q = k[first + j];
        lanes.half_r[j] = q.half_r;
        lanes.r_over_2b[j] = q.r_over_2b;
        lanes.inv_r[j] = q.inv_r;
        lanes.b_over_r[j] = q.b_over_r;
        lanes.inv_mass_u[j] = q.inv_mass_u;
        lanes.inv_inertia_w[j] = q.inv_inertia_w;
        lanes.mcd[j] = q.mcd;
        lanes.b[j] = q.b;
        lanes.viscous[j] = q.viscous;
      }
    }
    if constexpr (P::kMode == SinCos::kLibm) {
      for (std::size_t j = 0; j < m; ++j) P::sincos(a.phi_rad[first + j], s1[j], c1[j]);
    }
    step_lanes<P, kLinear, kViscous, kShared>(
        m, dt, k[0], &lanes, a.x0_m + first, a.y0_m + first, a.phi_rad + first,
        a.theta_l_rad + first, a.theta_r_rad + first, a.wl_radps + first, a.wr_radps + first,
        begin + first, end + first, c1, s1, turn);
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t i = first + j;
      if (!(turn[j] < P::kSeriesLimit)) [[unlikely]] {
        // A heading increment beyond the series (or a heading far out): the general path, from
        // the state still in states[i].
        const TorqueSegment seg{begin[i], end[i]};
        Lane lane{&k[kShared ? 0 : i], &states[i], {seg.begin, lerp(seg, 0.5), seg.end}, {}};
        rk4<P, 1>(&lane, dt);
        a.set(i, states[i]);
        continue;
      }
      states[i] = a.get(i);
    }
  }
}

template <class P, bool kLinear>
void step_chunks(std::span<const StepCoefficients> k, std::span<RobotState> states,
                 const StateArrays& a, const WheelTorque* begin, const WheelTorque* end,
                 double dt) {
  bool viscous = false;
  for (const StepCoefficients& q : k) viscous = viscous || q.viscous != 0.0;
  const bool shared = k.size() == 1;
  if (viscous)
    shared ? step_chunks<P, kLinear, true, true>(k, states, a, begin, end, dt)
           : step_chunks<P, kLinear, true, false>(k, states, a, begin, end, dt);
  else
    shared ? step_chunks<P, kLinear, false, true>(k, states, a, begin, end, dt)
           : step_chunks<P, kLinear, false, false>(k, states, a, begin, end, dt);
}

template <class P>
void step_chunks(std::span<const StepCoefficients> k, std::span<RobotState> states,
                 const StateArrays& a, std::span<const WheelTorque> begin,
                 std::span<const WheelTorque> end, double dt) {
  // Held: the end of the segment is its beginning.
  if (end.empty())
    step_chunks<P, false>(k, states, a, begin.data(), begin.data(), dt);
  else
    step_chunks<P, true>(k, states, a, begin.data(), end.data(), dt);
}

}  // namespace

void step_torque_undisturbed(std::span<const StepCoefficients> coefficients,
                             std::span<RobotState> states, const StateArrays& arrays,
                             std::span<const WheelTorque> begin, std::span<const WheelTorque> end,
                             double dt, SinCos sincos) {
  const std::size_t n = states.size();
  if ((coefficients.size() != 1 && coefficients.size() != n) || begin.size() != n ||
      (!end.empty() && end.size() != n))
    throw std::invalid_argument("step_torque_undisturbed: spans of different robot counts");
  if (n == 0) return;
  if (sincos == SinCos::kPolynomial)
    step_chunks<Lean>(coefficients, states, arrays, begin, end, dt);
  else
    step_chunks<Classic>(coefficients, states, arrays, begin, end, dt);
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
