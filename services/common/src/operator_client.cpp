#include "echelon/common/operator_client.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <random>
#include <thread>
#include <vector>

#include "echelon/common/endpoints.hpp"
#include "echelonPubSubTypes.h"

namespace echelon::operator_client {

namespace {
using Clock = std::chrono::steady_clock;
}

std::string unique_name(const std::string& prefix) {
  // An identity, not an experiment's randomness: nothing of a run depends on it.
  std::random_device entropy;
  return fmt::format("{}-{}-{:08x}", prefix, ::getpid(), entropy());
}

std::optional<std::string> check_impairment(double delay_ms, double jitter_ms, double loss,
                                            double duplicate) {
  for (auto [name, v] : {std::pair{"delay_ms", delay_ms}, std::pair{"jitter_ms", jitter_ms},
                         std::pair{"loss", loss}, std::pair{"duplicate", duplicate}})
    if (!std::isfinite(v) || v < 0.0) return std::string(name) + ": must be a finite number >= 0";
  if (loss > 1.0) return "loss: is a probability: at most 1";
  if (duplicate > 1.0) return "duplicate: is a probability: at most 1";
  return std::nullopt;
}

Client::Client(std::uint32_t domain, const std::string& profiles_file,
               const std::string& participant_name, std::string client, int participant_id)
    : client_(std::move(client)),
      participant_(domain, profiles_file, participant_name, nullptr, participant_id),
      topics_(dds::make_topics(participant_)),
      formation_writer_(participant_.writer(topics_.request, dds::profile(dds::kRequest))),
      net_writer_(participant_.writer(topics_.net_request, dds::profile(dds::kNetRequest))) {
  participant_.reader(topics_.status, dds::profile(dds::kStatus), &formation_answers_);
  participant_.reader(topics_.net_status, dds::profile(dds::kNetStatus), &net_answers_,
                      dds::kAllRobotsPartition);
}

FormationAnswer Client::formation(const std::string& command, const std::string& shape, double at_s,
                                  std::chrono::milliseconds timeout) {
  std::lock_guard lock(mutex_);
  FormationAnswer out;
  if (!dds::Participant::wait_for_readers(formation_writer_, 1, timeout)) {
    out.outcome = FormationAnswer::Outcome::kNoManager;
    return out;
  }
  const auto end = Clock::now() + timeout;
  while (formation_answers_.matched() < 1 && !dds::g_stop && Clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  msg::FormationRequest r;
  r.request_id(next_id_++);
  r.client(client_);
  r.command(command);
  r.shape(shape);
  r.at_time(at_s);
  std::vector<dds::Inbox<msg::FormationStatus>::Item> items;
  auto resend = Clock::now();
  while (Clock::now() < end && !dds::g_stop) {
    if (Clock::now() >= resend) {
      formation_writer_->write(&r);
      resend = Clock::now() + std::chrono::milliseconds(500);
    }
    formation_answers_.drain(items, std::chrono::milliseconds(50));
    for (const auto& it : items)
      if (it.data.client().to_string() == client_ && it.data.request_id() == r.request_id()) {
        out.outcome = FormationAnswer::Outcome::kAnswered;
        out.status = it.data;
        return out;
      }
    items.clear();
  }
  return out;
}

std::map<std::uint32_t, msg::NetStatus> Client::impair(const Impairment& m,
                                                       std::chrono::milliseconds timeout,
                                                       bool* robots_seen) {
  std::lock_guard lock(mutex_);
  std::map<std::uint32_t, msg::NetStatus> got;
  const bool seen = dds::Participant::wait_for_readers(net_writer_, 1, timeout);
  if (robots_seen) *robots_seen = seen;
  if (!seen) return got;
  msg::NetRequest r;
  r.request_id(next_id_++);
  r.client(client_);
  r.from_id(m.from);
  r.to_id(m.to);
  r.delay_ms(m.delay_ms);
  r.jitter_ms(m.jitter_ms);
  r.loss(m.loss);
  r.duplicate(m.duplicate);
  std::vector<dds::Inbox<msg::NetStatus>::Item> items;
  const auto end = Clock::now() + timeout;
  auto resend = Clock::now();
  std::optional<Clock::time_point> settle;
  while (Clock::now() < end && !dds::g_stop && (!settle || Clock::now() < *settle)) {
    if (Clock::now() >= resend) {
      net_writer_->write(&r);
      resend = Clock::now() + std::chrono::milliseconds(300);
    }
    net_answers_.drain(items, std::chrono::milliseconds(50));
    for (const auto& it : items)
      if (it.data.client().to_string() == client_ && it.data.request_id() == r.request_id() &&
          !got.count(it.data.robot_id())) {
        got[it.data.robot_id()] = it.data;
        if (!settle) settle = Clock::now() + std::chrono::seconds(1);
        if (m.to >= 0) settle = Clock::now();
      }
    items.clear();
  }
  return got;
}

}  // namespace echelon::operator_client
