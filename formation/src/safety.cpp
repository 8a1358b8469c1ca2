#include "echelon/formation/safety.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "echelon/formation/network.hpp"

namespace echelon::formation {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kAtRest = 1e-3;    // m/s and rad/s: braking is over
constexpr int kSubsteps = 4;        // of the reduced model per control period
constexpr int kGrid = 11;           // the coarse search: kGrid x kGrid torque pairs
constexpr int kRefinements = 6;     // halvings of the pattern search's step
constexpr std::size_t kStarts = 4;  // of the pattern search
constexpr int kMaxTicks = 2000;     // of any rollout (40 s at 50 Hz)

double distance(const control::WheelTorqueCommand& a, const control::WheelTorqueCommand& b) {
  return std::hypot(a.left_nm - b.left_nm, a.right_nm - b.right_nm);
}

void positive(std::vector<std::string>& out, const char* name, double v) {
  if (!std::isfinite(v) || v <= 0.0) out.push_back(std::string(name) + " must be > 0");
}

}  // namespace

std::vector<std::string> SafetyParams::validate() const {
  std::vector<std::string> problems;
  if (!std::isfinite(clearance_m) || clearance_m < 0.0)
    problems.push_back("clearance_m must be >= 0");
  positive(problems, "brake_decel_mps2", brake_decel_mps2);
  positive(problems, "brake_yaw_decel_radps2", brake_yaw_decel_radps2);
  positive(problems, "peer_decel_mps2", peer_decel_mps2);
  positive(problems, "peer_silent_after_s", peer_silent_after_s);
  positive(problems, "watchdog_timeout_s", watchdog_timeout_s);
  positive(problems, "watchdog_settle_mps", watchdog_settle_mps);
  if (!std::isfinite(model_margin_m) || model_margin_m < 0.0)
    problems.push_back("model_margin_m must be >= 0");
  if (!std::isfinite(yield_after_s) || yield_after_s < 0.0)
    problems.push_back("yield_after_s must be >= 0");
  if (!std::isfinite(yield_for_s) || yield_for_s < 0.0)
    problems.push_back("yield_for_s must be >= 0");
  if (!std::isfinite(yield_speed_mps) || yield_speed_mps < 0.0)
    problems.push_back("yield_speed_mps must be >= 0");
  return problems;
}

SafetyFilter::SafetyFilter(const SafetyParams& params, const control::VelocityLoopParams& model,
                           const Footprint& footprint, double period_s)
    : p_(params),
      m_(model),
      f_(footprint),
      dt_(period_s),
      radius_m_(0.5 * std::hypot(footprint.length_m, footprint.width_m)),
      // The most the motors can do: both wheels at the limit, forward or turning.
      max_accel_mps2_(2.0 * model.max_torque_nm / (model.wheel_radius_m * model.mass_u_kg)),
      max_yaw_accel_radps2_(2.0 * model.max_torque_nm * model.half_track_m /
                            (model.wheel_radius_m * model.inertia_w_kgm2)),
      drivers_brake_nm_(std::min(model.max_torque_nm, params.peer_decel_mps2 * model.mass_u_kg *
                                                          model.wheel_radius_m / 2.0)),
      drivers_gain_nms_(drivers_brake_nm_ * model.wheel_radius_m /
                        std::max(params.watchdog_settle_mps, 1e-6)) {}

control::WheelTorqueCommand SafetyFilter::drivers_brake(const control::RobotMeasurement& s) const {
  // Each wheel against its own turning: a robot that turns has its yaw braked first.
  const double wl = (s.speed_mps - m_.half_track_m * s.yaw_rate_radps) / m_.wheel_radius_m;
  const double wr = (s.speed_mps + m_.half_track_m * s.yaw_rate_radps) / m_.wheel_radius_m;
  const auto brake = [&](double w) {
    return std::clamp(-drivers_gain_nms_ * w, -drivers_brake_nm_, drivers_brake_nm_);
  };
  return {brake(wl), brake(wr)};
}

