#include "echelon/formation/transition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace echelon::formation {

namespace {

constexpr int kArcSamples = 129;

// Smoothstep ramp 3 tau^2 - 2 tau^3 (0 -> 1, zero slope at both ends; peak slope 1.5) and its
// integral tau^3 - tau^4 / 2 (1/2 at tau = 1).
double ramp(double tau) { return tau * tau * (3.0 - 2.0 * tau); }
double ramp_integral(double tau) { return tau * tau * tau * (1.0 - 0.5 * tau); }

// Quintic Hermite with zero second derivatives at both ends: c(u) from b (tangent m0) to p
// (tangent m1), and its derivative.
struct Hermite {
  double bx, by, m0x, m0y, m1x, m1y, px, py;
  void at(double u, double& x, double& y) const {
    const double u2 = u * u, u3 = u2 * u, u4 = u3 * u, u5 = u4 * u;
    const double h00 = 1.0 - 10.0 * u3 + 15.0 * u4 - 6.0 * u5, h01 = 1.0 - h00;
    const double h10 = u - 6.0 * u3 + 8.0 * u4 - 3.0 * u5;
    const double h11 = -4.0 * u3 + 7.0 * u4 - 3.0 * u5;
    x = h00 * bx + h10 * m0x + h11 * m1x + h01 * px;
    y = h00 * by + h10 * m0y + h11 * m1y + h01 * py;
  }
  void tangent(double u, double& x, double& y) const {
    const double u2 = u * u, u3 = u2 * u, u4 = u3 * u;
    const double d01 = 30.0 * u2 - 60.0 * u3 + 30.0 * u4;
    const double d10 = 1.0 - 18.0 * u2 + 32.0 * u3 - 15.0 * u4;
    const double d11 = -12.0 * u2 + 28.0 * u3 - 15.0 * u4;
    x = d01 * (px - bx) + d10 * m0x + d11 * m1x;
    y = d01 * (py - by) + d10 * m0y + d11 * m1y;
  }
};

// The reference robot moved on with constant speed and yaw rate for dt.
control::RobotMeasurement predict(const control::RobotMeasurement& r, double dt) {
  control::RobotMeasurement out = r;
  const double w = r.yaw_rate_radps, v = r.speed_mps;
  out.heading_rad = control::wrap_angle(r.heading_rad + w * dt);
  if (std::abs(w * dt) < 1e-9) {
    out.x_m += v * dt * std::cos(r.heading_rad);
    out.y_m += v * dt * std::sin(r.heading_rad);
  } else {
    out.x_m += v / w * (std::sin(r.heading_rad + w * dt) - std::sin(r.heading_rad));
    out.y_m -= v / w * (std::cos(r.heading_rad + w * dt) - std::cos(r.heading_rad));
  }
  return out;
}

// The leader at t from its state at t0: along its path when known, else at constant speed and
// yaw rate.
control::RobotMeasurement predict_leader(const control::RobotMeasurement& at_t0,
                                         const control::ReferencePath* path, double t0, double t) {
  if (!path) return predict(at_t0, t - t0);
  const control::PathSample s = path->sample(t);
  return {s.x_m, s.y_m, s.heading_rad, s.speed_mps, s.yaw_rate_radps};
}

// The duration of a turn on the spot by `turn` rad within the yaw rate and acceleration limits
// (smoothstep in heading: peak rate 1.5 turn / T, peak acceleration 6 turn / T^2).
double turn_time(double turn, const TransitionParams& params) {
  return std::max(1.5 * turn / params.max_yaw_rate_radps,
                  std::sqrt(6.0 * turn / params.max_yaw_accel_radps2));
}

control::VirtualFollower resting(double x, double y, double heading) {
  return {x, y, heading, 0.0, std::cos(heading), std::sin(heading)};
}

}  // namespace

const TransitionPath* Transition::find(std::uint32_t id) const {
  for (const auto& p : paths)
    if (p.id() == id) return &p;
  return nullptr;
}

