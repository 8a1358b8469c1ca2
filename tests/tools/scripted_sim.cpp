// A stand-in for the simulator, to test how the recorder ends a real-time recording: it writes
// the world of ticks 0 .. LAST (every robot still at the origin), then, with `finished`, says
// it ran to the end (ready::kSimFinished), as the simulator does, and goes. The ticks after
// LAST are the ones a loaded machine's best-effort transport can drop; `silent` goes without
// the word, as a simulator that died there.
//   scripted_sim SCENARIO DOMAIN LAST finished|silent
// It starts as the simulator does: once its world writer has matched the manager's and the
// recorder's readers, and they say they hear it.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <thread>

#include "echelon.h"
#include "echelon/common/dds.hpp"
#include "echelon/common/inbound.hpp"
#include "echelon/common/ready.hpp"
#include "echelon/common/scenario.hpp"

namespace edds = echelon::dds;

int main(int argc, char** argv) {
  const std::string how = argc == 5 ? argv[4] : "";
  if (how != "finished" && how != "silent") {
    std::fprintf(stderr, "usage: scripted_sim SCENARIO DOMAIN LAST finished|silent\n");
    return 2;
  }
  const auto sc = echelon::load_scenario(argv[1]);
  const auto domain = static_cast<std::uint32_t>(std::atoi(argv[2]));
  const auto last = static_cast<std::uint64_t>(std::atoll(argv[3]));
  const auto bounds = echelon::inbound::Bounds::of(sc);
  edds::Participant p(domain, edds::profiles_file(""), "echelon.sim");
  const auto topics = edds::make_topics(p);
  auto* world = p.writer(topics.world, "echelon.world.realtime");
  edds::Inbox<echelon::msg::ServiceReady> ready_inbox;
  p.reader(topics.ready, "echelon.ready", &ready_inbox, edds::kEveryPartition);
  auto* word = echelon::ready::speaker(p, topics, echelon::ready::kSimFinished);
  std::set<std::string> names;
  if (!edds::Participant::wait_for_readers(world, 2, std::chrono::seconds(20)) ||
      !echelon::ready::wait_for(ready_inbox, 2, std::chrono::seconds(20), names)) {
    std::fprintf(stderr, "scripted_sim: the manager and the recorder did not say they hear it\n");
    return 1;
  }
  echelon::msg::WorldState m;
  m.robots().resize(bounds.robots.size());
  for (std::size_t i = 0; i < bounds.robots.size(); ++i) m.robots()[i].robot_id(bounds.robots[i]);
  for (std::uint64_t k = 0; k <= last && k <= bounds.final_tick; ++k) {
    m.tick(k);
    m.t(static_cast<double>(k) * sc.run.control_period_s);
    for (auto& r : m.robots()) {
      r.tick(k);
      r.t(m.t());
    }
    world->write(&m);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  // The word after the last world sample, acknowledged before the participant goes (as the
  // simulator does).
  world->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  if (how == "finished") {
    echelon::ready::say(word, echelon::ready::kSimFinished);
    word->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  }
  std::printf("scripted_sim: ticks 0-%llu of %llu written, %s\n",
              static_cast<unsigned long long>(last),
              static_cast<unsigned long long>(bounds.final_tick), how.c_str());
  return 0;
}