control::RobotMeasurement SafetyFilter::step(const control::RobotMeasurement& s0,
                                             const control::WheelTorqueCommand& tq) const {
  // The reduced equations (docs/dynamics.md), semi-implicit Euler.
  control::RobotMeasurement s = s0;
  const double h = dt_ / kSubsteps;
  const double sum = tq.left_nm + tq.right_nm, diff = tq.right_nm - tq.left_nm;
  for (int i = 0; i < kSubsteps; ++i) {
    const double u = s.speed_mps, w = s.yaw_rate_radps;
    const double du = (sum / m_.wheel_radius_m + m_.mcd_kgm * w * w) / m_.mass_u_kg;
    const double dw =
        (m_.half_track_m * diff / m_.wheel_radius_m - m_.mcd_kgm * u * w) / m_.inertia_w_kgm2;
    s.speed_mps += h * du;
    s.yaw_rate_radps += h * dw;
    const double um = 0.5 * (u + s.speed_mps), wm = 0.5 * (w + s.yaw_rate_radps);
    const double phi_mid = s.heading_rad + 0.5 * h * wm;
    s.x_m += h * um * std::cos(phi_mid);
    s.y_m += h * um * std::sin(phi_mid);
    s.heading_rad += h * wm;
  }
  return s;
}

namespace {
// Torques that decelerate (u, w) at (decel, yaw_decel), reaching zero without overshoot.
control::WheelTorqueCommand brake_at(const control::VelocityLoopParams& m, double dt,
                                     const control::RobotMeasurement& s, double decel,
                                     double yaw_decel) {
  const double u = s.speed_mps, w = s.yaw_rate_radps;
  const double a = -std::copysign(std::min(decel, std::abs(u) / dt), u);
  const double alpha = -std::copysign(std::min(yaw_decel, std::abs(w) / dt), w);
  const control::TorquePair need = control::inverse_dynamics(m, u, w, a, alpha);
  return control::split_torque(need.sum_nm, need.difference_nm, m.max_torque_nm);
}
}  // namespace

control::WheelTorqueCommand SafetyFilter::brake(const control::RobotMeasurement& own) const {
  return brake_at(m_, dt_, own, p_.brake_decel_mps2, p_.brake_yaw_decel_radps2);
}

SafetyFilter::Region SafetyFilter::stopping_region(control::RobotMeasurement s,
                                                   const control::WheelTorqueCommand* first,
                                                   double decel, double yaw_decel,
                                                   double lengthen_m, bool drivers) const {
  Region r;
  if (first) s = step(s, *first);
  const Footprint shape{f_.length_m + 2.0 * lengthen_m, f_.width_m};
  const double shape_radius = 0.5 * std::hypot(shape.length_m, shape.width_m);
  const auto keep = [&] {
    r.poses.push_back({s.x_m, s.y_m, s.heading_rad});
    r.outlines.push_back(place(shape, s.x_m, s.y_m, s.heading_rad));
  };
  keep();
  // Long enough for any speed the motors allow to come to rest (with slack for the limit);
  // bounded before the cast (a forged pose may say anything finite, and stepped on it may
  // overflow: NaN takes the bound too).
  const double needed = std::ceil(
      (std::abs(s.speed_mps) / decel + std::abs(s.yaw_rate_radps) / yaw_decel) * 2.0 / dt_);
  const int max_ticks =
      5 + static_cast<int>(needed < double{kMaxTicks} ? needed : double{kMaxTicks});
  for (int k = 0; k < max_ticks; ++k) {
    if (std::abs(s.speed_mps) < kAtRest && std::abs(s.yaw_rate_radps) < kAtRest) break;
    const Pose before{s.x_m, s.y_m, s.heading_rad};
    s = step(s, drivers ? drivers_brake(s) : brake_at(m_, dt_, s, decel, yaw_decel));
    // Any point of the outline between two poses is within half its travel of one of them.
    r.step_m = std::max(r.step_m, 0.5 * (std::hypot(s.x_m - before.x, s.y_m - before.y) +
                                         std::abs(s.heading_rad - before.phi) * shape_radius));
    keep();
  }
  return r;
}

std::vector<SafetyFilter::Pose> SafetyFilter::stopping_path(const control::RobotMeasurement& s,
                                                            double decel) const {
  return stopping_region(s, nullptr, decel, p_.brake_yaw_decel_radps2).poses;
}

