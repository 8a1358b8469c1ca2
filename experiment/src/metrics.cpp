#include "echelon/experiment/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace echelon::experiment {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void keep_smaller(Closest& best, double d, const TrajectoryRow& a, const TrajectoryRow& b) {
  if (d < best.distance_m) best = {d, a.t_s, a.robot, b.robot};
}
}  // namespace

RunTally::RunTally(std::uint32_t leader_id, const MetricsOptions& options)
    : leader_id_(leader_id),
      o_(options),
      closest_{kInf, 0.0, 0, 0},
      contact_{kInf, 0.0, 0, 0},
      clearance_{kInf, 0.0, 0, 0} {}

void RunTally::pair(const TrajectoryRow& a, const TrajectoryRow& b) {
  keep_smaller(closest_, std::hypot(a.x_m - b.x_m, a.y_m - b.y_m), a, b);
  const double gap =
      footprint_clearance(o_.footprint, a.x_m, a.y_m, a.phi_rad, b.x_m, b.y_m, b.phi_rad);
  keep_smaller(contact_, gap, a, b);
  if (a.t_s >= o_.clearance_from_s) keep_smaller(clearance_, gap, a, b);
}

void RunTally::add(const TrajectoryRow& r) {
  if (rows_ == 0 || r.tick != last_tick_) {
    const std::uint64_t expect = rows_ == 0 ? 0 : last_tick_ + 1;
    if (r.tick > expect) {
      if (gaps_.size() < kGapsKept) gaps_.emplace_back(expect, r.tick - 1);
      ++gap_count_;
    }
    ++ticks_;
    tick_rows_.clear();
  }
  ++rows_;
  last_tick_ = r.tick;
  last_t_ = r.t_s;
  for (const TrajectoryRow& earlier : tick_rows_) pair(earlier, r);
  tick_rows_.push_back(r);

  Sums& s = robots_[r.robot];
  RobotMetrics& x = s.m;
  x.robot = r.robot;
  x.leader = r.robot == leader_id_;
  s.all += r.error_m * r.error_m;
  ++s.n_all;
  if (r.t_s >= o_.window_start_s) {
    s.after += r.error_m * r.error_m;
    ++s.n_after;
    x.max_error_after_m = std::max(x.max_error_after_m, r.error_m);
  }
  if (r.error_m > o_.settling_threshold_m) x.settling_time_s = r.t_s;
  x.final_error_m = r.error_m;
  // Rectangle rule over the control period: the commanded torque holds over [t_k, t_k+1].
  x.control_effort += (r.tau_l_nm * r.tau_l_nm + r.tau_r_nm * r.tau_r_nm) * o_.control_period_s;
  x.energy_j +=
      (std::abs(r.tau_l_nm * r.wl_radps) + std::abs(r.tau_r_nm * r.wr_radps)) * o_.control_period_s;
  // Its pose went on the air (the radio channel's "sent").
  if (r.status != kNoCommandStatus && on_air(o_.pose_every_ticks, r.robot, r.tick)) {
    auto& d = decided_[r.robot];
    ++d.first;
    d.second = r.tick;
  }
  // Status 255 is a row the recorder filled in for a robot whose torque never came: silent,
  // not braking.
  if (r.status == kNoCommandStatus)
    ++x.silent_ticks;
  else if (r.status != 0)
    ++x.braking_ticks;
  x.max_torque_nm = std::max({x.max_torque_nm, std::abs(r.tau_l_nm), std::abs(r.tau_r_nm)});
  if (r.safety != 0) {
    ++x.safety_filtered_ticks;
    if (r.safety == 2) ++x.safety_braking_ticks;
    x.max_safety_change_nm = std::max(x.max_safety_change_nm, r.safety_change_nm);
  }
}

void RunTally::add(const std::vector<Arrival>& arrivals) {
  for (const Arrival& a : arrivals) {
    ChannelLink& l = arrived_[{a.from, a.to}];
    const double ms = a.delay_us * 1e-3;
    ++l.delivered;
    l.delay_sum_ms += ms;
    l.delay_max_ms = std::max(l.delay_max_ms, ms);
  }
}

std::vector<ChannelLink> RunTally::channel_links() const {
  std::vector<ChannelLink> out;
  for (const auto& [from, f] : robots_)
    for (const auto& [to, t] : robots_) {
      if (from == to) continue;
      ChannelLink l;
      if (const auto it = arrived_.find({from, to}); it != arrived_.end()) l = it->second;
      l.from = from, l.to = to;
      if (const auto d = decided_.find(from); d != decided_.end())
        l.sent = d->second.first - (d->second.second == last_tick_ ? 1 : 0);
      out.push_back(l);
    }
  return out;
}

std::vector<RobotMetrics> RunTally::robots() const {
  std::vector<RobotMetrics> out;
  out.reserve(robots_.size());
  for (const auto& [id, s] : robots_) {
    RobotMetrics x = s.m;
    x.rms_error_m = std::sqrt(s.all / static_cast<double>(std::max<std::uint64_t>(1, s.n_all)));
    // A run that ended before the window has no error after it: NaN (null in metrics.json).
    x.rms_error_after_m = s.n_after ? std::sqrt(s.after / static_cast<double>(s.n_after)) : kNaN;
    if (!s.n_after) x.max_error_after_m = kNaN;
    out.push_back(x);
  }
  return out;
}

std::vector<RobotMetrics> compute_metrics(const std::vector<TrajectoryRow>& rows,
                                          std::uint32_t leader_id, const MetricsOptions& options) {
  RunTally tally(leader_id, options);
  for (const auto& r : rows) tally.add(r);
  return tally.robots();
}

Closest closest_approach(const std::vector<TrajectoryRow>& rows) {
  RunTally tally(0, MetricsOptions{});
  for (const auto& r : rows) tally.add(r);
  return tally.closest();
}

Closest smallest_clearance(const std::vector<TrajectoryRow>& rows, const Footprint& footprint,
                           double from_s) {
  MetricsOptions o;
  o.footprint = footprint;
  o.clearance_from_s = from_s;
  RunTally tally(0, o);
  for (const auto& r : rows) tally.add(r);
  return tally.clearance();
}

}  // namespace echelon::experiment
