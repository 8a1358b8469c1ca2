// echelon run: the main job. Resolves the scenario, then runs it either in this process or as
// separate processes over DDS (simulator, manager, recorder, one agent per robot), and writes
// the results folder.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace echelon::run {

struct Options {
  std::string scenario;
  std::string out;
  bool in_process = false;
  bool mcap = false;         // the recorder writes run.mcap too
  std::uint32_t domain = 0;  // 0: pick one
  std::string qos;
  std::string hosts;  // a host file (echelon/common/hosts.hpp): services spread over hosts
  std::string log_level = "info";
  double timeout_s = 0.0;      // 0: duration-based
  int robots_per_process = 1;  // agents per robot process (echelon robots), never across hosts
  std::optional<std::uint64_t> seed;  // replaces the scenario's
  // Each service's wait for the others (discovery): 0 keeps the services' default (30 s).
  double startup_timeout_s = 0.0;
};

// Exit status of a run stopped at its --timeout (as timeout(1)); an interrupt exits 130.
constexpr int kTimeoutExit = 124;

// The environment variable through which a launcher (echelon run, echelon sweep) names itself
// to its children: a child started with it dies with that launcher (launcher_gone).
constexpr const char* kLauncherPidVariable = "ECHELON_LAUNCHER_PID";
// Children call this first: once their launcher is gone (even SIGKILLed) they get SIGTERM and
// stop as on Ctrl-C; a launcher that died before the call means stop now (true).
bool launcher_gone();
// A launcher calls this before it starts children.
void name_as_launcher();

int run(const Options& o);

}  // namespace echelon::run
