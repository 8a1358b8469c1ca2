#include "echelon/experiment/run.hpp"

#include "echelon/experiment/fleet.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace echelon::experiment {

control::RobotMeasurement measure(const sim::RobotModel& model, const sim::RobotState& s) {
  return {s.x0_m, s.y0_m, s.phi_rad, sim::forward_speed(model, s), sim::yaw_rate(model, s)};
}

bool desired_position(std::uint32_t robot, double t, const Plan* plan, std::uint32_t leader_id,
                      const control::ReferencePath* path, const StateLookup& states, double& x_d,
                      double& y_d) {
  // The plan's leader (a promoted follower after a failover) on the path, as late as it says.
  if (robot == (plan ? plan->leader_id : leader_id)) {
    if (!path) return false;
    const auto ref = leader_reference(*path, plan, t);
    x_d = ref.x_m, y_d = ref.y_m;
    return true;
  }
  if (!plan) return false;
  const Assignment* a = plan->find(robot);
  if (!a) return false;
  const control::RobotMeasurement* reference = states(a->reference_id);
  if (!reference) return false;
  const auto slot = control::slot_position(*reference, a->offset);
  x_d = slot.x_m, y_d = slot.y_m;
  return true;
}

std::vector<TrajectoryRow> run_in_process(const RunSpec& spec,
                                          const std::function<void(double)>& progress,
                                          const SwitchObserver& switched,
                                          const FleetObserver& events,
                                          const ArrivalObserver& arrived) {
  if (spec.robots.size() != spec.agents.size())
    throw std::invalid_argument("run: robots and agents differ in number");
  Fleet fleet(spec);
  const std::size_t n = fleet.size();
  std::vector<std::uint32_t> ids;
  for (const auto& r : spec.robots) ids.push_back(r.id);
  std::vector<RobotAgent> agents;
  std::vector<PeerView> views;
  for (const auto& a : spec.agents) {
    agents.emplace_back(a);
    views.emplace_back(a.id, ids, spec.network, spec.control_period_s);
  }

  // The recorder's truth (desired poses from the true states), not what any robot sees.
  std::vector<control::RobotMeasurement> measured(n);
  std::map<std::uint32_t, std::size_t> index;
  for (std::size_t i = 0; i < n; ++i) index[ids[i]] = i;
  const StateLookup truth = [&](std::uint32_t id) -> const control::RobotMeasurement* {
    const auto it = index.find(id);
    return it == index.end() ? nullptr : &measured[it->second];
  };

  const auto silent = [&](std::uint32_t id, double t) {
    for (const SilentAgent& s : spec.silent)
      if (s.robot == id && s.at(t)) return true;
    return false;
  };
  // Robot i's row of tick k: its true state, what it commanded, and where it should be (as the
  // recorder of a DDS run has it: the same bytes).
  const auto row_of = [&](std::size_t i, std::uint64_t k, double t, const Plan* plan,
                          const control::WheelTorqueCommand& torque, std::uint8_t status,
                          std::uint8_t safety, double safety_change_nm) {
    const sim::RobotState& s = fleet.world().state(i);
    TrajectoryRow row;
    row.tick = k;
    row.t_s = t;
    row.robot = ids[i];
    row.x_m = s.x0_m;
    row.y_m = s.y0_m;
    row.phi_rad = s.phi_rad;
    row.speed_mps = measured[i].speed_mps;
    row.yaw_rate_radps = measured[i].yaw_rate_radps;
    row.wl_radps = s.wl_radps;
    row.wr_radps = s.wr_radps;
    row.tau_l_nm = torque.left_nm;
    row.tau_r_nm = torque.right_nm;
    row.status = status;
    row.safety = safety;
    row.safety_change_nm = safety_change_nm;
    if (desired_position(row.robot, t, plan, spec.leader_id, spec.path.get(), truth, row.x_d_m,
                         row.y_d_m))
      row.error_m = std::hypot(row.x_d_m - row.x_m, row.y_d_m - row.y_m);
    return row;
  };
  const double period = spec.control_period_s;
  std::vector<TrajectoryRow> rows;
  rows.reserve((fleet.final_tick() + 1) * n);
  for (std::uint64_t k = 0; k <= fleet.final_tick(); ++k) {
    const double t = fleet.time(k);
    for (std::size_t i = 0; i < n; ++i) measured[i] = fleet.measurement(i);
    fleet.supervise(k);
    if (events)
      for (const auto& e : fleet.take_events()) events(e);
    const Plan* plan = fleet.plan_at(k);
    // The radio channel's arrivals of this tick, to their receivers (the DDS simulator sends
    // them in the world sample).
    for (const Arrival& a : fleet.arrivals())
      if (const auto it = index.find(a.to); it != index.end())
        views[it->second].deliver(a.from, a.tick, k);
    if (arrived && !fleet.arrivals().empty()) arrived(fleet.arrivals());
    for (std::size_t i = 0; i < n; ++i) {
      views[i].advance(k);
      if (silent(ids[i], t)) {  // a dead agent: no decision, no pose, no command
        rows.push_back(row_of(i, k, t, plan, {}, kNoCommandStatus, 0, 0));
        fleet.set_torque(i, std::optional<sim::WheelTorque>{});
        continue;
      }
      const Decision d = agents[i].decide(k, t, period, measured[i], views[i], plan);
      if (fleet.has_channel()) fleet.send(i);
      // Every sample goes to every view at once; the link model decides when each reads it.
      for (std::size_t j = 0; j < n; ++j)
        if (j != i) views[j].receive(d.pose);
      if (switched && plan && d.switched != Decision::Switch::kNone) switched(ids[i], *plan, t, d);
      rows.push_back(row_of(i, k, t, plan, d.torque, static_cast<std::uint8_t>(d.status),
                            static_cast<std::uint8_t>(d.safety), d.safety_change_nm));
      fleet.set_torque(i, d.torque);
    }
    if (k == fleet.final_tick()) break;
    fleet.step();
    if (progress && k % 500 == 0) progress(t);
  }
  return rows;
}

}  // namespace echelon::experiment
