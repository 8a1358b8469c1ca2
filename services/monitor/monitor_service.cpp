// echelon monitor: joins a run's domain as an observer (the world, torques, plans, link
// reports; best effort where the profiles allow it) and serves a page that draws the fleet,
// pushed to it 20 times a second as server-sent events. The page's controls go through the
// same requests as the CLI's (operator_client.hpp), checked the same way first. With --replay
// it serves a finished run's results folder instead, and joins no domain.
#include "monitor_service.hpp"

#include <httplib.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <regex>
#include <thread>

#include "echelon.h"
#include "echelon/common/dds.hpp"
#include "echelon/common/endpoints.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/inbound.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/operator_client.hpp"
#include "echelon/common/plans.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/embedded.hpp"
#include "fleet_view.hpp"

namespace echelon::monitor {

namespace {

using nlohmann::json;

struct Endpoint {
  std::string host;
  int port = 0;
};

Endpoint parse_listen(const std::string& text) {
  static const std::regex form(R"(^(\d{1,3}(?:\.\d{1,3}){3}):(\d{1,5})$)");
  std::smatch m;
  if (!std::regex_match(text, m, form) || std::stoi(m[2]) > 65535)
    throw InputError("--listen: '" + text +
                     "' is not IPv4-ADDRESS:PORT (for example 127.0.0.1:8080)");
  return {m[1], std::stoi(m[2])};
}

void reply(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

// A control request's body as JSON, or an error status with the reason (and false). It must
// say it is JSON: a page of another site can POST a form or text to this address without
// asking, but not JSON (its browser asks first, and this server does not answer that); and a
// browser that names the page's origin must name this server's.
bool parse_body(const httplib::Request& req, httplib::Response& res, json& out) {
  if (req.get_header_value("Content-Type").rfind("application/json", 0) != 0) {
    reply(res, 415,
          {{"accepted", false},
           {"reason", "a control request is JSON (Content-Type: application/json)"}});
    return false;
  }
  if (const auto origin = req.get_header_value("Origin");
      !origin.empty() && origin != "http://" + req.get_header_value("Host")) {
    reply(
        res, 403,
        {{"accepted", false}, {"reason", "a control request from another page (" + origin + ")"}});
    return false;
  }
  try {
    out = json::parse(req.body);
    if (!out.is_object()) throw std::invalid_argument("not an object");
    return true;
  } catch (const std::exception&) {
    reply(res, 400, {{"accepted", false}, {"reason", "the request body is not a JSON object"}});
    return false;
  }
}

// A number field: absent gives `fallback`; present it must be a finite number.
std::optional<std::string> number(const json& body, const char* key, double fallback, double& out) {
  if (!body.contains(key) || body[key].is_null()) {
    out = fallback;
    return std::nullopt;
  }
  if (!body[key].is_number() || !std::isfinite(body[key].get<double>()))
    return std::string(key) + ": must be a finite number";
  out = body[key].get<double>();
  return std::nullopt;
}

// "column (7 slots); column-chain (7 slots); ..." (the manager's answer to "list").
std::vector<std::string> shapes_of(const std::string& listing) {
  std::vector<std::string> out;
  static const std::regex name(R"((?:^|; )([A-Za-z0-9_.-]+) \()");
  for (auto it = std::sregex_iterator(listing.begin(), listing.end(), name);
       it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

// Only names of this machine's loopback (or the address listened on) are answered: a site whose
// name is made to resolve to 127.0.0.1 (DNS rebinding) gets nothing, its Host is its own name.
void guard_host(httplib::Server& svr, const std::string& listen_host) {
  svr.set_pre_routing_handler([listen_host](const httplib::Request& req, httplib::Response& res) {
    const std::string host = req.get_header_value("Host");
    const std::string name = host.substr(0, host.rfind(':'));
    // A browser says where a request comes from (Fetch Metadata): another site's page (or a
    // page on another port of this machine, same-site but not same-origin) may not read the
    // API, nor hold event streams open with <img src=/api/events>.
    const std::string from = req.get_header_value("Sec-Fetch-Site");
    if (req.path.rfind("/api/", 0) == 0 && !from.empty() && from != "same-origin" &&
        from != "none") {
      reply(res, 403,
            {{"reason",
              "the monitor's API answers its own page only (Sec-Fetch-Site: " + from + ")"}});
      return httplib::Server::HandlerResponse::Handled;
    }
    if (name == "127.0.0.1" || name == "localhost" || name == listen_host)
      return httplib::Server::HandlerResponse::Unhandled;
    const std::string names = listen_host == "127.0.0.1" ? "127.0.0.1 or localhost"
                                                         : "127.0.0.1, localhost or " + listen_host;
    reply(res, 403, {{"reason", "this monitor answers to " + names + ", not '" + host + "'"}});
    return httplib::Server::HandlerResponse::Handled;
  });
}

void serve_page(httplib::Server& svr, const std::string& info) {
  svr.Get("/", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(std::string(embedded::kMonitorPage), "text/html; charset=utf-8");
  });
  svr.Get("/api/info", [info](const httplib::Request&, httplib::Response& res) {
    res.set_content(info, "application/json");
  });
}

// Serves until Ctrl-C / SIGTERM; prints the address it listens on.
int listen(httplib::Server& svr, const Endpoint& at) {
  const int port = at.port == 0 ? svr.bind_to_any_port(at.host)
                                : (svr.bind_to_port(at.host, at.port) ? at.port : -1);
  if (port < 0) {
    log::error("monitor: cannot listen on {}:{} (in use, or not an address of this host)", at.host,
               at.port);
    dds::g_stop = true;  // the pump stops with it
    return 1;
  }
  if (at.host != "127.0.0.1")
    log::warn(
        "monitor: listening on {}, not loopback: the page and its controls are open to that "
        "network",
        at.host);
  std::printf("monitor: http://%s:%d/\n", at.host.c_str(), port);
  std::fflush(stdout);
  log::info("monitor: http://{}:{}/", at.host, port);
  // stop() does nothing before the server runs: asked again until listening has ended (a
  // Ctrl-C just after the address was printed is not lost).
  std::atomic<bool> served{false};
  std::thread stopper([&svr, &served] {
    while (!dds::g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    while (!served) {
      svr.stop();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
  svr.listen_after_bind();
  served = true;
  dds::g_stop = true;
  stopper.join();
  return 130;
}

int replay(const Options& o, const Endpoint& at) {
  const std::string frames = replay_json(o.replay, 0.1);
  httplib::Server svr;
  guard_host(svr, at.host);
  serve_page(svr, json{{"mode", "replay"}, {"folder", o.replay}}.dump());
  svr.Get("/api/replay", [&frames](const httplib::Request&, httplib::Response& res) {
    res.set_content(frames, "application/json");
  });
  log::info("monitor: replaying {}", o.replay);
  return listen(svr, at);
}

}  // namespace

int run(const Options& o) {
  const Endpoint at = parse_listen(o.listen);
  if (!o.replay.empty()) return replay(o, at);

  formation::Footprint footprint;
  std::uint32_t leader_id = 0;
  std::shared_ptr<const control::ReferencePath> path;
  std::optional<Scenario> sc;
  if (!o.scenario.empty()) {
    sc = load_scenario(o.scenario);
    footprint = sc->metrics.footprint;
    leader_id = sc->run.leader_id;
    path = sc->run.path;
  }
  // Inboxes outlive the participant (its listeners run until it is deleted).
  dds::Inbox<msg::WorldState> states;
  dds::Inbox<msg::WheelTorque> torques;
  dds::Inbox<msg::FormationPlan> plan_inbox;
  dds::Inbox<msg::LinkStatus> link_inbox;
  operator_client::Client client(o.domain, dds::profiles_file(o.qos), "echelon.monitor",
                                 operator_client::unique_name("monitor"),
                                 dds::late_participant_id());
  auto& p = client.participant();
  const auto& topics = client.topics();
  p.reader(topics.world, dds::profile(dds::kWorld, dds::Mode::kObserver), &states);
  p.reader(topics.torque, dds::profile(dds::kTorque, dds::Mode::kObserver), &torques,
           dds::kAllRobotsPartition);
  p.reader(topics.plan, dds::profile(dds::kPlan), &plan_inbox);
  p.reader(topics.links, dds::profile(dds::kLinks), &link_inbox, dds::kAllRobotsPartition);
  // With the scenario, every sample is checked as the services check theirs (the robots it
  // names, finite values, torque limits); without, nothing is known to check against and the
  // page is given non-finite values as null, which it does not draw.
  const std::optional<inbound::Bounds> bounds =
      sc ? std::optional(inbound::Bounds::of(*sc)) : std::nullopt;
  inbound::Refusals refusals("monitor");
  const auto refused = [&](const auto& sample, const char* topic) {
    if (!bounds) return false;
    const auto problem = inbound::check(sample, *bounds);
    if (problem) refusals.add(topic, *problem);
    return problem.has_value();
  };

  FleetView view(footprint, leader_id, path);
  std::mutex mutex;
  std::condition_variable pushed;
  std::string snapshot = "{}";
  std::uint64_t version = 0;
  // Takes in what came, every 50 ms: one snapshot for every page (20 a second, whatever the
  // tick rate: a lockstep run's world comes far faster than a page can draw).
  std::thread pump([&] {
    std::vector<dds::Inbox<msg::WorldState>::Item> si;
    std::vector<dds::Inbox<msg::WheelTorque>::Item> ti;
    std::vector<dds::Inbox<msg::LinkStatus>::Item> li;
    std::vector<formation::Plan> plans;
    std::size_t plans_shown = 0;
    auto next = Clock::now();
    while (!dds::g_stop) {
      next += std::chrono::milliseconds(50);
      std::this_thread::sleep_until(next);
      states.drain(si, std::chrono::microseconds(0));
      torques.drain(ti, std::chrono::microseconds(0));
      link_inbox.drain(li, std::chrono::microseconds(0));
      plans::take(plan_inbox, plans, bounds ? &*bounds : nullptr, refusals);
      const auto now = Clock::now();
      std::lock_guard lock(mutex);
      for (const auto& w : si) {
        if (refused(w.data, "echelon/world")) continue;
        std::vector<RobotSample> robots;
        for (const auto& r : w.data.robots())
          robots.push_back({r.robot_id(), r.x(), r.y(), r.phi(), r.speed(), r.yaw_rate()});
        view.world(w.data.tick(), w.data.t(), w.data.plan_epoch(), robots);
      }
      for (const auto& t : ti) {
        if (refused(t.data, "echelon/torque")) continue;
        view.command({t.data.robot_id(), t.data.role(), t.data.reference_id(), t.data.status(),
                      t.data.error(), t.data.plan_epoch(), t.data.safety()},
                     now);
      }
      for (const auto& l : li)
        if (!refused(l.data, "echelon/link_status"))
          view.link({l.data.from_id(), l.data.to_id(), l.data.model().to_string(),
                     l.data.configured_delay_ms(), l.data.configured_loss(),
                     l.data.median_latency_ms(), l.data.p99_latency_ms(), l.data.loss()});
      for (; plans_shown < plans.size(); ++plans_shown) view.plan(plans[plans_shown]);
      si.clear(), ti.clear(), li.clear();
      snapshot = view.json(now);
      ++version;
      pushed.notify_all();
    }
    pushed.notify_all();
  });

  std::atomic<int> pages{0};  // open event streams (outlives the server's workers)
  httplib::Server svr;
  guard_host(svr, at.host);
  serve_page(svr, json{{"mode", "live"}, {"domain", o.domain}}.dump());
  // Each open page holds one of the server's worker threads: at most kMaxPages streams, so that
  // the page's controls always find a worker.
  constexpr int kMaxPages = 4;
  svr.Get("/api/events", [&](const httplib::Request&, httplib::Response& res) {
    if (pages.fetch_add(1) >= kMaxPages) {
      pages.fetch_sub(1);
      return reply(
          res, 503,
          {{"reason", std::to_string(kMaxPages) + " pages are open already (the most it serves)"}});
    }
    res.set_header("Cache-Control", "no-cache");
    auto seen = std::make_shared<std::uint64_t>(0);
    res.set_chunked_content_provider(
        "text/event-stream",
        [&, seen](std::size_t, httplib::DataSink& sink) {
          std::string data;
          {
            std::unique_lock lock(mutex);
            pushed.wait_for(lock, std::chrono::seconds(1),
                            [&] { return version != *seen || dds::g_stop; });
            if (dds::g_stop) return false;
            if (version == *seen)
              data = ": idle\n\n";  // keeps the connection open
            else
              data = "data: " + snapshot + "\n\n", *seen = version;
          }
          return sink.write(data.data(), data.size());
        },
        [&pages](bool) { pages.fetch_sub(1); });
  });
  const auto timeout = std::chrono::milliseconds(static_cast<int>(o.timeout_s * 1000));
  using Outcome = operator_client::FormationAnswer::Outcome;
  const auto no_manager =
      json{{"accepted", false}, {"reason", "no formation manager on the domain"}};
  svr.Get("/api/shapes", [&](const httplib::Request&, httplib::Response& res) {
    const auto a = client.formation("list", "", -1, timeout);
    if (a.outcome != Outcome::kAnswered) return reply(res, 503, no_manager);
    const std::string listing = a.status.reason().to_string();
    reply(res, 200,
          {{"accepted", a.status.accepted()}, {"reason", listing}, {"shapes", shapes_of(listing)}});
  });
  svr.Post("/api/formation", [&](const httplib::Request& req, httplib::Response& res) {
    json body;
    if (!parse_body(req, res, body)) return;
    static const std::regex shape_name(R"(^[A-Za-z0-9_.-]{1,63}$)");
    double at_s = -1;
    std::optional<std::string> problem;
    if (!body.contains("shape") || !body["shape"].is_string() ||
        !std::regex_match(body["shape"].get<std::string>(), shape_name))
      problem = "shape: a formation's name (letters, digits, '_', '-', '.'; at most 63)";
    if (!problem) problem = number(body, "at", -1, at_s);
    if (!problem && body.contains("at") && !body["at"].is_null() && at_s < 0)
      problem = "at: a sim time in s, >= 0 (leave it out for as soon as possible)";
    if (problem) {
      log::warn("monitor: refused a formation request from the page: {}", *problem);
      return reply(res, 400, {{"accepted", false}, {"reason", *problem}});
    }
    const auto a = client.formation("set", body["shape"].get<std::string>(), at_s, timeout);
    if (a.outcome == Outcome::kNoManager) return reply(res, 503, no_manager);
    if (a.outcome == Outcome::kNoAnswer)
      return reply(res, 504,
                   {{"accepted", false}, {"reason", "the manager did not answer in time"}});
    reply(res, 200,
          {{"accepted", a.status.accepted()},
           {"reason", a.status.reason().to_string()},
           {"epoch", a.status.epoch()}});
  });
  svr.Post("/api/net", [&](const httplib::Request& req, httplib::Response& res) {
    json body;
    if (!parse_body(req, res, body)) return;
    operator_client::Impairment m;
    std::optional<std::string> problem;
    for (auto [key, target] : {std::pair{"from", &m.from}, std::pair{"to", &m.to}}) {
      if (problem || !body.contains(key) || body[key].is_null()) continue;
      if (!body[key].is_number_integer() || body[key].get<double>() < -1 ||
          body[key].get<double>() > 2147483647.0)
        problem = std::string(key) + ": a robot id, or -1 for every robot";
      else
        *target = body[key].get<long>();
    }
    for (const char* key : {"delay_ms", "loss"})
      if (!problem && (!body.contains(key) || body[key].is_null()))
        problem = std::string(key) + ": required";
    for (auto [key, target] :
         {std::pair{"delay_ms", &m.delay_ms}, std::pair{"loss", &m.loss},
          std::pair{"jitter_ms", &m.jitter_ms}, std::pair{"duplicate", &m.duplicate}})
      if (!problem) problem = number(body, key, 0.0, *target);
    if (!problem)
      problem = operator_client::check_impairment(m.delay_ms, m.jitter_ms, m.loss, m.duplicate);
    if (problem) {
      log::warn("monitor: refused a link request from the page: {}", *problem);
      return reply(res, 400, {{"answers", json::array()}, {"reason", *problem}});
    }
    bool seen = false;
    const auto got = client.impair(m, timeout, &seen);
    if (!seen)
      return reply(res, 503, {{"answers", json::array()}, {"reason", "no robot on the domain"}});
    json answers = json::array();
    for (const auto& [id, s] : got)
      answers.push_back(
          {{"robot", id}, {"accepted", s.accepted()}, {"reason", s.reason().to_string()}});
    reply(res, 200,
          {{"answers", answers}, {"reason", got.empty() ? "no robot answered in time" : ""}});
  });
  const int rc = listen(svr, at);
  pump.join();
  refusals.log_totals();
  return rc;
}

}  // namespace echelon::monitor
