#include "request_desk.hpp"

#include <cmath>

#include "echelon/formation/supervisor.hpp"

namespace echelon::manager {

namespace {
Answer refuse(std::string why) { return {false, std::move(why), 0, std::nullopt, false}; }
}  // namespace

Answer RequestDesk::handle(const Request& r, double now_s) {
  const auto key = std::make_pair(r.client, r.id);
  if (const auto done = answered_.find(key); done != answered_.end()) return done->second;
  Answer a = decide(r, now_s);
  if (a.plan) epoch_ = a.plan->epoch;
  a.epoch = epoch_;
  // Kept as the answer to a repeat: the same words, nothing to apply.
  answered_.emplace(key, Answer{a.accepted, a.reason, a.epoch, std::nullopt, true});
  return a;
}

Answer RequestDesk::decide(const Request& r, double now_s) {
  if (r.command == "list") {
    std::string names;
    for (const auto& [name, shape] : sc_.shapes)
      names += (names.empty() ? "" : "; ") + name + " (" + shape.size_text() + ")";
    return {true, names, 0, std::nullopt, false};
  }
  if (r.command != "set") return refuse("unknown command '" + r.command + "' (set or list)");
  const auto it = sc_.shapes.find(r.shape);
  if (it == sc_.shapes.end()) {
    std::string known;
    for (const auto& [name, s] : sc_.shapes) known += (known.empty() ? "" : ", ") + name;
    return refuse("unknown formation '" + r.shape + "' (known: " + known + ")");
  }
  if (!std::isfinite(r.at_time_s))
    return refuse("switch time " + std::to_string(r.at_time_s) + " is not a number of seconds");
  if (!std::isfinite(now_s) || now_s < 0.0) return refuse("the simulator's time is not known yet");
  const double period = sc_.run.control_period_s;
  // "As soon as possible" is half a second of sim time ahead, on a tick. Checked against the
  // run's end before it is rounded: a time beyond it need not be a tick count a double holds.
  const double wanted = r.at_time_s < 0.0 ? now_s + 0.5 : r.at_time_s;
  if (wanted > sc_.run.duration_s)
    return refuse("time " + std::to_string(r.at_time_s) + " s is after the run's end (" +
                  std::to_string(sc_.run.duration_s) + " s)");
  const double at = std::ceil(wanted / period - 1e-9) * period;
  if (at > sc_.run.duration_s)
    return refuse("time " + std::to_string(r.at_time_s) + " s is after the run's end (" +
                  std::to_string(sc_.run.duration_s) + " s)");
  if (at < now_s)
    return refuse("time " + std::to_string(r.at_time_s) + " s has passed (sim time " +
                  std::to_string(now_s) + " s)");
  if (epoch_ + 1 >= formation::kSupervisorEpochBase)
    return refuse("no plan epochs left for the manager (the supervisor's start at " +
                  std::to_string(formation::kSupervisorEpochBase) + ")");
  auto resolved =
      formation::resolve(it->second, sc_.run.leader_id, sc_.follower_ids, epoch_ + 1, at);
  if (!resolved.plan) return refuse(resolved.error);
  const std::uint32_t epoch = resolved.plan->epoch;
  return {true,
          "formation '" + r.shape + "' from t = " + std::to_string(at) + " s (epoch " +
              std::to_string(epoch) + ")",
          epoch, std::move(resolved.plan), false};
}

}  // namespace echelon::manager
