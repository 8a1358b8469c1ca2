// echelon deploy compose: a folder from which docker-compose (v1, Debian's) or `docker compose`
// (v2) runs a scenario with one container per service (docs/deployment.md). The folder holds
// everything the containers mount: the resolved scenario with its rules and formations, the
// QoS profiles, and the results folder the recorder writes into.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace echelon::deploy {

struct ComposeOptions {
  std::string scenario;
  std::string out;
  std::string network = "host";     // host (loopback and shared memory, ipc: host) or bridge
  std::string discovery = "peers";  // bridge: peers or server (a discovery server container)
  std::string image = "echelon:latest";
  std::string subnet = "10.78.0";  // bridge: the containers' /24, .1 is the gateway
  std::uint32_t domain = 7;
  std::string qos;  // the profiles the containers' are made from (default: the project's)
  std::string log_level = "info";
  bool mcap = false;
  std::string security;  // a folder of deploy/security/make-pki.sh: each container mounts the
                         // CAs, the governance and its own identity only
  std::optional<std::uint64_t> seed;
};

// Writes OUT/docker-compose.yml, OUT/scenario.yaml (resolved; its rules and formations copied
// beside it), OUT/qos/ and OUT/results/. Throws InputError on a bad option or scenario.
void write_compose(const ComposeOptions& o);

}  // namespace echelon::deploy