std::optional<Transition::Stray> Transition::strayed(double t, const StateLookup& states,
                                                     double limit) const {
  std::optional<Stray> worst;
  for (const auto& p : paths) {
    if (p.kind() != TransitionPath::Kind::kPlanned || t >= p.end_s()) continue;
    const control::RobotMeasurement* actual = states(p.id());
    if (!actual) continue;
    const control::VirtualFollower target = p.at(t);
    const double e = std::hypot(actual->x_m - target.x_m, actual->y_m - target.y_m);
    if (e > limit && (!worst || e > worst->error_m)) worst = Stray{p.id(), e};
  }
  return worst;
}

control::RobotMeasurement TransitionPath::leader_at(double t) const {
  return predict_leader(leader0_, leader_path_.get(), t0_, t);
}

control::VirtualFollower TransitionPath::slot_at(double t) const {
  control::RobotMeasurement ref = leader_at(t);
  control::VirtualFollower vf = resting(ref.x_m, ref.y_m, ref.heading_rad);
  for (const auto& offset : chain_) {
    vf = control::virtual_follower(ref, offset, blend_speed_mps_);
    ref = {vf.x_m, vf.y_m, vf.heading_rad, vf.speed_mps, ref.yaw_rate_radps};
  }
  return vf;
}

void TransitionPath::hold(const TransitionParams& params) {
  // Brake to rest along the heading: the smoothstep's peak deceleration is 1.5 v0 / T.
  const double v0 = start_.speed_mps;
  brake_s_ = 1.5 * std::abs(v0) / params.brake_mps2;
  bx_ = start_.x_m + 0.5 * v0 * brake_s_ * std::cos(start_.heading_rad);
  by_ = start_.y_m + 0.5 * v0 * brake_s_ * std::sin(start_.heading_rad);
  pivot_s_ = 0.0;
  curve_heading_ = start_.heading_rad;
  holding_ = true;
  t_r_ = t_end_ = std::numeric_limits<double>::infinity();
}

bool TransitionPath::build(double t_r, const TransitionParams& params) {
  hold(params);
  holding_ = false;
  merge_s_ = params.merge_time_s;
  t_r_ = t_r;
  // The curve starts along the robot's heading (as hold() left it) or, when no curve from there
  // fits (a robot facing away from its slot), after a turn on the spot, along the slot's.
  if (!shape_curve(params)) {
    const double slot_heading = slot_at(t_r + 0.5 * merge_s_).heading_rad;
    const double turn = std::abs(control::wrap_angle(slot_heading - start_.heading_rad));
    if (turn < 1e-9) return false;  // the same curve again
    curve_heading_ = slot_heading;
    pivot_s_ = turn_time(turn, params);
    if (!shape_curve(params)) return false;
  }
  return t0_ + brake_s_ + pivot_s_ + curve_s_ <= t_r;
}

bool TransitionPath::shape_curve(const TransitionParams& params) {
  const double c0 = std::cos(curve_heading_), s0 = std::sin(curve_heading_);
  const double t_r = t_r_;
  merge_s_ = params.merge_time_s;
  t_end_ = t_r + merge_s_;
  end_speed_ = 0.0;
  control::VirtualFollower park = slot_at(t_r + 0.5 * merge_s_);
  const double c1 = park.cos_heading, s1 = park.sin_heading;
  // One curve turns the robot by up to about 105 deg; more needs the turn on the spot.
  if (c0 * c1 + s0 * s1 < -0.25) return false;
  direction_ = (park.x_m - bx_) * (c0 + c1) + (park.y_m - by_) * (s0 + s1) >= 0.0 ? 1 : -1;
  // Forward onto a slot moving forward: the curve ends on the slot at its speed. Backward, the
  // robot stops where the slot will pass and merges (it cannot reverse into a moving slot).
  if (const control::VirtualFollower slot = slot_at(t_r); direction_ > 0 && slot.speed_mps > 0.0) {
    park = slot;
    end_speed_ = slot.speed_mps;
    merge_s_ = 0.0;
    t_end_ = t_r;
  }
  px_ = park.x_m, py_ = park.y_m, park_heading_ = park.heading_rad;
  const double chord = std::hypot(px_ - bx_, py_ - by_);
  // No curve is shorter than its chord: too early a t_r needs no closer look.
  if (t0_ + brake_s_ + pivot_s_ + chord / params.max_speed_mps > t_r) return false;
  // The end tangents that make the curve quickest to drive.
  double best = std::numeric_limits<double>::infinity();
  for (double scale : {0.3, 0.5, 0.75, 1.0, 1.4}) {
    const double l = scale * chord * direction_;
    m0x_ = l * c0, m0y_ = l * s0, m1x_ = l * c1, m1y_ = l * s1;
    if (time_curve(params) && curve_s_ < best) best = curve_s_, best_scale_ = scale;
  }
  if (!std::isfinite(best)) return false;
  const double l = best_scale_ * chord * direction_;
  m0x_ = l * c0, m0y_ = l * s0, m1x_ = l * c1, m1y_ = l * s1;
  time_curve(params);
  return true;
}