SafetyFilter::Growth SafetyFilter::growth(const control::RobotMeasurement& peer,
                                          double window_s) const {
  // Any torque within the limit for the window: speed and yaw rate off by at most du, dw,
  // heading by dphi, the axle midpoint by the acceleration's half T^2 along and the heading
  // error times the way across. Braking from there stops (2|u| du + du^2) / (2 a) further or
  // sooner, along the path; and turns (2|w| dw + dw^2) / (2 alpha) more, which rotates the rest
  // of the region (out to the stopping distance plus the outline's radius) by that angle. A
  // rotation moves a point across the radius mostly; its part along the heading there is the
  // chord's (1 - cos) and, on a path that turns while it brakes, the heading's swing from the
  // radius' direction (sin). The same swing turns part of a shift along the path across.
  // The path it is compared with already brakes over the window's last period: the speed and
  // yaw rate can differ by that braking too.
  const double T = window_s, u = std::abs(peer.speed_mps), w = std::abs(peer.yaw_rate_radps);
  const double brake = std::max(p_.brake_decel_mps2, p_.peer_decel_mps2);
  const double du = max_accel_mps2_ * T + brake * dt_;
  const double dw = max_yaw_accel_radps2_ * T + p_.brake_yaw_decel_radps2 * dt_;
  const double dphi = 0.5 * (max_yaw_accel_radps2_ * T * T + p_.brake_yaw_decel_radps2 * dt_ * dt_);
  const double stop_max = (u + du) * (u + du) / (2.0 * p_.peer_decel_mps2);
  const double turn =
      std::min(dphi + (2.0 * w * dw + dw * dw) / (2.0 * p_.brake_yaw_decel_radps2), 2.0);
  const double swing = std::min(dphi + (w + dw) * (w + dw) / (2.0 * p_.brake_yaw_decel_radps2),
                                std::numbers::pi / 2);
  const double arm = stop_max + radius_m_;
  const double rotation = turn * arm;  // a chord never exceeds twice the arm (about 2 rad)
  const double shift =
      0.5 * max_accel_mps2_ * T * T + (2.0 * u * du + du * du) / (2.0 * p_.peer_decel_mps2);
  Growth g;
  g.along_m = shift + arm * (1.0 - std::cos(turn)) + rotation * std::sin(swing);
  g.across_m = u * T * dphi + rotation + shift * std::sin(swing);
  return g;
}

std::vector<SafetyFilter::PeerRegion> SafetyFilter::peer_regions(
    const control::RobotMeasurement& own, std::span<const SafetyPeer> peers) const {
  std::vector<PeerRegion> out;
  // How far its own region can reach, whatever this tick's torque: the cull below.
  const double u1 = std::abs(own.speed_mps) + max_accel_mps2_ * dt_;
  const double own_reach = u1 * dt_ + u1 * u1 / (2.0 * p_.brake_decel_mps2) + 0.1;
  for (const SafetyPeer& peer : peers) {
    if (!control::finite(peer.state)) continue;
    const bool silent = peer.age_s > p_.peer_silent_after_s;
    const double age = std::max(0.0, peer.age_s);
    const bool known = peer.command && std::isfinite(peer.command->left_nm) &&
                       std::isfinite(peer.command->right_nm) && age >= dt_ - 1e-9;
    // Where it is now, and over how long a window it may have done anything since.
    //  Alive: the period after its sample went as its command says (stepped, when the sample
    //  carries it), since then it may have done anything, and will this tick.
    //  Silent: that period, then its drivers coasted it (no torque) to their watchdog and braked
    //  it at peer_decel; what is left open is a command it may have sent unheard (without its
    //  command: any command until the watchdog).
    double window = known ? age : age + dt_;
    control::RobotMeasurement now = known ? step(peer.state, *peer.command) : peer.state;
    // The growth is taken at the speed the open window starts from: a silent peer has braked
    // since, but its unheard command acted at the speed it had then (prediction keeps speeds).
    const double opening_u = std::abs(now.speed_mps), opening_w = std::abs(now.yaw_rate_radps);
    if (!silent) {
      now = predict(now, known ? age - dt_ : age);
    } else {
      window = known ? dt_ : p_.watchdog_timeout_s + dt_;
      double t = known ? dt_ : 0.0;
      if (known) {
        // As many periods without torque as the drivers give (MotorDriver::apply), and never
        // past now.
        const int coast = static_cast<int>(std::min(std::floor(p_.watchdog_timeout_s / dt_ + 1e-9),
                                                    static_cast<double>(kMaxTicks)));
        for (int k = 0; k < coast && t < age - 1e-9; t += dt_, ++k) now = step(now, {0.0, 0.0});
      } else {
        now = predict(now, p_.watchdog_timeout_s), t = p_.watchdog_timeout_s;
      }
      // Braking since, up to now: its region starts where it is now, not where it stopped
      // being heard (bounded: a forged pose may say anything finite).
      for (int k = 0; t < age - 1e-9 && k < kMaxTicks; t += dt_, ++k) {
        if (std::abs(now.speed_mps) < kAtRest && std::abs(now.yaw_rate_radps) < kAtRest) break;
        now = step(now, drivers_brake(now));
      }
    }
    control::RobotMeasurement fastest = now;
    fastest.speed_mps = std::max(std::abs(now.speed_mps), opening_u);
    fastest.yaw_rate_radps = std::max(std::abs(now.yaw_rate_radps), opening_w);
    // Stepped from a forged pose, the prediction may overflow: such a peer is skipped, as one
    // whose sample is not a number.
    if (!control::finite(now)) continue;
    const Growth g = growth(fastest, window);
    const double u = std::abs(now.speed_mps);
    const double peer_reach =
        u * dt_ + u * u / (2.0 * std::min(p_.peer_decel_mps2, p_.brake_decel_mps2)) + 0.1;
    const double apart = std::hypot(now.x_m - own.x_m, now.y_m - own.y_m);
    // (A silent peer is not culled: its drivers may brake its yaw before its speed.)
    if (!silent && apart - own_reach - peer_reach - 2.0 * radius_m_ - g.along_m - g.across_m -
                           p_.model_margin_m >
                       p_.clearance_m)
      continue;
    out.push_back({stopping_region(now, nullptr, silent ? p_.peer_decel_mps2 : p_.brake_decel_mps2,
                                   p_.brake_yaw_decel_radps2, g.along_m, silent),
                   g, peer.id});
  }
  return out;
}

