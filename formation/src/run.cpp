#include "echelon/formation/run.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace echelon::formation {

control::RobotMeasurement measure(const sim::RobotModel& model, const sim::RobotState& s) {
  return {s.x0_m, s.y0_m, s.phi_rad, sim::forward_speed(model, s), sim::yaw_rate(model, s)};
}

bool desired_position(std::uint32_t robot, double t, const Plan* plan, std::uint32_t leader_id,
                      const control::ReferencePath* path, const StateLookup& states,
                      double& x_d, double& y_d) {
  if (robot == leader_id) {
    if (!path) return false;
    const auto ref = path->sample(t);
    x_d = ref.x_m, y_d = ref.y_m;
    return true;
  }
  if (!plan) return false;
  const Assignment* a = plan->find(robot);
  if (!a) return false;
  const control::RobotMeasurement* reference = states(a->reference_id);
  if (!reference) return false;
  const auto vf = control::virtual_follower(*reference, a->offset, 0.05);
  x_d = vf.x_m, y_d = vf.y_m;
  return true;
}

std::vector<TrajectoryRow> run_in_process(const RunSpec& spec,
                                          const std::function<void(double)>& progress) {
  if (spec.robots.size() != spec.agents.size())
    throw std::invalid_argument("run: robots and agents differ in number");
  const std::size_t n = spec.robots.size();
  std::vector<sim::RobotModel> models;
  std::vector<sim::RobotState> initial;
  for (const auto& r : spec.robots) {
    models.push_back(r.model);
    initial.push_back(r.initial);
  }
  sim::World world(models, initial, sim::InputMode::kTorque, spec.torque_profile);
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& d : spec.robots[i].disturbances) world.add_disturbance(i, d);
  std::vector<RobotAgent> agents;
  for (const auto& a : spec.agents) agents.emplace_back(a);

  std::vector<control::RobotMeasurement> measured(n);
  std::map<std::uint32_t, std::size_t> index;
  for (std::size_t i = 0; i < n; ++i) index[spec.robots[i].id] = i;
  const StateLookup lookup = [&](std::uint32_t id) -> const control::RobotMeasurement* {
    const auto it = index.find(id);
    return it == index.end() ? nullptr : &measured[it->second];
  };

  const double period = spec.control_period_s;
  const double h = period / spec.physics_substeps;
  const auto ticks = static_cast<std::uint64_t>(std::llround(spec.duration_s / period));
  std::vector<TrajectoryRow> rows;
  rows.reserve((ticks + 1) * n);
  for (std::uint64_t k = 0; k <= ticks; ++k) {
    const double t = static_cast<double>(k) * period;
    for (std::size_t i = 0; i < n; ++i) measured[i] = measure(models[i], world.state(i));
    const Plan* plan = plan_at(spec.plans, t);
    for (std::size_t i = 0; i < n; ++i) {
      const Decision d = agents[i].decide(t, period, measured[i], lookup, plan);
      const sim::RobotState& s = world.state(i);
      TrajectoryRow row{k, t, spec.robots[i].id, s.x0_m, s.y0_m, s.phi_rad,
                        measured[i].speed_mps, measured[i].yaw_rate_radps, s.wl_radps,
                        s.wr_radps, 0, 0, 0, d.torque.left_nm, d.torque.right_nm,
                        static_cast<std::uint8_t>(d.status)};
      if (desired_position(row.robot, t, plan, spec.leader_id, spec.path.get(), lookup, row.x_d_m,
                           row.y_d_m))
        row.error_m = std::hypot(row.x_d_m - row.x_m, row.y_d_m - row.y_m);
      rows.push_back(row);
      world.set_torque(i, {d.torque.left_nm, d.torque.right_nm});
    }
    if (k == ticks) break;
    for (int j = 0; j < spec.physics_substeps; ++j) world.step(h);
    if (progress && k % 500 == 0) progress(t);
  }
  return rows;
}