bool TransitionPath::time_curve(const TransitionParams& params) {
  // Arc length, heading and the speed each sample allows (the yaw-rate cap where the curve
  // bends); a curve whose tangent vanishes has a cusp and is refused.
  const Hermite h{bx_, by_, m0x_, m0y_, m1x_, m1y_, px_, py_};
  arc_.assign(kArcSamples, 0.0);
  du_ds_.assign(kArcSamples, 0.0);
  speed_.assign(kArcSamples, params.max_speed_mps);
  time_.assign(kArcSamples, 0.0);
  const double chord = std::hypot(px_ - bx_, py_ - by_);
  const double du = 1.0 / (kArcSamples - 1);
  const auto rate = [&](double u) {  // |c'(u)|
    double tx, ty;
    h.tangent(u, tx, ty);
    return std::sqrt(tx * tx + ty * ty);
  };
  double last_tx = 0.0, last_ty = 0.0, last_r = 0.0;
  for (int i = 0; i < kArcSamples; ++i) {
    const double u = i * du;
    double tx, ty;
    h.tangent(u, tx, ty);
    const double r = std::sqrt(tx * tx + ty * ty);
    if (chord > 1e-6 && r < 0.05 * chord) return false;
    du_ds_[i] = r > 0.0 ? 1.0 / r : 0.0;
    if (i > 0) {
      // Simpson's rule on |c'|: the arc length to far better than the sampled curvature.
      const double ds = du / 6.0 * (last_r + 4.0 * rate(u - 0.5 * du) + r);
      arc_[i] = arc_[i - 1] + ds;
      // The turn between the two samples' tangents caps the speed by the yaw-rate limit.
      const double turn =
          std::atan2(std::abs(last_tx * ty - last_ty * tx), last_tx * tx + last_ty * ty);
      if (ds > 1e-9) {
        const double v = params.max_yaw_rate_radps * ds / std::max(1e-9, turn);
        speed_[i] = std::min(speed_[i], v);
        speed_[i - 1] = std::min(speed_[i - 1], v);
      }
    }
    last_tx = tx, last_ty = ty, last_r = r;
  }
  length_m_ = arc_.back();
  // From rest to the end speed within the acceleration limit: forward, then backward pass.
  const double a = params.max_accel_mps2;
  speed_.front() = 0.0;
  for (int i = 1; i < kArcSamples; ++i)
    speed_[i] = std::min(
        speed_[i], std::sqrt(speed_[i - 1] * speed_[i - 1] + 2.0 * a * (arc_[i] - arc_[i - 1])));
  if (speed_.back() < end_speed_) return false;
  speed_.back() = end_speed_;
  for (int i = kArcSamples - 2; i >= 0; --i)
    speed_[i] = std::min(
        speed_[i], std::sqrt(speed_[i + 1] * speed_[i + 1] + 2.0 * a * (arc_[i + 1] - arc_[i])));
  for (int i = 1; i < kArcSamples; ++i) {
    const double vs = speed_[i - 1] + speed_[i];
    time_[i] = time_[i - 1] + (vs > 0.0 ? 2.0 * (arc_[i] - arc_[i - 1]) / vs : 0.0);
  }
  curve_s_ = time_.back();
  return true;
}