template <class Cutoff, class Visit>
bool SafetyFilter::scan(const Region& own, const PeerRegion& peer, Cutoff cutoff,
                        Visit visit) const {
  // Pose against pose at the same time: its own poses start one period on (after the command),
  // a peer's now. Past the end of a rollout the robot stays where it came to rest. visit(k, gap)
  // sees each time whose gap may be below cutoff(k) (the two outlines' circles no further
  // apart), and ends the scan by returning false.
  const double less = own.step_m + peer.region.step_m + peer.growth.across_m + p_.model_margin_m;
  const double circles = 2.0 * radius_m_ + peer.growth.along_m;  // holding the two outlines
  const std::size_t n = std::max(own.poses.size(), peer.region.poses.size() - 1);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = std::min(k, own.poses.size() - 1);
    const std::size_t j = std::min(k + 1, peer.region.poses.size() - 1);
    const Pose& a = own.poses[i];
    const Pose& b = peer.region.poses[j];
    if (std::hypot(a.x - b.x, a.y - b.y) - circles - less >= cutoff(k)) continue;
    if (!visit(k, outline_clearance(own.outlines[i], peer.region.outlines[j]) - less)) return false;
  }
  return true;
}

double SafetyFilter::gap(const Region& own, const std::vector<PeerRegion>& peers, double enough,
                         std::uint32_t* nearest) const {
  double best = kInf;
  for (const PeerRegion& peer : peers) {
    const bool go_on = scan(
        own, peer, [&](std::size_t) { return best; },
        [&](std::size_t, double g) {
          if (g >= best) return true;
          best = g;
          if (nearest) *nearest = peer.id;
          return best >= enough;  // a verdict is all that is asked
        });
    if (!go_on) break;
  }
  return best;
}

std::vector<std::vector<double>> SafetyFilter::profile(const Region& own,
                                                       const std::vector<PeerRegion>& peers) const {
  // Every time kept, capped at the clearance (no closer look when it is more).
  std::vector<std::vector<double>> out;
  for (const PeerRegion& peer : peers) {
    auto& gaps =
        out.emplace_back(std::max(own.poses.size(), peer.region.poses.size() - 1), p_.clearance_m);
    scan(
        own, peer, [&](std::size_t) { return p_.clearance_m; },
        [&](std::size_t k, double g) {
          gaps[k] = std::min(p_.clearance_m, g);
          return true;
        });
  }
  return out;
}

bool SafetyFilter::keeps(const Region& own, const std::vector<PeerRegion>& peers,
                         const std::vector<std::vector<double>>* floors,
                         std::uint32_t* nearest) const {
  for (std::size_t p = 0; p < peers.size(); ++p) {
    // Past the end of the brake's profile, the brake is at rest and so is its gap.
    const auto need = [&](std::size_t k) {
      if (!floors) return p_.clearance_m;
      const auto& f = (*floors)[p];
      return std::min(p_.clearance_m, f[std::min(k, f.size() - 1)]) - 1e-9;
    };
    if (!scan(own, peers[p], need, [&](std::size_t k, double g) { return g >= need(k); })) {
      if (nearest) *nearest = peers[p].id;
      return false;
    }
  }
  return true;
}

double SafetyFilter::gap_after(const control::RobotMeasurement& own,
                               const control::WheelTorqueCommand& torque,
                               std::span<const SafetyPeer> peers) const {
  const auto regions = peer_regions(own, peers);
  if (regions.empty()) return kInf;
  return gap(stopping_region(own, &torque, p_.brake_decel_mps2, p_.brake_yaw_decel_radps2), regions,
             -kInf, nullptr);
}

