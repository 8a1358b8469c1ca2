#include "echelon/common/ready.hpp"

#include <charconv>
#include <stdexcept>
#include <thread>

#include "echelon/common/endpoints.hpp"
#include "echelonPubSubTypes.h"

namespace echelon::ready {

bool wait_for_writers(dds::fdds::DataReader* reader, int count, std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!dds::g_stop.load()) {
    dds::fdds::SubscriptionMatchedStatus status;
    reader->get_subscription_matched_status(status);
    if (status.current_count >= count) return true;
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

std::optional<std::string> partition_of(const std::string& name) {
  static const std::string prefix = "echelon.", robot = "echelon.robot.";
  if (name.rfind(robot, 0) == 0) {
    std::uint32_t id = 0;
    const char* first = name.data() + robot.size();
    const char* last = name.data() + name.size();
    const auto [end, error] = std::from_chars(first, last, id);
    if (first == last || error != std::errc() || end != last) return std::nullopt;
    // Only the id as the robot's own name spells it: echelon.robot.01 would be another name for
    // robot 1, and count as another service ready.
    if (std::to_string(id) != name.substr(robot.size())) return std::nullopt;
    return dds::robot_partition(id);
  }
  if (name.rfind(prefix, 0) != 0) return std::nullopt;
  const std::string service =
      name.substr(prefix.size(), name.find('.', prefix.size()) - prefix.size());
  if (service.empty()) return std::nullopt;
  return dds::service_partition(service);
}

dds::fdds::DataWriter* speaker(dds::Participant& p, const dds::Topics& topics,
                               const std::string& name) {
  const auto partition = partition_of(name);
  if (!partition) throw std::invalid_argument("ready: " + name + " names no robot or service");
  return p.writer(topics.ready, dds::profile(dds::kReady), nullptr, *partition);
}

void say(dds::fdds::DataWriter* speaker, const std::string& name) {
  msg::ServiceReady m;
  m.name(name);
  speaker->write(&m);
}

void announce(dds::Participant& p, const dds::Topics& topics, const std::string& name) {
  say(speaker(p, topics, name), name);
}

bool wait_for(dds::Inbox<msg::ServiceReady>& inbox, std::size_t expected,
              std::chrono::milliseconds timeout, std::set<std::string>& names,
              const std::set<std::string>& of) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  std::vector<dds::Inbox<msg::ServiceReady>::Item> items;
  while (names.size() < expected && !dds::g_stop.load()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= end) return false;
    inbox.drain(items, std::chrono::duration_cast<std::chrono::microseconds>(
                           std::min<std::chrono::steady_clock::duration>(
                               end - now, std::chrono::milliseconds(50))));
    for (const auto& it : items)
      if (of.empty() || of.count(it.data.name().to_string()))
        names.insert(it.data.name().to_string());
    items.clear();
  }
  return names.size() >= expected;
}

}  // namespace echelon::ready

namespace echelon::dds {

bool admitted(const msg::ServiceReady& s, const fdds::InstanceHandle_t& w) {
  const std::string name = s.name().to_string();
  // A name of no robot or service is nobody's: under security it is dropped like a forgery.
  return sent_from(w, ready::partition_of(name).value_or(""), "the word", "'" + name + "'");
}

}  // namespace echelon::dds