control::VirtualFollower TransitionPath::on_curve(double t) const {
  // The sample interval of time t; constant acceleration within it.
  const auto it = std::upper_bound(time_.begin(), time_.end(), t);
  const std::size_t i =
      std::clamp<std::size_t>(static_cast<std::size_t>(it - time_.begin()), 1, time_.size() - 1) -
      1;
  const double ds = arc_[i + 1] - arc_[i];
  const double acc =
      ds > 0.0 ? (speed_[i + 1] * speed_[i + 1] - speed_[i] * speed_[i]) / (2.0 * ds) : 0.0;
  const double tau = std::clamp(t - time_[i], 0.0, time_[i + 1] - time_[i]);
  const double s = std::min(ds, speed_[i] * tau + 0.5 * acc * tau * tau);
  const double v = speed_[i] + acc * tau;
  // u(s) within the interval: cubic Hermite on the samples' u and du/ds = 1 / |c'(u)|, so the
  // point moves along the curve at the speed law's rate (to fourth order, no kinks).
  const double x = ds > 0.0 ? s / ds : 0.0, x2 = x * x, x3 = x2 * x;
  const double u = ((2 * x3 - 3 * x2 + 1) * static_cast<double>(i) +
                    (-2 * x3 + 3 * x2) * static_cast<double>(i + 1)) /
                       (kArcSamples - 1) +
                   ds * ((x3 - 2 * x2 + x) * du_ds_[i] + (x3 - x2) * du_ds_[i + 1]);
  const Hermite h{bx_, by_, m0x_, m0y_, m1x_, m1y_, px_, py_};
  double px, py, tx, ty;
  h.at(u, px, py);
  h.tangent(u, tx, ty);
  if (std::hypot(tx, ty) < 1e-12) return resting(px, py, park_heading_);
  control::VirtualFollower out = resting(px, py, std::atan2(direction_ * ty, direction_ * tx));
  out.speed_mps = direction_ * v;
  return out;
}

control::VirtualFollower TransitionPath::at(double t) const {
  if (kind_ == Kind::kLive || t >= t_end_) return slot_at(t);  // also for a curve ending on it
  const double since = std::max(0.0, t - t0_);
  if (since < brake_s_) {
    const double tau = since / brake_s_;
    const double v0 = start_.speed_mps;
    const double s = v0 * brake_s_ * (tau - ramp_integral(tau));
    control::VirtualFollower out =
        resting(start_.x_m + s * std::cos(start_.heading_rad),
                start_.y_m + s * std::sin(start_.heading_rad), start_.heading_rad);
    out.speed_mps = v0 * (1.0 - ramp(tau));
    return out;
  }
  if (holding_) return resting(bx_, by_, start_.heading_rad);
  // At rest where the brake ended until the turn on the spot and the curve start (their share
  // of the slack), then the turn, the curve, and at rest at its end until t_r.
  const double share = end_speed_ > 0.0 ? 1.0 : start_share_;  // ending on the slot: in time
  const double ready = t0_ + brake_s_;
  const double turn_start = ready + share * (t_r_ - ready - pivot_s_ - curve_s_);
  const double curve_start = turn_start + pivot_s_;
  if (t < turn_start) return resting(bx_, by_, start_.heading_rad);
  if (t < curve_start) {
    const double tau = (t - turn_start) / pivot_s_;
    return resting(
        bx_, by_,
        start_.heading_rad + control::wrap_angle(curve_heading_ - start_.heading_rad) * ramp(tau));
  }
  if (t < curve_start + curve_s_) return on_curve(t - curve_start);
  if (t < t_r_) return resting(px_, py_, park_heading_);
  // Merge: the slot's own path in warped time w(t), from its place at t_r + merge/2 (where
  // the robot waits) with zero speed to the slot itself at t_r + merge with its speed.
  const double tau = (t - t_r_) / merge_s_;
  control::VirtualFollower out = slot_at(t_r_ + merge_s_ * (0.5 + ramp_integral(tau)));
  out.speed_mps *= ramp(tau);
  return out;
}

