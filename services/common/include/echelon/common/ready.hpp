// The start-up barrier. DDS discovery is not symmetric: a writer can match a reader (and send to
// it) before that reader knows the writer, and a best-effort reader drops what comes from a
// writer it does not know. So a service that must see the first tick says so on
// echelon/service_ready once its own readers have matched, and the simulator starts only when
// every such service has (besides its writer having matched their readers).
#pragma once

#include <chrono>
#include <cstddef>
#include <set>
#include <string>

#include "echelon.h"
#include "echelon/common/dds.hpp"

namespace echelon::ready {

// Waits until `reader` has matched at least `count` writers (false on timeout or stop).
bool wait_for_writers(dds::fdds::DataReader* reader, int count, std::chrono::milliseconds timeout);

// Publishes this participant's ServiceReady (the writer lives as long as the participant).
void announce(dds::Participant& p, const dds::Topics& topics, const std::string& name);

// Collects ServiceReady announcements until `expected` distinct names are in; false on
// timeout or stop. `names` holds who did announce (for the error message).
bool wait_for(dds::Inbox<msg::ServiceReady>& inbox, std::size_t expected,
              std::chrono::milliseconds timeout, std::set<std::string>& names);

}  // namespace echelon::ready
