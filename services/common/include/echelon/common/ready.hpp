// The start-up barrier. DDS discovery is not symmetric: a writer can match a reader (and send to
// it) before that reader knows the writer, and a best-effort reader drops what comes from a
// writer it does not know. So a service that must see the first tick says so on
// echelon/service_ready once its own readers have matched, and the simulator starts only when
// every such service has (besides its writer having matched their readers). The simulator's
// last word on the same topic (kSimFinished) says that it has run to the end: in real time its
// last world samples may be dropped on the way, and the recorder must not take that for a
// simulator lost.
//
// A word is written in its speaker's partition (robot_<id>, service_<name>) and, under DDS
// Security, a word whose name is not its writer's partition's is dropped (dds::admitted): a
// robot cannot say it is the recorder, or another robot.
#pragma once

#include <chrono>
#include <cstddef>
#include <optional>
#include <set>
#include <string>

#include "echelon.h"
#include "echelon/common/dds.hpp"

namespace echelon::ready {

// Waits until `reader` has matched at least `count` writers (false on timeout or stop).
bool wait_for_writers(dds::fdds::DataReader* reader, int count, std::chrono::milliseconds timeout);

inline constexpr const char* kSimFinished = "echelon.sim.finished";

// The partition a word must come from: echelon.robot.<id> -> robot_<id>, echelon.<service>[.<word>]
// -> service_<service>; none for a name of no such form.
std::optional<std::string> partition_of(const std::string& name);

// The writer of a word (in its partition; it lives as long as the participant). Made ahead of
// a word said at the end, so that its readers know it by then.
dds::fdds::DataWriter* speaker(dds::Participant& p, const dds::Topics& topics,
                               const std::string& name);
void say(dds::fdds::DataWriter* speaker, const std::string& name);
// Both at once.
void announce(dds::Participant& p, const dds::Topics& topics, const std::string& name);

// Collects ServiceReady announcements until `expected` distinct names are in; false on
// timeout or stop. `names` holds who did announce (for the error message). `of`: the names
// that count (any other is ignored); empty: every name.
bool wait_for(dds::Inbox<msg::ServiceReady>& inbox, std::size_t expected,
              std::chrono::milliseconds timeout, std::set<std::string>& names,
              const std::set<std::string>& of = {});

}  // namespace echelon::ready