TransitionPath::Motion TransitionPath::motion_at(double t, double h) const {
  const control::VirtualFollower a = at(t - h), b = at(t), c = at(t + h);
  const double ab = control::wrap_angle(b.heading_rad - a.heading_rad);
  const double bc = control::wrap_angle(c.heading_rad - b.heading_rad);
  return {b, (ab + bc) / (2.0 * h), (c.speed_mps - a.speed_mps) / (2.0 * h), (bc - ab) / (h * h)};
}

namespace detail {

// The joint search behind plan_transition: every follower's path, everyone's poses sampled
// every check_step_s from t0 (a follower's once its path is fixed), and the gap each pair must
// keep. Index n is the leader, predicted.
class TransitionSearch {
 public:
  TransitionSearch(const Plan& plan, double t0, const control::RobotMeasurement& leader,
                   std::shared_ptr<const control::ReferencePath> leader_path,
                   const StateLookup& states, const TransitionParams& params, double blend)
      : t0_(t0),
        leader_(leader),
        leader_path_(std::move(leader_path)),
        params_(params),
        steps_(static_cast<std::size_t>((params.horizon_s + params.merge_time_s) /
                                        params.check_step_s) +
               2),
        grid_(static_cast<std::size_t>(params.horizon_s / params.grid_s + 1e-9)),
        reach_(std::hypot(params.footprint.length_m, params.footprint.width_m)) {
    for (const Assignment& a : plan.assignments)
      if (const control::RobotMeasurement* own = states(a.follower_id))
        if (auto p = start_path(plan, a, *own, blend)) paths_.push_back(std::move(*p));
    n_ = paths_.size();
    poses_.resize(n_ + 1);
    built_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      if (paths_[i].kind_ == TransitionPath::Kind::kPlanned) {
        planned_.push_back(i);
        paths_[i].hold(params_);
      } else {
        sample(i);
      }
    }
    sample(n_);
    needed_.assign((n_ + 1) * (n_ + 1), 0.0);
    for (std::size_t i = 0; i <= n_; ++i)
      for (std::size_t j = 0; j <= n_; ++j)
        if (i != j) needed_[i * (n_ + 1) + j] = pair_clearance(i, j);
  }

  // Prioritised planning: the followers one after the other, each at its earliest re-forming
  // time that keeps clear of the leader and of those planned before it (each pair is checked
  // when the later of the two is planned). Small formations try every order and the earliest
  // end wins; larger ones start with the farthest to go and, while an order fails, move the
  // follower that found no path to the front (up to one retry per follower).
  std::optional<Transition> run() {
    std::vector<std::size_t> order = planned_;
    const bool every_order = planned_.size() <= 4;
    if (!every_order) {
      // The farthest to go first: the others fit around the hardest path more easily.
      std::stable_sort(order.begin(), order.end(),
                       [&](std::size_t a, std::size_t b) { return to_go(a) > to_go(b); });
    }
    std::optional<std::vector<TransitionPath>> best;
    double best_end = std::numeric_limits<double>::infinity();
    std::size_t retries = planned_.size();
    for (bool more = true; more;) {
      fixed_.assign(n_ + 1, false);
      fixed_[n_] = true;
      for (std::size_t i = 0; i < n_; ++i)
        fixed_[i] = paths_[i].kind_ == TransitionPath::Kind::kLive;
      double end = t0_;
      std::optional<std::size_t> failed;
      for (std::size_t i : order) {
        if (!plan_one(i, end, best_end)) {
          failed = i;
          break;
        }
        end = std::max(end, paths_[i].t_end_);
      }
      if (!failed && end < best_end) best_end = end, best = paths_;
      if (every_order) {
        more = std::next_permutation(order.begin(), order.end());
      } else {
        more = failed && retries-- > 0 && *failed != order.front();
        if (more) {
          const auto at = std::find(order.begin(), order.end(), *failed);
          std::rotate(order.begin(), at, at + 1);
        }
      }
    }
    if (!best) return std::nullopt;
    Transition out;
    out.t0_s = t0_;
    out.end_s = best_end;
    out.clearance_m = params_.clearance_m;
    out.paths = std::move(*best);
    return out;
  }

