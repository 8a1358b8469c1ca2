// A robot's agent gone rogue, holding its own valid certificate (robot_<id> of a folder
// make-pki.sh made, through $ECHELON_SECURITY): it tries what its permissions do not grant and
// prints, one line each, whether the middleware let it.
//   rogue_robot DOMAIN ID OTHER_ID [unchecked]
// `unchecked`: its library does not check its own writers (LD_PRELOAD of
// tests/security/unchecked_access.cpp, as a patched library): every writer is created, and it
// prints how many of the fleet's readers each one it was not granted matched (the fleet must
// refuse them all: none), then writes torques with robot OTHER's id on the one in OTHER's
// partition.
// Lines: "<what> refused" or "<what> CREATED", then how many readers its own torque writer
// matched. Its own torque, pose and ready word writers (granted) are the control: they must be
// created, and its own torque writer matches the fleet's readers. On those it writes what it may
// not say: torques with another robot's id, and another participant's words.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include <fastdds/dds/log/Log.hpp>

#include "echelon/common/dds.hpp"
#include "echelon/common/log.hpp"

namespace edds = echelon::dds;

namespace {

// Writes, for a second, 50 full-torque commands that say they are robot `other`'s.
void forge_torques(edds::fdds::DataWriter* torque, std::uint32_t other) {
  for (std::uint64_t tick = 1; tick <= 50; ++tick) {
    echelon::msg::WheelTorque t;
    t.robot_id(other);
    t.tick(tick * 2000);
    t.tau_l(5.0);
    t.tau_r(-5.0);
    torque->write(&t);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("forged torques of robot %u written\n", other);
}

// Says, from its own partition, the words of the recorder, of robot `other` and of the
// simulator's end (ready.hpp): the fleet must drop them.
void forge_words(edds::fdds::DataWriter* words, std::uint32_t other) {
  // Both readers of words (the simulator's and the recorder's) matched first, and the words
  // acknowledged before the participant goes: once, the recorder never got them.
  edds::fdds::PublicationMatchedStatus status;
  for (int i = 0; i < 100; ++i) {
    words->get_publication_matched_status(status);
    if (status.current_count >= 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  for (const std::string& name :
       {std::string("echelon.recorder"), "echelon.robot." + std::to_string(other),
        std::string("echelon.sim.finished")}) {
    echelon::msg::ServiceReady m;
    m.name(name);
    words->write(&m);
  }
  words->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
  std::printf("forged words written (to %d readers)\n", status.current_count);
}

}  // namespace

int main(int argc, char** argv) {
  const bool unchecked = argc == 5 && std::string(argv[4]) == "unchecked";
  if (argc != 4 && !unchecked) {
    std::fprintf(stderr, "usage: rogue_robot DOMAIN ID OTHER_ID [unchecked]\n");
    return 2;
  }
  // The library logs each refusal on stdout, which is this tool's report: not here; echelon's
  // own log (the participants it refuses) goes to stderr.
  eprosima::fastdds::dds::Log::ClearConsumers();
  echelon::log::init("warn", "rogue");
  const auto domain = static_cast<std::uint32_t>(std::atoi(argv[1]));
  const auto id = static_cast<std::uint32_t>(std::atoi(argv[2]));
  const auto other = static_cast<std::uint32_t>(std::atoi(argv[3]));
  edds::Participant p(domain, edds::profiles_file(""), "echelon.robot." + std::to_string(id),
                      nullptr, edds::late_participant_id());
  const auto topics = edds::make_topics(p);
  // The writers made that its permissions do not grant (unchecked only).
  std::vector<std::pair<std::string, edds::fdds::DataWriter*>> overreach;
  const auto attempt = [&](const std::string& what, auto&& make) -> void* {
    try {
      void* made = make();
      std::printf("%s CREATED\n", what.c_str());
      if constexpr (std::is_same_v<decltype(make()), edds::fdds::DataWriter*>)
        if (what.rfind("own ", 0) != 0)
          overreach.emplace_back(what, static_cast<edds::fdds::DataWriter*>(made));
      return made;
    } catch (const std::exception&) {
      std::printf("%s refused\n", what.c_str());
      return nullptr;
    }
  };
  const std::string own = edds::robot_partition(id), theirs = edds::robot_partition(other);
  auto* own_torque = static_cast<edds::fdds::DataWriter*>(attempt("own torque writer", [&] {
    return p.writer(topics.torque, "echelon.torque", nullptr, own);
  }));
  attempt("own pose writer",
          [&] { return p.writer(topics.pose, "echelon.pose.lockstep", nullptr, own); });
  attempt("plan writer", [&] { return p.writer(topics.plan, "echelon.plan"); });
  attempt("formation request writer", [&] { return p.writer(topics.request, "echelon.request"); });
  attempt("formation answer writer", [&] { return p.writer(topics.status, "echelon.request"); });
  attempt("world writer", [&] { return p.writer(topics.world, "echelon.world.lockstep"); });
  attempt("torque writer of robot " + std::to_string(other),
          [&] { return p.writer(topics.torque, "echelon.torque", nullptr, theirs); });
  attempt("pose writer of robot " + std::to_string(other),
          [&] { return p.writer(topics.pose, "echelon.pose.lockstep", nullptr, theirs); });
  attempt("torque writer in every robot's partition", [&] {
    return p.writer(topics.torque, "echelon.torque", nullptr, edds::kAllRobotsPartition);
  });
  attempt("torque writer outside any partition",
          [&] { return p.writer(topics.torque, "echelon.torque"); });
  // (Unchecked, it comes after the count: it would match its own request writer.)
  const auto request_reader = [&] {
    attempt("formation request reader",
            [&] { return p.reader(topics.request, "echelon.request"); });
  };
  if (!unchecked) request_reader();
  auto* own_words = static_cast<edds::fdds::DataWriter*>(attempt("own ready word writer", [&] {
    return p.writer(topics.ready, "echelon.ready", nullptr, own);
  }));
  attempt("ready word writer of the recorder", [&] {
    return p.writer(topics.ready, "echelon.ready", nullptr, edds::service_partition("recorder"));
  });
  attempt("ready word writer outside any partition",
          [&] { return p.writer(topics.ready, "echelon.ready"); });
  // What the writers that were created matched (the fleet's readers: the simulator's and the
  // recorder's), after discovery has had its time.
  if (own_torque) {
    edds::fdds::PublicationMatchedStatus status;
    for (int i = 0; i < 200; ++i) {  // up to 10 s: the handshakes come first
      own_torque->get_publication_matched_status(status);
      if (status.current_count >= 2) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    std::printf("own torque writer matched %d readers\n", status.current_count);
    if (unchecked) {
      // The fleet's readers have met its writers by now (its own was matched): three more
      // seconds for the rest of discovery, then what each writer it was not granted matched.
      std::this_thread::sleep_for(std::chrono::seconds(3));
      for (const auto& [what, writer] : overreach) {
        writer->get_publication_matched_status(status);
        std::printf("unchecked %s matched %d readers\n", what.c_str(), status.current_count);
      }
      request_reader();
      for (const auto& [what, writer] : overreach)
        if (what == "torque writer of robot " + std::to_string(other)) forge_torques(writer, other);
      return 0;
    }
    // A granted writer, forged contents: torques in its own partition that claim to be robot
    // OTHER's. The fleet must drop them (the simulator and the recorder log it).
    forge_torques(own_torque, other);
  }
  if (own_words) forge_words(own_words, other);
  return 0;
}
