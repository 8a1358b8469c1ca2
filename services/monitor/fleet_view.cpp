#include "fleet_view.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include "echelon/common/error.hpp"
#include "echelon/common/results.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/experiment/run.hpp"

namespace echelon::monitor {

namespace {

// JSON numbers (none is NaN or infinite in JSON) and strings (the shapes' names come from files).
std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "null"; }
std::string str(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      out += fmt::format("\\u{:04x}", c);
      continue;
    }
    out += c;
  }
  return out + "\"";
}

}  // namespace

FleetView::FleetView(formation::Footprint footprint, std::uint32_t leader_id,
                     std::shared_ptr<const control::ReferencePath> path)
    : footprint_(footprint), leader_id_(leader_id), path_(std::move(path)) {}

void FleetView::world(std::uint64_t tick, double t, std::uint32_t plan_epoch,
                      const std::vector<RobotSample>& robots) {
  // Samples may come out of order (best effort): keep the newest.
  if (seen_ && tick < tick_) return;
  seen_ = true;
  tick_ = tick, t_ = t, epoch_ = plan_epoch;
  robots_ = robots;
}

void FleetView::command(const Command& c, Clock::time_point now) { commands_[c.id] = {c, now}; }

void FleetView::plan(const formation::Plan& p) {
  if (!formation::plan_with_epoch(plans_, p.epoch)) plans_.push_back(p);
}

void FleetView::link(const Link& l) { links_[{l.from, l.to}] = l; }

std::string FleetView::json(Clock::time_point now) const {
  const formation::Plan* plan = formation::plan_with_epoch(plans_, epoch_);
  std::map<std::uint32_t, control::RobotMeasurement> measured;
  for (const auto& r : robots_) measured[r.id] = {r.x, r.y, r.phi, r.speed, r.yaw_rate};
  const formation::StateLookup lookup = [&](std::uint32_t id) -> const control::RobotMeasurement* {
    const auto it = measured.find(id);
    return it == measured.end() ? nullptr : &it->second;
  };
  std::string out =
      fmt::format(R"({{"tick":{},"t":{},"footprint":{{"length":{},"width":{}}},"plan":)", tick_,
                  num(t_), num(footprint_.length_m), num(footprint_.width_m));
  out += plan
             ? fmt::format(R"({{"epoch":{},"shape":{},"switch_time":{},"leader":{}}})", plan->epoch,
                           str(plan->shape), num(plan->switch_time_s), plan->leader_id)
             : "null";
  out += R"(,"plans":[)";
  for (std::size_t i = 0; i < plans_.size(); ++i)
    out += fmt::format(R"({}{{"epoch":{},"shape":{},"switch_time":{}}})", i ? "," : "",
                       plans_[i].epoch, str(plans_[i].shape), num(plans_[i].switch_time_s));
  out += R"(],"robots":[)";
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    const auto& r = robots_[i];
    double xd = 0, yd = 0;
    const bool desired =
        experiment::desired_position(r.id, t_, plan, leader_id_, path_.get(), lookup, xd, yd);
    const auto c = commands_.find(r.id);
    const bool heard = c != commands_.end();
    // Alive: its agent commanded within 2 s (status 255 is the simulator's "no command").
    const bool alive = heard && now - c->second.at < std::chrono::seconds(2) &&
                       c->second.command.status != experiment::kNoCommandStatus;
    out += fmt::format(
        R"({}{{"id":{},"x":{},"y":{},"phi":{},"speed":{},"role":{},"reference":{},"status":{},"safety":{},"error":{},"epoch":{},"alive":{},"desired":{}}})",
        i ? "," : "", r.id, num(r.x), num(r.y), num(r.phi), num(r.speed),
        heard ? c->second.command.role : -1, heard ? c->second.command.reference : 0,
        heard ? c->second.command.status : -1, heard ? c->second.command.safety : 0,
        heard ? num(c->second.command.error) : "null", heard ? c->second.command.epoch : 0, alive,
        desired ? fmt::format("[{},{}]", num(xd), num(yd)) : "null");
  }
  out += R"(],"links":[)";
  bool first = true;
  for (const auto& [key, l] : links_) {
    out += fmt::format(
        R"({}{{"from":{},"to":{},"model":{},"configured_delay_ms":{},"configured_loss":{},"median_latency_ms":{},"p99_latency_ms":{},"loss":{}}})",
        first ? "" : ",", l.from, l.to, str(l.model), num(l.configured_delay_ms),
        num(l.configured_loss), num(l.median_latency_ms), num(l.p99_latency_ms), num(l.loss));
    first = false;
  }
  return out + "]}";
}

std::string replay_json(const std::string& results_dir, double every_s) {
  const auto dir = std::filesystem::path(results_dir);
  const Scenario sc = load_scenario((dir / "scenario.yaml").string());
  const auto rows = results::read_trajectory((dir / "trajectory.csv").string());
  if (rows.empty()) throw InputError((dir / "trajectory.csv").string() + ": no rows to replay");
  const auto every = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::llround(every_s / sc.run.control_period_s)));
  std::string out = fmt::format(
      R"({{"scenario":{},"leader":{},"duration":{},"footprint":{{"length":{},"width":{}}},"frames":[)",
      str(sc.name), sc.run.leader_id, num(sc.run.duration_s), num(sc.metrics.footprint.length_m),
      num(sc.metrics.footprint.width_m));
  bool first_frame = true;
  for (std::size_t i = 0; i < rows.size();) {
    const std::uint64_t tick = rows[i].tick;
    std::size_t j = i;
    while (j < rows.size() && rows[j].tick == tick) ++j;
    if (tick % every == 0) {
      out += fmt::format(R"({}{{"tick":{},"t":{},"robots":[)", first_frame ? "" : ",", tick,
                         num(rows[i].t_s));
      for (std::size_t k = i; k < j; ++k) {
        const auto& r = rows[k];
        out += fmt::format(
            R"({}{{"id":{},"x":{},"y":{},"phi":{},"desired":[{},{}],"error":{},"status":{},"safety":{}}})",
            k > i ? "," : "", r.robot, num(r.x_m), num(r.y_m), num(r.phi_rad), num(r.x_d_m),
            num(r.y_d_m), num(r.error_m), r.status, r.safety);
      }
      out += "]}";
      first_frame = false;
    }
    i = j;
  }
  return out + "]}";
}

}  // namespace echelon::monitor