 private:
  // Follower a's path before any planning: where it starts, and the offsets from the leader
  // down to its slot (a chain's predecessors first). None for a slot that does not hang on the
  // leader (a robot outside the plan, a cycle).
  std::optional<TransitionPath> start_path(const Plan& plan, const Assignment& a,
                                           const control::RobotMeasurement& own, double blend) {
    TransitionPath p;
    p.id_ = a.follower_id;
    p.leader0_ = leader_;
    p.leader_path_ = leader_path_;
    p.t0_ = t0_;
    p.blend_speed_mps_ = blend;
    p.start_ = own;
    bool on_leader = false;
    for (const Assignment* up = &a; up && p.chain_.size() <= plan.assignments.size();
         up = plan.find(up->reference_id)) {
      p.chain_.insert(p.chain_.begin(), up->offset);
      if (up->reference_id == plan.leader_id) {
        on_leader = true;
        break;
      }
    }
    if (!on_leader) return std::nullopt;
    const control::VirtualFollower slot = p.slot_at(t0_);
    // On its slot by place and by heading: close but facing away, live station keeping swings
    // it out across its neighbours (issue 14: 0.12 m off, facing 132 degrees away, it touched).
    const bool close = std::hypot(slot.x_m - own.x_m, slot.y_m - own.y_m) < params_.at_slot_m;
    const bool aligned = std::abs(control::wrap_angle(own.heading_rad - slot.heading_rad)) <
                         params_.at_slot_heading_rad;
    p.kind_ = close && aligned ? TransitionPath::Kind::kLive : TransitionPath::Kind::kPlanned;
    return p;
  }

  double time_of(std::size_t k) const {
    return t0_ + static_cast<double>(k) * params_.check_step_s;
  }

  control::VirtualFollower leader_at(double t) const {
    const control::RobotMeasurement l = predict_leader(leader_, leader_path_.get(), t0_, t);
    return resting(l.x_m, l.y_m, l.heading_rad);
  }

  void sample(std::size_t i) {
    poses_[i].resize(steps_);
    for (std::size_t k = 0; k < steps_; ++k)
      poses_[i][k] = i < n_ ? paths_[i].at(time_of(k)) : leader_at(time_of(k));
  }

  double to_go(std::size_t i) const {
    const control::VirtualFollower slot = paths_[i].slot_at(t0_);
    return std::hypot(slot.x_m - paths_[i].start_.x_m, slot.y_m - paths_[i].start_.y_m);
  }

  // The gap between two outlines, or `enough` when their circumscribed circles are that far
  // apart (no closer look needed).
  double gap(const control::VirtualFollower& a, const control::VirtualFollower& b,
             double enough) const {
    if (std::hypot(a.x_m - b.x_m, a.y_m - b.y_m) > reach_ + enough) return enough;
    return footprint_clearance(params_.footprint, a.x_m, a.y_m, a.heading_rad, b.x_m, b.y_m,
                               b.heading_rad);
  }

  // What pair (i, j) must keep: the planned clearance, or what it has at the start or will have
  // in the new formation when that is less (the transition must not be what brings them closer).
  double pair_clearance(std::size_t i, std::size_t j) const {
    const double settled = t0_ + params_.horizon_s + params_.merge_time_s + 1.0;
    const auto final_pose = [&](std::size_t k) {
      return k < n_ ? paths_[k].slot_at(settled) : leader_at(settled);
    };
    const auto start_pose = [&](std::size_t k) {
      return k < n_ ? paths_[k].at(t0_) : poses_[n_][0];
    };
    const double c = params_.clearance_m;
    return std::min(
               {c, gap(final_pose(i), final_pose(j), c), gap(start_pose(i), start_pose(j), c)}) -
           1e-6;
  }

