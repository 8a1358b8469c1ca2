// echelon manager: the formation manager. Publishes the scenario's plans (reliable, transient
// local: a robot that joins late receives them), and serves runtime requests: a request naming
// an unknown shape, or one the robots cannot fill, or a time already past, is refused with the
// reason.
#include <chrono>
#include <cmath>
#include <thread>

#include "echelon.h"
#include "echelon/common/convert.hpp"
#include "echelon/common/dds.hpp"
#include "echelon/common/endpoints.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/plans.hpp"
#include "echelon/common/ready.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/common/service.hpp"
#include "echelonPubSubTypes.h"
#include "request_desk.hpp"

namespace echelon::service {

int run_manager(const Options& o) {
  const Scenario sc = load_scenario(o.scenario);
  if (const auto why = too_large_for_dds(sc)) throw InputError(o.scenario + ": " + *why);
  // Inboxes outlive the participant: its listeners may run until it is deleted.
  dds::Inbox<msg::FormationRequest> requests;
  dds::Inbox<msg::WorldState> states;
  dds::Inbox<msg::FormationPlan> plan_inbox;
  // Restarted: ports of its own, not the dead manager's (dds.hpp).
  dds::Participant p(o.domain, dds::profiles_file(o.qos), "echelon.manager", nullptr,
                     o.resume ? dds::late_participant_id() : -1);
  const auto topics = dds::make_topics(p);
  auto* plans = p.writer(topics.plan, dds::profile(dds::kPlan));
  auto* status = p.writer(topics.status, dds::profile(dds::kStatus));
  p.reader(topics.request, dds::profile(dds::kRequest), &requests);
  // In real time in either mode: the newest tick is the sim time, and a best-effort reader
  // matches the lockstep writer too (docs/qos.md).
  auto* world_reader =
      p.reader(topics.world, dds::profile(dds::kWorld, dds::Mode::kRealtime), &states);
  if (o.resume) p.reader(topics.plan, dds::profile(dds::kPlan), &plan_inbox);

  const inbound::Bounds bounds = inbound::Bounds::of(sc);
  inbound::Refusals refusals("manager");
  std::uint32_t epoch = 0;
  for (const auto& plan : sc.run.plans) {
    msg::FormationPlan m = convert::to_msg(plan);
    plans->write(&m);
    epoch = std::max(epoch, plan.epoch);
  }
  log::info("published {} plan(s); shapes: {}", sc.run.plans.size(), sc.shapes.size());
  // The manager takes the sim time from the world: it must hear it before the clock starts.
  if (!ready::wait_for_writers(
          world_reader, 1,
          std::chrono::milliseconds(static_cast<int>(o.startup_timeout_s * 1000)))) {
    log::error("manager: the simulator's world writer did not appear within {} s",
               o.startup_timeout_s);
    return 1;
  }
  ready::announce(p, topics, "echelon.manager");
  if (o.resume) {
    // A restarted manager: the plans in force come back from the simulator, which keeps them
    // all; its epochs go on from theirs (the supervisor's are its own range).
    std::vector<formation::Plan> in_force;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (std::chrono::steady_clock::now() < until && !dds::g_stop) {
      plans::take(plan_inbox, in_force, bounds, refusals);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (const auto& plan : in_force)
      if (plan.epoch < formation::kSupervisorEpochBase) epoch = std::max(epoch, plan.epoch);
    log::warn("manager restarted: {} plan(s) in force, epochs go on from {}", in_force.size(),
              epoch);
  }

  const double period = sc.run.control_period_s;
  const double end_time = sc.run.duration_s;
  double now = 0.0;
  std::vector<dds::Inbox<msg::FormationRequest>::Item> items;
  std::vector<dds::Inbox<msg::WorldState>::Item> seen;
  manager::RequestDesk desk(sc, epoch);
  bool sim_seen = false;
  bool gone = false;  // the simulator's writer unmatched, since gone_since
  std::chrono::steady_clock::time_point gone_since{};
  while (!dds::g_stop && now + period < end_time) {
    if (states.matched() > 0) {
      sim_seen = true;
      gone = false;
    } else if (sim_seen) {
      // Finished, or gone mid-run: a restarted simulator resumes within --sim-grace.
      if (!gone) gone_since = std::chrono::steady_clock::now();
      gone = true;
      if (now + 1.0 >= end_time || std::chrono::steady_clock::now() - gone_since >
                                       std::chrono::duration<double>(o.sim_grace_s))
        break;
    }
    states.drain(seen, std::chrono::microseconds(0));
    for (const auto& s : seen)
      if (std::isfinite(s.data.t())) now = std::max(now, s.data.t());
    seen.clear();
    requests.drain(items, std::chrono::milliseconds(50));
    for (const auto& item : items) {
      const msg::FormationRequest& r = item.data;
      const manager::Answer a =
          desk.handle({r.client().to_string(), r.request_id(), r.command().to_string(),
                       r.shape().to_string(), r.at_time()},
                      now);
      if (a.plan) {
        msg::FormationPlan m = convert::to_msg(*a.plan);
        plans->write(&m);
      }
      msg::FormationStatus s;
      s.request_id(r.request_id());
      s.client(r.client());
      s.accepted(a.accepted);
      s.reason(a.reason.substr(0, 500));
      s.epoch(a.epoch);
      status->write(&s);
      if (a.repeated) continue;
      if (a.accepted)
        log::info("request {} from {}: {}", r.request_id(), r.client().to_string(), a.reason);
      else
        log::warn("request {} from {}: refused: {}", r.request_id(), r.client().to_string(),
                  a.reason);
    }
    items.clear();
  }
  log::resources("manager");
  return dds::g_stop ? 130 : 0;
}

}  // namespace echelon::service
