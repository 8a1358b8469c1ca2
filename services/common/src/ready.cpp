#include "echelon/common/ready.hpp"

#include <thread>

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

void announce(dds::Participant& p, const dds::Topics& topics, const std::string& name) {
  auto* writer = p.writer(topics.ready, "echelon.ready");
  msg::ServiceReady m;
  m.name(name);
  writer->write(&m);
}

bool wait_for(dds::Inbox<msg::ServiceReady>& inbox, std::size_t expected,
              std::chrono::milliseconds timeout, std::set<std::string>& names) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  std::vector<dds::Inbox<msg::ServiceReady>::Item> items;
  while (names.size() < expected && !dds::g_stop.load()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= end) return false;
    inbox.drain(items, std::chrono::duration_cast<std::chrono::microseconds>(
                           std::min<std::chrono::steady_clock::duration>(end - now,
                                                                         std::chrono::milliseconds(50))));
    for (const auto& it : items) names.insert(it.data.name().to_string());
    items.clear();
  }
  return names.size() >= expected;
}

}  // namespace echelon::ready