  // Follower i's path for re-forming at grid point g, built once for every order.
  const TransitionPath& built(std::size_t i, std::size_t g) {
    auto& cache = built_[i];
    if (cache.empty()) cache.resize(grid_ + 1);
    if (!cache[g]) {
      TransitionPath p = paths_[i];
      // An unbuildable time is remembered as a holding path.
      if (!p.build(t0_ + static_cast<double>(g) * params_.grid_s, params_)) p.hold(params_);
      cache[g] = std::move(p);
    }
    return *cache[g];
  }

  // Whether p keeps clear of every fixed robot from t0 to `until`.
  bool clear(std::size_t i, const TransitionPath& p, double until) const {
    for (std::size_t k = 0; k < steps_ && time_of(k) <= until; ++k) {
      const control::VirtualFollower own = p.at(time_of(k));
      for (std::size_t j = 0; j <= n_; ++j)
        if (j != i && fixed_[j] &&
            gap(own, poses_[j][k], needed_[i * (n_ + 1) + j]) < needed_[i * (n_ + 1) + j])
          return false;
    }
    return true;
  }

  // Follower i at its earliest re-forming time (before best_end) that keeps clear of the fixed
  // robots, its curve starting just in time, at once or half-way between; fixes it then.
  bool plan_one(std::size_t i, double end, double best_end) {
    constexpr double kShares[] = {1.0, 0.0, 0.5};  // of the slack before the curve starts
    for (std::size_t g = 1; g <= grid_; ++g) {
      if (t0_ + static_cast<double>(g) * params_.grid_s >= best_end) return false;
      const TransitionPath& candidate = built(i, g);
      if (candidate.holding_) continue;
      TransitionPath p = candidate;
      for (double share : kShares) {
        if (p.end_speed_ > 0.0 && share != 1.0) break;  // ends on the slot: just in time only
        p.start_share_ = share;
        if (clear(i, p, std::max(end, p.t_end_))) {
          paths_[i] = std::move(p);
          sample(i);
          fixed_[i] = true;
          return true;
        }
      }
    }
    return false;
  }

  const double t0_;
  const control::RobotMeasurement leader_;
  const std::shared_ptr<const control::ReferencePath> leader_path_;
  const TransitionParams& params_;
  const std::size_t steps_, grid_;
  const double reach_;  // the diagonal of an outline: two circumscribed circles' radii
  std::size_t n_ = 0;
  std::vector<TransitionPath> paths_;
  std::vector<std::size_t> planned_;
  std::vector<std::vector<control::VirtualFollower>> poses_;
  std::vector<double> needed_;
  std::vector<std::vector<std::optional<TransitionPath>>> built_;
  std::vector<bool> fixed_;
};

}  // namespace detail

std::optional<Transition> plan_transition(
    const Plan& plan, double t0, const StateLookup& states, const TransitionParams& params,
    double heading_blend_speed_mps, std::shared_ptr<const control::ReferencePath> leader_path) {
  const control::RobotMeasurement* leader = states(plan.leader_id);
  if (!leader) return std::nullopt;
  // The scenario's clearance first, then smaller ones: a path that keeps 0.1 m is still a path
  // that was checked, where the pursuit fallback is not (seeds where none fit at 0.45 m touched).
  constexpr int kSteps = 3;
  const double from = params.clearance_m;
  const double to = std::min(params.min_clearance_m, from);
  for (int k = 0; k <= kSteps; ++k) {
    TransitionParams p = params;
    p.clearance_m = from - (from - to) * k / kSteps;
    if (k > 0 && p.clearance_m == from) break;  // nothing smaller to try
    if (auto t = detail::TransitionSearch(plan, t0, *leader, leader_path, states, p,
                                          heading_blend_speed_mps)
                     .run())
      return t;
  }
  return std::nullopt;
}

}  // namespace echelon::formation
