// How long discovery takes, and what it sends: N robot-like participants, each its own process
// with a robot's endpoints (pose writer in its partition and pose reader of every robot's, as
// `echelon robot` has them, plus its torque and link writers and world and plan readers), all
// started at once on one host (UDP on 127.0.0.1, no shared memory: the per-host profile of
// `echelon run --hosts`). Discovery is done for a participant when its pose reader has matched
// all N pose writers and its pose writer all N readers; the run is done when every participant
// is. The traffic is what crossed the loopback interface meanwhile (run it inside a private
// network namespace: scripts/netns-run; bench/discovery.sh does).
//
//   bench_discovery BASE_PROFILES DOMAIN N simple|multicast|server OUT_DIR
// (simple: initial peers on 127.0.0.1, participant ids 0-99 probed, as the host profiles have
// it where there is no multicast; multicast: SPDP over multicast only)
// prints: participants mode all_matched_ms median_matched_ms datagrams bytes
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "echelon.h"
#include "echelon/common/dds.hpp"
#include "echelon/common/endpoints.hpp"
#include "echelon/common/hosts.hpp"
#include "echelonPubSubTypes.h"

namespace edds = echelon::dds;
namespace msg = echelon::msg;
using Clock = std::chrono::steady_clock;

namespace {

// Loopback's sent datagrams and bytes, of this network namespace (/proc/net/dev is per
// namespace; /sys/class/net is the one sysfs was mounted in).
std::pair<std::uint64_t, std::uint64_t> loopback_sent() {
  std::ifstream f("/proc/net/dev");
  std::string line;
  while (std::getline(f, line)) {
    const auto colon = line.find(':');
    if (colon == std::string::npos || line.substr(0, colon).find("lo") == std::string::npos ||
        line.substr(0, colon).find_first_not_of(" lo") != std::string::npos)
      continue;
    std::istringstream fields(line.substr(colon + 1));
    std::uint64_t v[10] = {};
    for (auto& x : v)
      fields >>
          x;  // rx: bytes packets errs drop fifo frame compressed multicast; tx: bytes packets
    return {v[9], v[8]};
  }
  return {0, 0};
}

// One robot-like participant: reports, on `report`, the ms from t0 until it matched everyone,
// then stays until SIGTERM so that the others can match it.
[[noreturn]] void member(const std::string& profiles, std::uint32_t domain, int n, int index,
                         Clock::time_point t0, int report) {
  int status = 1;
  try {
    edds::Participant p(domain, profiles, "echelon.robot." + std::to_string(index));
    auto* pose = p.topic<msg::RobotPosePubSubType>(edds::kPose.topic);
    auto* torque = p.topic<msg::WheelTorquePubSubType>(edds::kTorque.topic);
    auto* world = p.topic<msg::WorldStatePubSubType>(edds::kWorld.topic);
    auto* plan = p.topic<msg::FormationPlanPubSubType>(edds::kPlan.topic);
    auto* link = p.topic<msg::LinkStatusPubSubType>(edds::kLinks.topic);
    constexpr auto realtime = edds::Mode::kRealtime;
    const std::string own = edds::robot_partition(static_cast<std::uint32_t>(index));
    auto* pose_writer = p.writer(pose, edds::profile(edds::kPose, realtime), nullptr, own);
    auto* pose_reader =
        p.reader(pose, edds::profile(edds::kPose, realtime), nullptr, edds::kAllRobotsPartition);
    p.writer(torque, edds::profile(edds::kTorque, realtime), nullptr, own);
    p.writer(link, edds::profile(edds::kLinks), nullptr, own);
    p.reader(world, edds::profile(edds::kWorld, realtime));
    p.reader(plan, edds::profile(edds::kPlan));
    edds::fdds::PublicationMatchedStatus pub;
    edds::fdds::SubscriptionMatchedStatus sub;
    while (!edds::g_stop) {
      pose_writer->get_publication_matched_status(pub);
      pose_reader->get_subscription_matched_status(sub);
      if (pub.current_count >= n && sub.current_count >= n) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    const std::string line = std::to_string(ms) + "\n";
    if (write(report, line.data(), line.size()) < 0) _exit(1);
    while (!edds::g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    status = 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "member %d: %s\n", index, e.what());
  }
  _exit(status);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s BASE_PROFILES DOMAIN N simple|multicast|server OUT_DIR\n",
                 argv[0]);
    return 2;
  }
  const std::string base = argv[1], mode = argv[4], dir = argv[5];
  const auto domain = static_cast<std::uint32_t>(std::stoul(argv[2]));
  const int n = std::stoi(argv[3]);
  // The profiles of one host at 127.0.0.1, as `echelon run --hosts` writes them.
  echelon::HostsFile hosts;
  hosts.file = "bench_discovery";
  hosts.discovery = mode == "server" ? echelon::Discovery::kServer : echelon::Discovery::kPeers;
  hosts.server_port = static_cast<std::uint16_t>(11811 + domain);
  hosts.hosts.push_back({"bench", "127.0.0.1", {}, {"discovery_server"}, {}});
  if (hosts.discovery == echelon::Discovery::kPeers) hosts.hosts.back().services.clear();
  const auto files = echelon::write_host_profiles(hosts, base, dir);
  if (mode == "multicast") {
    // Simple discovery as on a LAN: announcements to the SPDP multicast group only (loopback
    // needs its MULTICAST flag: bench/discovery.sh sets it), no initial peers.
    std::ifstream in(files.at("bench"));
    std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto from = xml.find("<initialPeersList>"), to = xml.find("</initialPeersList>");
    if (from == std::string::npos || to == std::string::npos) return 1;
    xml.erase(from, to + std::strlen("</initialPeersList>") - from);
    std::ofstream(files.at("bench")) << xml;
  }

