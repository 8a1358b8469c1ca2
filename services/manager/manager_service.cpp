// echelon manager: the formation manager. Publishes the scenario's plans (reliable, transient
// local: a robot that joins late receives them), and serves runtime requests: a request naming
// an unknown shape, or one the robots cannot fill, or a time already past, is refused with the
// reason.
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <thread>

#include "echelon.h"
#include "echelonPubSubTypes.h"
#include "echelon/common/convert.hpp"
#include "echelon/common/dds.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/plans.hpp"
#include "echelon/common/ready.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/common/service.hpp"

namespace echelon::service {

int run_manager(const Options& o) {
  const Scenario sc = load_scenario(o.scenario);
  // Inboxes outlive the participant: its listeners may run until it is deleted.
  dds::Inbox<msg::FormationRequest> requests;
  dds::Inbox<msg::WorldState> states;
  dds::Inbox<msg::FormationPlan> plan_inbox;
  // Restarted: ports of its own, not the dead manager's (dds.hpp).
  dds::Participant p(o.domain, dds::profiles_file(o.qos), "echelon.manager", nullptr,
                     o.resume ? dds::late_participant_id() : -1);
  const auto topics = dds::make_topics(p);
  auto* plans = p.writer(topics.plan, "echelon.plan");
  auto* status = p.writer(topics.status, "echelon.request");
  p.reader(topics.request, "echelon.request", &requests);
  auto* world_reader = p.reader(topics.world, "echelon.world.realtime", &states);
  if (o.resume) p.reader(topics.plan, "echelon.plan", &plan_inbox);

  std::uint32_t epoch = 0;
  for (const auto& plan : sc.run.plans) {
    msg::FormationPlan m = convert::to_msg(plan);
    plans->write(&m);
    epoch = std::max(epoch, plan.epoch);
  }
  log::info("published {} plan(s); shapes: {}", sc.run.plans.size(), sc.shapes.size());
  // The manager takes the sim time from the world: it must hear it before the clock starts.
  if (!ready::wait_for_writers(world_reader, 1,
                               std::chrono::milliseconds(static_cast<int>(o.startup_timeout_s * 1000)))) {
    log::error("manager: the simulator's world writer did not appear within {} s", o.startup_timeout_s);
    return 1;
  }
  ready::announce(p, topics, "echelon.manager");
  if (o.resume) {
    // A restarted manager: the plans in force come back from the simulator, which keeps them
    // all; its epochs go on from theirs (the supervisor's are its own range).
    std::vector<formation::Plan> in_force;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (std::chrono::steady_clock::now() < until && !dds::g_stop) {
      plans::take(plan_inbox, in_force);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    for (const auto& plan : in_force)
      if (plan.epoch < formation::kSupervisorEpochBase) epoch = std::max(epoch, plan.epoch);
    log::warn("manager restarted: {} plan(s) in force, epochs go on from {}", in_force.size(), epoch);
  }

  const double period = sc.run.control_period_s;
  const double end_time = sc.run.duration_s;
  double now = 0.0;
  std::vector<dds::Inbox<msg::FormationRequest>::Item> items;
  std::vector<dds::Inbox<msg::WorldState>::Item> seen;
  // Operators resend until answered: a repeated request gets the same answer, applied once.
  std::map<std::pair<std::string, std::uint32_t>, msg::FormationStatus> answered;
  auto answer = [&](const msg::FormationRequest& r, bool ok, const std::string& reason) {
    msg::FormationStatus s;
    s.request_id(r.request_id());
    s.client(r.client());
    s.accepted(ok);
    s.reason(reason.substr(0, 500));
    s.epoch(epoch);
    status->write(&s);
    answered[{r.client().to_string(), r.request_id()}] = s;
    if (ok) log::info("request {} from {}: {}", r.request_id(), r.client().to_string(), reason);
    else log::warn("request {} from {}: refused: {}", r.request_id(), r.client().to_string(), reason);
  };
  bool sim_seen = false;
  while (!dds::g_stop && now + period < end_time) {
    if (states.matched() > 0) sim_seen = true;
    if (sim_seen && states.matched() == 0) break;  // the simulator has finished
    states.drain(seen, std::chrono::microseconds(0));
    for (const auto& s : seen) now = std::max(now, s.data.t());
    seen.clear();
    requests.drain(items, std::chrono::milliseconds(50));
    for (const auto& item : items) {
      const msg::FormationRequest& r = item.data;
      if (auto done = answered.find({r.client().to_string(), r.request_id()}); done != answered.end()) {
        status->write(&done->second);
        continue;
      }
      const std::string command = r.command().to_string();
      if (command == "list") {
        std::string names;
        for (const auto& [name, shape] : sc.shapes)
          names += (names.empty() ? "" : "; ") + name + " (" +
                   std::to_string(shape.slots.size()) + " slots)";
        answer(r, true, names);
        continue;
      }
      if (command != "set") {
        answer(r, false, "unknown command '" + command + "' (set or list)");
        continue;
      }
      const std::string shape = r.shape().to_string();
      const auto it = sc.shapes.find(shape);
      if (it == sc.shapes.end()) {
        std::string known;
        for (const auto& [name, s] : sc.shapes) known += (known.empty() ? "" : ", ") + name;
        answer(r, false, "unknown formation '" + shape + "' (known: " + known + ")");
        continue;
      }
      if (!std::isfinite(r.at_time())) {
        answer(r, false, "switch time " + std::to_string(r.at_time()) + " is not a number of seconds");
        continue;
      }
      // "As soon as possible" is half a second of sim time ahead, on a tick.
      double at = r.at_time() < 0.0 ? now + 0.5 : r.at_time();
      at = std::ceil(at / period - 1e-9) * period;
      if (at > sc.run.duration_s) {
        answer(r, false, "time " + std::to_string(r.at_time()) + " s is after the run's end (" +
                             std::to_string(sc.run.duration_s) + " s)");
        continue;
      }
      if (at < now) {
        answer(r, false, "time " + std::to_string(r.at_time()) + " s has passed (sim time " +
                             std::to_string(now) + " s)");
        continue;
      }
      auto resolved = formation::resolve(it->second, sc.run.leader_id, sc.follower_ids, epoch + 1, at);
      if (!resolved.plan) {
        answer(r, false, resolved.error);
        continue;
      }
      epoch = resolved.plan->epoch;
      msg::FormationPlan m = convert::to_msg(*resolved.plan);
      plans->write(&m);
      answer(r, true, "formation '" + shape + "' from t = " + std::to_string(at) + " s (epoch " +
                          std::to_string(epoch) + ")");
    }
    items.clear();
  }
  return dds::g_stop ? 130 : 0;
}

}  // namespace echelon::service
