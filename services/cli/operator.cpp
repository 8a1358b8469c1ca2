// The operator's commands: echelon formation set SHAPE [--at T], echelon formation list,
// echelon status, echelon net set. They join the run's DDS domain as short-lived participants.
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include "checks.hpp"
#include "commands.hpp"
#include "echelon.h"
#include "echelon/common/convert.hpp"
#include "echelon/common/dds.hpp"
#include "echelon/common/endpoints.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/operator_client.hpp"
#include "echelonPubSubTypes.h"

namespace echelon::cli {

namespace {

using Clock = std::chrono::steady_clock;

struct OperatorOptions {
  std::uint32_t domain = 0;
  std::string qos;
  std::string shape;
  double at_s = -1.0;
  double timeout_s = 10.0;
  bool watch = false;
  // net set
  long from = -1, to = -1;
  double delay_ms = 0.0, jitter_ms = 0.0, loss = 0.0, duplicate = 0.0;
};

std::string client_name() { return operator_client::unique_name("operator"); }

// echelon net set: sends the new impairment to the receiving robots and prints each one's
// answer; exit status 1 when one refused, or the robot named did not answer.
int net_set(const OperatorOptions& o) {
  if (auto problem =
          operator_client::check_impairment(o.delay_ms, o.jitter_ms, o.loss, o.duplicate)) {
    // Named as the flags are (delay_ms: --delay-ms).
    std::replace(problem->begin(), problem->begin() + static_cast<long>(problem->find(':')), '_',
                 '-');
    throw InputError("--" + *problem);
  }
  operator_client::Client c(o.domain, dds::profiles_file(o.qos), "echelon.operator", client_name(),
                            dds::late_participant_id());
  bool seen = false;
  const auto got = c.impair({o.from, o.to, o.delay_ms, o.jitter_ms, o.loss, o.duplicate},
                            std::chrono::milliseconds(static_cast<int>(o.timeout_s * 1000)), &seen);
  if (!seen) {
    std::fprintf(stderr, "echelon: no robot on domain %u\n", o.domain);
    return 1;
  }
  bool ok = !got.empty();
  for (const auto& [id, s] : got) {
    std::printf("robot %u: %s: %s\n", id, s.accepted() ? "accepted" : "refused",
                s.reason().to_string().c_str());
    ok = ok && s.accepted();
  }
  if (o.to >= 0 && !got.count(static_cast<std::uint32_t>(o.to))) {
    std::fprintf(stderr, "echelon: robot %ld did not answer within %.0f s (not in this run?)\n",
                 o.to, o.timeout_s);
    return 1;
  }
  if (got.empty()) std::fprintf(stderr, "echelon: no robot answered within %.0f s\n", o.timeout_s);
  return ok ? 0 : 1;
}

// Sends one request to the manager and prints its answer; exit status 1 when refused.
int request(const OperatorOptions& o, const std::string& command) {
  operator_client::Client c(o.domain, dds::profiles_file(o.qos), "echelon.operator", client_name(),
                            dds::late_participant_id());
  const auto a = c.formation(command, o.shape, o.at_s,
                             std::chrono::milliseconds(static_cast<int>(o.timeout_s * 1000)));
  using Outcome = operator_client::FormationAnswer::Outcome;
  if (a.outcome == Outcome::kNoManager) {
    std::fprintf(stderr, "echelon: no formation manager on domain %u\n", o.domain);
    return 1;
  }
  if (a.outcome == Outcome::kNoAnswer) {
    std::fprintf(stderr, "echelon: the manager did not answer within %.0f s\n", o.timeout_s);
    return 1;
  }
  std::printf("%s: %s\n", a.status.accepted() ? "accepted" : "refused",
              a.status.reason().to_string().c_str());
  return a.status.accepted() ? 0 : 1;
}

// Live view of every robot: role, reference, formation, error, last tick, alive.
int status(const OperatorOptions& o) {
  // Inboxes outlive the participant: its listeners may run until it is deleted.
  dds::Inbox<msg::WorldState> states;
  dds::Inbox<msg::WheelTorque> torques;
  dds::Inbox<msg::FormationPlan> plans;
  dds::Inbox<msg::LinkStatus> link_inbox;
  dds::Participant p(o.domain, dds::profiles_file(o.qos), "echelon.status", nullptr,
                     dds::late_participant_id());
  const auto topics = dds::make_topics(p);
  // As a real-time run's services read (so the reliable torque reader, not the monitor's).
  p.reader(topics.world, dds::profile(dds::kWorld, dds::Mode::kRealtime), &states);
  p.reader(topics.torque, dds::profile(dds::kTorque, dds::Mode::kRealtime), &torques,
           dds::kAllRobotsPartition);
  p.reader(topics.plan, dds::profile(dds::kPlan), &plans);
  p.reader(topics.links, dds::profile(dds::kLinks), &link_inbox, dds::kAllRobotsPartition);
  std::map<std::pair<std::uint32_t, std::uint32_t>, msg::LinkStatus> links;
  std::vector<dds::Inbox<msg::LinkStatus>::Item> li;
  struct Row {
    msg::RobotState state;
    msg::WheelTorque torque;
    Clock::time_point commanded;  // when its last torque came: the robot's agent is alive
    bool has_torque = false;
  };
  std::map<std::uint32_t, Row> rows;
  std::map<std::uint32_t, std::string> shape_of_epoch;
  std::vector<dds::Inbox<msg::WorldState>::Item> si;
  std::vector<dds::Inbox<msg::WheelTorque>::Item> ti;
  std::vector<dds::Inbox<msg::FormationPlan>::Item> pi;
  bool world_seen = false;
  auto collect = [&](std::chrono::milliseconds span) {
    const auto end = Clock::now() + span;
    while (Clock::now() < end && !dds::g_stop) {
      states.drain(si, std::chrono::milliseconds(20));
      torques.drain(ti, std::chrono::microseconds(0));
      plans.drain(pi, std::chrono::microseconds(0));
      for (auto& w : si) {
        world_seen = true;
        for (const auto& s : w.data.robots()) rows[s.robot_id()].state = s;
      }
      for (auto& t : ti) {
        Row& r = rows[t.data.robot_id()];
        r.torque = t.data, r.has_torque = true, r.commanded = Clock::now();
      }
      for (auto& q : pi) shape_of_epoch[q.data.epoch()] = q.data.shape().to_string();
      link_inbox.drain(li, std::chrono::microseconds(0));
      for (auto& l : li) links[{l.data.from_id(), l.data.to_id()}] = l.data;
      si.clear(), ti.clear(), pi.clear(), li.clear();
    }
  };
  do {
    // Discovery (the world's reader can match well after the torques' on a busy machine):
    // until a world sample is in or the timeout, then a second of samples.
    const auto give_up = Clock::now() +
                         std::chrono::milliseconds(static_cast<int>(o.timeout_s * 1000)) +
                         std::chrono::milliseconds(1500);
    while (!world_seen && Clock::now() < give_up && !dds::g_stop)
      collect(std::chrono::milliseconds(100));
    // A second and a half of samples, then on until every commanding robot's word on its links
    // is in, within --timeout: each robot reports once a second, best effort, and a report
    // lost on the way left a table without it (the live session's test saw none at all).
    collect(std::chrono::milliseconds(1500));
    const auto reported = [&] {
      for (const auto& [id, r] : rows) {
        if (!r.has_torque) continue;
        const bool any = std::any_of(links.begin(), links.end(),
                                     [id = id](const auto& l) { return l.first.second == id; });
        if (!any) return false;
      }
      return true;
    };
    while (rows.size() > 1 && !reported() && Clock::now() < give_up && !dds::g_stop)
      collect(std::chrono::milliseconds(100));
    if (rows.empty()) {
      std::printf("no robots on domain %u\n", o.domain);
      if (!o.watch) return 1;
      continue;
    }
    std::printf("%-6s %-10s %-9s %-14s %10s %10s %8s %s\n", "robot", "role", "reference",
                "formation", "error m", "last tick", "t s", "alive");
    for (const auto& [id, r] : rows) {
      const char* role = !r.has_torque          ? "?"
                         : r.torque.role() == 0 ? "leader"
                         : r.torque.role() == 1 ? "follower"
                                                : "unassigned";
      const std::string ref =
          r.has_torque && r.torque.role() == 1 ? std::to_string(r.torque.reference_id()) : "-";
      const auto e =
          r.has_torque ? shape_of_epoch.find(r.torque.plan_epoch()) : shape_of_epoch.end();
      const std::string shape =
          e == shape_of_epoch.end() ? "-" : e->second + " #" + std::to_string(e->first);
      // Alive: its agent commands (a sample marked "no command", status 255, is a hung agent).
      const bool alive = r.has_torque && Clock::now() - r.commanded < std::chrono::seconds(2) &&
                         r.torque.status() != experiment::kNoCommandStatus;
      std::printf("%-6u %-10s %-9s %-14s %10.3f %10llu %8.2f %s%s\n", id, role, ref.c_str(),
                  shape.c_str(), r.has_torque ? r.torque.error() : 0.0,
                  static_cast<unsigned long long>(r.state.tick()), r.state.t(),
                  alive ? "yes" : "NO", r.has_torque && r.torque.status() ? " (braking)" : "");
    }
    if (!links.empty()) {
      // Each robot's word on the links into it (robot to robot poses).
      std::printf("\n%-8s %-9s %28s %34s\n", "link", "model", "configured delay/jitter/loss",
                  "measured median/p99 latency, loss");
      for (const auto& [key, l] : links)
        std::printf("%3u->%-3u %-9s %9.1f ms %6.1f ms %6.3f %12.2f ms %8.2f ms %6.3f\n",
                    l.from_id(), l.to_id(), l.model().c_str(), l.configured_delay_ms(),
                    l.configured_jitter_ms(), l.configured_loss(), l.median_latency_ms(),
                    l.p99_latency_ms(), l.loss());
    }
    std::fflush(stdout);
  } while (o.watch && !dds::g_stop);
  return 0;
}

void domain_options(CLI::App* cmd, OperatorOptions& o) {
  cmd->add_option("--domain", o.domain, "the run's DDS domain id (echelon run prints it)")
      ->required()
      ->check(CLI::Range(0u, dds::kMaxDomain));
  cmd->add_option("--qos", o.qos, "QoS profiles file");
  cmd->add_option("--timeout", o.timeout_s, "s to wait for an answer")
      ->capture_default_str()
      ->check(seconds(true));
}

}  // namespace

void add_operator(CLI::App& app) {
  auto o = std::make_shared<OperatorOptions>();
  auto* formation = app.add_subcommand("formation", "Ask the formation manager for a formation");
  formation->require_subcommand(1);
  auto* set = formation->add_subcommand("set", "Switch to a formation shape, now or at sim time T");
  set->add_option("shape", o->shape, "shape name (echelon formation list)")->required();
  set->add_option("--at", o->at_s, "sim time of the switch in s (default: as soon as possible)")
      ->check(seconds(false));
  domain_options(set, *o);
  set->callback([o] { set_exit_status(request(*o, "set")); });
  auto* list = formation->add_subcommand("list", "List the shapes the manager knows");
  domain_options(list, *o);
  list->callback([o] { set_exit_status(request(*o, "list")); });

  auto* net = app.add_subcommand("net", "Change the network of a running real-time system");
  net->require_subcommand(1);
  auto* ns = net->add_subcommand(
      "set",
      "New delay, jitter, loss and duplication on the robot-to-robot links (every link, or "
      "--from / --to); each receiving robot answers");
  // Robot ids travel as the IDL's 32-bit long: a larger one would wrap to another robot's id.
  ns->add_option("--from", o->from, "robot id whose links out are changed (default: every robot)")
      ->check(CLI::Range(-1L, 2147483647L));
  ns->add_option("--to", o->to, "robot id whose links in are changed (default: every robot)")
      ->check(CLI::Range(-1L, 2147483647L));
  ns->add_option("--delay-ms", o->delay_ms, "one-way delay, ms")->required();
  ns->add_option("--jitter-ms", o->jitter_ms, "standard deviation of the delay, ms")
      ->capture_default_str();
  ns->add_option("--loss", o->loss, "loss probability")->required();
  ns->add_option("--duplicate", o->duplicate, "duplication probability")->capture_default_str();
  domain_options(ns, *o);
  ns->callback([o] { set_exit_status(net_set(*o)); });

  auto* st = app.add_subcommand("status",
                                "Show every robot: role, reference, formation, error, "
                                "last tick, alive");
  domain_options(st, *o);
  st->add_flag("--watch", o->watch, "refresh every second until Ctrl-C");
  st->callback([o] {
    dds::install_stop_handlers();
    set_exit_status(status(*o));
  });
}

}  // namespace echelon::cli
