// Network impairment inside the middleware (network.model: transport): a Fast DDS
// ChainingTransport over UDPv4 that holds, drops and duplicates the RTPS datagrams a robot's
// participant receives from the other robots' participants, in wall-clock time. The sender of
// a datagram is known by the GUID prefix in its RTPS header, which the robot service maps to a
// robot id as it learns its peers (WireImpairment::learn); datagrams from the simulator, the
// manager, the recorder (the on-board and service traffic), or from a participant not learnt
// yet, pass untouched.
//
// Delay never sleeps in the middleware's threads: a held datagram is copied and delivered later
// by the transport's own timer thread. Shutting down stops that thread first, and closing an
// input channel drops what is queued for it and waits for a delivery under way, so nothing is
// delivered to a receiver the library has destroyed.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <vector>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include "echelon/formation/network.hpp"

namespace echelon::dds {

namespace fdds = eprosima::fastdds::dds;
using GuidPrefix = std::array<std::uint8_t, 12>;

// The impairment of the links into one robot, shared by its transport (which applies it) and
// its service (which teaches it who is who and changes it at run time: echelon net set).
class WireImpairment {
 public:
  WireImpairment(std::uint32_t self, formation::NetworkSpec network);

  void learn(const GuidPrefix& prefix, std::uint32_t robot);
  // Replaces the impairment of the links from `from` (every robot when nullopt) into this one.
  void set(std::optional<std::uint32_t> from, const formation::LinkImpairment& impairment);
  formation::LinkImpairment between(std::uint32_t from) const;

  struct Fate {
    bool impaired = false;  // from a robot: the rest applies
    bool drop = false;
    double delay_ms = 0.0;
    std::optional<double> copy_delay_ms;  // a duplicate
  };
  // A datagram of `size` bytes from the participant with this GUID prefix, arriving at `now`.
  Fate decide(const std::uint8_t* prefix, std::size_t size,
              std::chrono::steady_clock::time_point now = std::chrono::steady_clock::now());

  struct Counters {
    std::uint64_t impaired = 0, dropped = 0, duplicated = 0;
  };
  Counters counters() const;

 private:
  mutable std::mutex mutex_;  // receive() runs on several threads
  std::uint32_t self_;
  formation::NetworkSpec network_;
  std::map<GuidPrefix, std::uint32_t> robot_of_;
  std::map<std::uint32_t, bool> bad_;  // Gilbert-Elliott state per link
  std::map<std::uint32_t, std::chrono::steady_clock::time_point>
      free_at_;  // bandwidth: link busy until
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::normal_distribution<double> gauss_{0.0, 1.0};
  Counters counters_;
};

// Wraps every UDPv4 descriptor of the participant's transport list in the impairment and drops
// shared memory (a wrapped SHM transport is no longer used as SHM by the library, and an
// unwrapped one would bypass the impairment). Throws std::runtime_error without a UDPv4 one.
void impair_transports(fdds::DomainParticipantQos& qos, std::shared_ptr<WireImpairment> wire);

}  // namespace echelon::dds
