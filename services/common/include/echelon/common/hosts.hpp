// Host files (YAML, docs/deployment.md): which of a run's services runs on which host, how the
// hosts' participants find each other (initial peers, or a Fast DDS discovery server), and how
// the launcher starts a process on a host. From one, each host gets its own participant
// profile: the project's profiles with UDP on that host's address only and no shared memory.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace echelon {

enum class Discovery { kPeers, kServer };

struct Host {
  std::string name;
  std::string address;                // IPv4 of the interface the other hosts reach it on
  std::vector<std::string> exec;      // a command prefix that runs a program there, in place of
                                      // the launcher's child (ip netns exec NS); empty: here
  std::vector<std::string> services;  // of sim, manager, recorder, discovery_server
  std::vector<std::uint32_t> robots;
  int robots_per_process = 0;  // its robots' agents to a process (echelon robots); 0: the run's
};

struct HostsFile {
  std::string file;
  Discovery discovery = Discovery::kPeers;
  std::uint16_t server_port = 11811;
  std::vector<Host> hosts;

  // The host of a service ("sim", "manager", "recorder", "discovery_server") or of a robot.
  const Host& host_of(const std::string& service) const;
  const Host& host_of_robot(std::uint32_t id) const;
};

// Reads and checks a host file against the robots of the scenario it will run: every service
// and every robot on exactly one host, a discovery server exactly when discovery is "server".
// Throws InputError listing every problem ("file:line: key: what").
HostsFile load_hosts(const std::string& path, const std::vector<std::uint32_t>& robot_ids);

// The discovery server's GUID prefix (server id 0, as `fastdds discovery -i 0` has it).
inline constexpr const char* kDiscoveryServerPrefix = "44.53.00.5f.45.50.52.4f.53.49.4d.41";
// The lease the server announces (the echelon participants', rather than the library's 20 s):
// how long its clients take to notice it died.
inline constexpr int kDiscoveryServerLeaseS = 4;

// Writes, into `dir`, `<host>.xml` for every host: the profiles of `base` (topics and QoS
// unchanged) with the participant on UDP over the host's address only, discovering the others
// by initial peers (every host's address) or as a client of the discovery server; and, with a
// server, `discovery_server.xml` (for fast-discovery-server -x). Returns host name -> file.
// Throws InputError when `base` is not a profiles file with the participant profile
// "echelon.participant".
std::map<std::string, std::string> write_host_profiles(const HostsFile& hosts,
                                                       const std::string& base,
                                                       const std::string& dir);

}  // namespace echelon
