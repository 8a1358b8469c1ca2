// echelon robot --id N: one robot's agent. Its role and reference robot come from the formation
// plan in force; a leader tracks the scenario's path, a follower runs its controller on its own
// state and its reference robot's. Missing or stale data brakes the robot and is reported.
#include <sys/resource.h>

#include <chrono>
#include <map>
#include <thread>

#include "echelon.h"
#include "echelonPubSubTypes.h"
#include "echelon/common/convert.hpp"
#include "echelon/common/dds.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/common/service.hpp"

namespace echelon::service {

namespace {
using Clock = std::chrono::steady_clock;

// Waits until the plans of the scenario's schedule have arrived (they are published by the
// manager, reliable and transient local), so that every tick sees the same plans.
bool wait_for_plans(dds::Inbox<msg::FormationPlan>& inbox, std::vector<formation::Plan>& plans,
                    std::size_t expected, std::chrono::milliseconds timeout) {
  std::vector<dds::Inbox<msg::FormationPlan>::Item> items;
  const auto end = Clock::now() + timeout;
  while (plans.size() < expected && Clock::now() < end && !dds::g_stop) {
    inbox.drain(items, std::chrono::milliseconds(20));
    for (auto& it : items) plans.push_back(convert::from_msg(it.data));
    items.clear();
  }
  return plans.size() >= expected;
}
}  // namespace

int run_robot(const Options& o) {
  const Scenario sc = load_scenario(o.scenario);
  const formation::AgentSpec* spec = nullptr;
  std::string ids;
  for (const auto& a : sc.run.agents) {
    ids += (ids.empty() ? "" : ", ") + std::to_string(a.id);
    if (a.id == o.robot_id) spec = &a;
  }
  if (!spec)
    throw InputError("robot " + std::to_string(o.robot_id) + " is not in " + o.scenario +
                     " (robots: " + ids + ")");
  formation::RobotAgent agent(*spec);
  const bool lockstep = sc.mode == TimingMode::kLockstep;

  // Inboxes outlive the participant: its listeners may run until it is deleted.
  dds::Inbox<msg::RobotState> states;
  dds::Inbox<msg::FormationPlan> plan_inbox;
  dds::Participant p(o.domain, dds::profiles_file(o.qos),
                     "echelon.robot." + std::to_string(o.robot_id));
  const auto topics = dds::make_topics(p);
  p.reader(topics.state, lockstep ? "echelon.state.lockstep" : "echelon.state.realtime", &states);
  p.reader(topics.plan, "echelon.plan", &plan_inbox);
  auto* writer = p.writer(topics.torque, "echelon.torque");

  std::vector<formation::Plan> plans;
  const auto timeout = std::chrono::milliseconds(static_cast<int>(o.startup_timeout_s * 1000));
  // Torques are volatile: the simulator and the recorder must listen before the first one.
  if (!dds::Participant::wait_for_readers(writer, o.torque_readers, timeout)) {
    log::error("robot {}: {} torque readers (simulator, recorder) did not appear within {} s",
               o.robot_id, o.torque_readers, o.startup_timeout_s);
    return 1;
  }
  if (!wait_for_plans(plan_inbox, plans, sc.run.plans.size(), timeout)) {
    log::error("robot {}: the formation plans did not arrive within {} s (is the manager up?)",
               o.robot_id, o.startup_timeout_s);
    return 1;
  }

  const double period = sc.run.control_period_s;
  const auto final_tick = static_cast<std::uint64_t>(std::llround(sc.run.duration_s / period));
  const double max_age_s = spec->follower.max_reference_age_s;
  std::map<std::uint32_t, msg::RobotState> latest;
  std::map<std::uint32_t, control::RobotMeasurement> measured;
  std::vector<dds::Inbox<msg::RobotState>::Item> items;
  std::vector<dds::Inbox<msg::FormationPlan>::Item> plan_items;
  std::int64_t done = -1;
  auto waiting_since = Clock::now();
  std::uint64_t braking = 0;

  bool sim_seen = false;
  while (!dds::g_stop && done < static_cast<std::int64_t>(final_tick)) {
    // The simulator is gone (in real time the last states may have been dropped): done.
    if (states.matched() > 0) sim_seen = true;
    if (sim_seen && states.matched() == 0) break;
    states.drain(items, std::chrono::milliseconds(50));
    for (auto& it : items) {
      auto& slot = latest[it.data.robot_id()];  // a new slot has tick 0: any sample replaces it
      if (it.data.tick() >= slot.tick()) slot = it.data;
    }
    items.clear();
    plan_inbox.drain(plan_items, std::chrono::microseconds(0));
    for (auto& it : plan_items) plans.push_back(convert::from_msg(it.data));
    plan_items.clear();

    const auto own = latest.find(o.robot_id);
    if (own == latest.end() || static_cast<std::int64_t>(own->second.tick()) <= done) continue;
    const std::uint64_t k = own->second.tick();
    const double t = own->second.t();
    const formation::Plan* plan = formation::plan_at(plans, t);
    // Lockstep: wait for the reference robot's state of the same tick (it was published in
    // the same burst); real time: take the newest, if it is not too old.
    std::uint32_t reference = UINT32_MAX;
    if (plan && plan->leader_id != o.robot_id)
      if (const auto* a = plan->find(o.robot_id)) reference = a->reference_id;
    if (reference != UINT32_MAX && lockstep) {
      const auto r = latest.find(reference);
      const bool ready = r != latest.end() && r->second.tick() == k;
      if (!ready && Clock::now() - waiting_since < std::chrono::seconds(2)) continue;
    }
    measured.clear();
    for (const auto& [id, m] : latest) {
      const bool current = lockstep ? m.tick() == k : t - m.t() <= max_age_s;
      if (current) measured[id] = convert::to_measurement(m);
    }
    const formation::StateLookup lookup = [&](std::uint32_t id) -> const control::RobotMeasurement* {
      const auto it = measured.find(id);
      return it == measured.end() ? nullptr : &it->second;
    };
    const formation::Decision d =
        agent.decide(t, period, convert::to_measurement(own->second), lookup, plan);
    msg::WheelTorque out;
    out.robot_id(o.robot_id);
    out.tick(k);
    out.tau_l(d.torque.left_nm);
    out.tau_r(d.torque.right_nm);
    out.status(static_cast<std::uint8_t>(d.status));
    out.role(static_cast<std::uint8_t>(d.role));
    out.reference_id(d.reference_id);
    out.plan_epoch(plan ? plan->epoch : 0);
    out.error(d.error_m);
    writer->write(&out);
    if (d.status != control::CommandStatus::kOk && braking++ % 250 == 0)
      log::warn("robot {}: {} at t = {:.2f} s", o.robot_id, control::to_string(d.status), t);
    done = static_cast<std::int64_t>(k);
    waiting_since = Clock::now();
  }
  // Let the last torques be acknowledged before the writer goes away.
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  log::info("robot {}: peak resident memory {:.1f} MB", o.robot_id, usage.ru_maxrss / 1024.0);
  return dds::g_stop ? 130 : 0;
}

}  // namespace echelon::service