std::vector<RobotMetrics> compute_metrics(const std::vector<TrajectoryRow>& rows,
                                          std::uint32_t leader_id, const MetricsOptions& o) {
  std::map<std::uint32_t, RobotMetrics> m;
  std::map<std::uint32_t, std::pair<double, int>> all, after;
  for (const TrajectoryRow& r : rows) {
    RobotMetrics& x = m[r.robot];
    x.robot = r.robot;
    x.leader = r.robot == leader_id;
    all[r.robot].first += r.error_m * r.error_m;
    ++all[r.robot].second;
    if (r.t_s >= o.window_start_s) {
      after[r.robot].first += r.error_m * r.error_m;
      ++after[r.robot].second;
      x.max_error_after_m = std::max(x.max_error_after_m, r.error_m);
    }
    if (r.error_m > o.settling_threshold_m) x.settling_time_s = r.t_s;
    x.final_error_m = r.error_m;
    // Rectangle rule over the control period: the commanded torque holds over [t_k, t_k+1].
    x.control_effort += (r.tau_l_nm * r.tau_l_nm + r.tau_r_nm * r.tau_r_nm) * o.control_period_s;
    x.energy_j += (std::abs(r.tau_l_nm * r.wl_radps) + std::abs(r.tau_r_nm * r.wr_radps)) *
                  o.control_period_s;
    if (r.status != 0) ++x.braking_ticks;
    x.max_torque_nm = std::max({x.max_torque_nm, std::abs(r.tau_l_nm), std::abs(r.tau_r_nm)});
  }
  std::vector<RobotMetrics> out;
  for (auto& [id, x] : m) {
    x.rms_error_m = std::sqrt(all[id].first / std::max(1, all[id].second));
    x.rms_error_after_m = std::sqrt(after[id].first / std::max(1, after[id].second));
    out.push_back(x);
  }
  return out;
}

namespace {

// The smallest `distance` between two robots' rows of the same tick.
template <class Distance>
Closest smallest(const std::vector<TrajectoryRow>& rows, double from_s, Distance distance) {
  Closest best{std::numeric_limits<double>::infinity(), 0.0, 0, 0};
  std::size_t i = 0;
  while (i < rows.size()) {
    std::size_t j = i;
    while (j < rows.size() && rows[j].tick == rows[i].tick) ++j;
    if (rows[i].t_s >= from_s)
      for (std::size_t a = i; a < j; ++a)
        for (std::size_t b = a + 1; b < j; ++b) {
          const double d = distance(rows[a], rows[b]);
          if (d < best.distance_m) best = {d, rows[a].t_s, rows[a].robot, rows[b].robot};
        }
    i = j;
  }
  return best;
}

struct Point {
  double x, y;
};

std::array<Point, 4> corners(const Footprint& f, double x, double y, double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  const double hl = 0.5 * f.length_m, hw = 0.5 * f.width_m;
  std::array<Point, 4> out;
  const double sx[] = {hl, -hl, -hl, hl}, sy[] = {hw, hw, -hw, -hw};  // counter-clockwise
  for (int k = 0; k < 4; ++k) out[k] = {x + c * sx[k] - s * sy[k], y + s * sx[k] + c * sy[k]};
  return out;
}

double point_segment(Point p, Point a, Point b) {
  const double ux = b.x - a.x, uy = b.y - a.y;
  const double u = std::clamp(((p.x - a.x) * ux + (p.y - a.y) * uy) / (ux * ux + uy * uy), 0.0, 1.0);
  return std::hypot(p.x - a.x - u * ux, p.y - a.y - u * uy);
}

// Whether an edge of `a` separates the two convex outlines (separating axis theorem).
bool separated_by_edge_of(const std::array<Point, 4>& a, const std::array<Point, 4>& b) {
  for (int k = 0; k < 4; ++k) {
    const Point p = a[k], q = a[(k + 1) % 4];
    const double nx = q.y - p.y, ny = p.x - q.x;  // outward normal of a counter-clockwise edge
    bool all_outside = true;
    for (const Point& v : b) all_outside = all_outside && (v.x - p.x) * nx + (v.y - p.y) * ny > 0.0;
    if (all_outside) return true;
  }
  return false;
}

}  // namespace

double footprint_clearance(const Footprint& f, double xa, double ya, double phia, double xb,
                           double yb, double phib) {
  const auto a = corners(f, xa, ya, phia), b = corners(f, xb, yb, phib);
  if (!separated_by_edge_of(a, b) && !separated_by_edge_of(b, a)) return 0.0;
  // Apart: the gap between two convex polygons is reached at a vertex of one of them.
  double gap = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k)
    for (int e = 0; e < 4; ++e) {
      gap = std::min(gap, point_segment(a[k], b[e], b[(e + 1) % 4]));
      gap = std::min(gap, point_segment(b[k], a[e], a[(e + 1) % 4]));
    }
  return gap;
}

Closest closest_approach(const std::vector<TrajectoryRow>& rows, double from_s) {
  return smallest(rows, from_s, [](const TrajectoryRow& a, const TrajectoryRow& b) {
    return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m);
  });
}

Closest smallest_clearance(const std::vector<TrajectoryRow>& rows, const Footprint& footprint,
                           double from_s) {
  return smallest(rows, from_s, [&](const TrajectoryRow& a, const TrajectoryRow& b) {
    return footprint_clearance(footprint, a.x_m, a.y_m, a.phi_rad, b.x_m, b.y_m, b.phi_rad);
  });
}

}  // namespace echelon::formation