SafetyResult SafetyFilter::filter(const control::RobotMeasurement& own,
                                  const control::WheelTorqueCommand& nominal,
                                  std::span<const SafetyPeer> peers) const {
  SafetyResult out{nominal};
  if (!p_.enabled || !control::finite(own)) return out;
  const auto regions = peer_regions(own, peers);
  if (regions.empty()) return out;  // nobody within reach: the common case
  // A command is safe when its stopping region keeps the clearance from every peer's at every
  // time; or, where even braking leaves less (a push, a start that close, a margin the peers
  // did not use up), when it is no worse than braking, time by time. Braking alone would hold
  // a robot there for good, below the clearance whatever it does, while its peers stay put.
  const auto region = [&](const control::WheelTorqueCommand& tq) {
    return stopping_region(own, &tq, p_.brake_decel_mps2, p_.brake_yaw_decel_radps2);
  };
  if (keeps(region(nominal), regions, nullptr, &out.nearest_peer)) return out;  // bit for bit
  const control::WheelTorqueCommand braking = brake(own);
  const auto floors = profile(region(braking), regions);
  for (std::size_t p = 0; p < floors.size(); ++p)
    if (*std::min_element(floors[p].begin(), floors[p].end()) < p_.clearance_m) {
      out.fallback = true;
      out.nearest_peer = regions[p].id;
    }
  const auto* floor = out.fallback ? &floors : nullptr;
  const auto safe = [&](const control::WheelTorqueCommand& tq, std::uint32_t* nearest) {
    return keeps(region(tq), regions, floor, nearest);
  };
  if (out.fallback && safe(nominal, nullptr)) return out;  // unchanged, but below the clearance

  // The safe pair nearest the nominal one: the coarse grid in order of distance (the first
  // safe one is the nearest of the grid), then a pattern search toward the nominal pair.
  const double T = m_.max_torque_nm;
  std::vector<control::WheelTorqueCommand> grid;
  grid.reserve(kGrid * kGrid + 1);
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j)
      grid.push_back({-T + 2.0 * T * i / (kGrid - 1), -T + 2.0 * T * j / (kGrid - 1)});
  grid.push_back(braking);
  std::sort(grid.begin(), grid.end(), [&](const auto& a, const auto& b) {
    return distance(a, nominal) < distance(b, nominal);
  });
  // The safe set need not be convex: the pattern search starts from each safe grid pair within
  // one and a half grid steps of the nearest one (at most kStarts), and the best end wins.
  const double h0 = 2.0 * T / (kGrid - 1);
  std::vector<control::WheelTorqueCommand> starts;
  for (const auto& c : grid) {
    if (!starts.empty() && distance(c, nominal) > distance(starts.front(), nominal) + 1.5 * h0)
      break;
    if (safe(c, nullptr)) starts.push_back(c);
    if (starts.size() == kStarts) break;
  }
  out.filtered = true;
  if (starts.empty()) {  // only by rounding: the brake itself is in the grid
    out.fallback = true;
    out.torque = braking;
    out.change_nm = distance(out.torque, nominal);
    return out;
  }
  control::WheelTorqueCommand best = starts.front();
  for (const auto& start : starts) {
    control::WheelTorqueCommand here = start;
    double h = h0;
    for (int level = 0; level < kRefinements; ++level) {
      h *= 0.5;
      for (bool moved = true; moved;) {
        moved = false;
        const double d0 = distance(here, nominal);
        // The eight neighbours at this step, and the step straight toward the nominal pair.
        std::array<control::WheelTorqueCommand, 9> next;
        int n = 0;
        for (int i = -1; i <= 1; ++i)
          for (int j = -1; j <= 1; ++j)
            if (i || j) next[n++] = {here.left_nm + i * h, here.right_nm + j * h};
        if (d0 > 0) {
          const double s = std::min(h, d0) / d0;
          next[n++] = {here.left_nm + s * (nominal.left_nm - here.left_nm),
                       here.right_nm + s * (nominal.right_nm - here.right_nm)};
        }
        for (int c = 0; c < n; ++c) {
          const auto& q = next[c];
          if (std::abs(q.left_nm) > T || std::abs(q.right_nm) > T) continue;
          if (distance(q, nominal) < d0 && safe(q, nullptr)) {
            here = q;
            moved = true;
            break;
          }
        }
      }
    }
    if (distance(here, nominal) < distance(best, nominal)) best = here;
  }
  out.torque = best;
  out.change_nm = distance(best, nominal);
  safe(best, &out.nearest_peer);
  return out;
}

}  // namespace echelon::formation