  pid_t server = -1;
  if (hosts.discovery == echelon::Discovery::kServer) {
    server = fork();
    if (server == 0) {
      std::freopen("/dev/null", "w", stdout);
      execlp("fast-discovery-server", "fast-discovery-server", "-x",
             files.at("discovery_server").c_str(), nullptr);
      _exit(127);
    }
    std::this_thread::sleep_for(
        std::chrono::milliseconds(500));  // listening before the clients come
  }
  int pipefd[2];
  if (pipe(pipefd) != 0) return 1;
  const auto [packets0, bytes0] = loopback_sent();
  const auto t0 = Clock::now();
  std::vector<pid_t> members;
  for (int i = 0; i < n; ++i) {
    const pid_t pid = fork();
    if (pid == 0) {
      close(pipefd[0]);
      edds::install_stop_handlers();
      member(files.at("bench"), domain, n, i, t0, pipefd[1]);
    }
    members.push_back(pid);
  }
  close(pipefd[1]);
  std::vector<double> matched;
  FILE* in = fdopen(pipefd[0], "r");
  double ms = 0;
  while (static_cast<int>(matched.size()) < n && std::fscanf(in, "%lf", &ms) == 1)
    matched.push_back(ms);
  const auto [packets1, bytes1] = loopback_sent();
  const std::uint64_t packets = packets1 - packets0, bytes = bytes1 - bytes0;
  for (const pid_t pid : members) kill(pid, SIGTERM);
  int failed = 0;
  for (const pid_t pid : members) {
    int status = 0;
    waitpid(pid, &status, 0);
    failed += !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  if (server > 0) {
    kill(server, SIGTERM);
    waitpid(server, nullptr, 0);
  }
  if (static_cast<int>(matched.size()) < n) {
    std::fprintf(stderr, "%d of %d participants matched everyone\n",
                 static_cast<int>(matched.size()), n);
    return 1;
  }
  // After it matched everyone, a participant's teardown does not change what was measured
  // (one of 64 once aborted on an assertion inside Fast DDS 2.9, PDP.cpp:1140): said, not fatal.
  if (failed)
    std::fprintf(stderr, "%d of %d participants failed as they were stopped\n", failed, n);
  std::sort(matched.begin(), matched.end());
  std::printf("%d %s %.1f %.1f %llu %llu\n", n, mode.c_str(), matched.back(),
              matched[matched.size() / 2], static_cast<unsigned long long>(packets),
              static_cast<unsigned long long>(bytes));
  return 0;
}
