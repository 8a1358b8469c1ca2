#include "launcher.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <thread>
#include <vector>

#include "echelon/common/dds.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/hosts.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/results.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/common/switch_log.hpp"

extern char** environ;

namespace echelon::run {

namespace fs = std::filesystem;

namespace {

struct Child {
  std::string name;
  pid_t pid = -1;
  int status = -1;
  bool done = false;
  std::vector<std::string> args;  // "echelon" and its arguments, or another program's
  int restarts = 0;
  std::vector<std::string> prefix;  // the host's exec prefix (ip netns exec NS): empty, here
  bool echelon = true;              // false: args[0] is a program on the PATH
  std::string host;                 // its host's name in the host file, if any
  std::string output;               // a file for its stdout (the discovery server's banner)
};

// Starts this executable (or another program) with the child's arguments, through its host's
// exec prefix if it has one; the prefix must run the command in place (exec), so that the
// process stays this launcher's child.
pid_t spawn(const Child& c) {
  std::vector<std::string> line = c.prefix;
  std::string program = c.echelon ? "/proc/self/exe" : c.args[0];
  if (!c.prefix.empty()) {
    program = c.prefix[0];
    line.push_back(c.echelon ? fs::read_symlink("/proc/self/exe").string() : c.args[0]);
    line.insert(line.end(), c.args.begin() + 1, c.args.end());
  } else {
    line = c.args;
  }
  std::vector<char*> argv;
  for (const auto& a : line) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!c.output.empty()) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, c.output.c_str(),
                                     O_WRONLY | O_CREAT | O_APPEND, 0644);
    // and it works in that file's folder (a discovery server's backup files go there)
    posix_spawn_file_actions_addchdir_np(&actions, fs::path(c.output).parent_path().c_str());
  }
  pid_t pid = -1;
  const bool search = !c.prefix.empty() || !c.echelon;
  const int failed = (search ? posix_spawnp : posix_spawn)(&pid, program.c_str(), &actions, nullptr,
                                                           argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (failed) throw std::runtime_error("cannot start " + c.name + " (" + program + ")");
  return pid;
}

// Reaps a child that has exited; true once it is done.
bool reap(Child& c) {
  if (c.done) return true;
  int status = 0;
  if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
    c.done = true;
    c.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  return c.done;
}

// Reaps children that have exited; true when all are done.
bool reap(std::vector<Child>& children) {
  bool all = true;
  for (auto& c : children) all = reap(c) && all;
  return all;
}

void terminate(std::vector<Child>& children, int signal) {
  for (auto& c : children)
    if (!c.done) kill(c.pid, signal);
}

int in_process(const Scenario& sc, const std::string& out) {
  const auto started = std::chrono::steady_clock::now();
  experiment::RunTally tally = results::tally_for(sc);
  const auto rows = experiment::run_in_process(
      sc.run, [&](double t) { log::debug("t = {:.1f} / {:.0f} s", t, sc.run.duration_s); },
      log::switch_outcome, log::fleet_event,
      [&](const std::vector<formation::Arrival>& arrivals) { tally.add(arrivals); });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  results::write_trajectory((fs::path(out) / "trajectory.csv").string(), rows);
  for (const auto& r : rows) tally.add(r);
  results::write_metrics((fs::path(out) / "metrics.json").string(), sc, tally, "in-process");
  log::info("in process: {:.0f} s simulated in {:.2f} s; results in {}", sc.run.duration_s, wall,
            out);
  return 0;
}

}  // namespace

bool launcher_gone() {
  const char* named = std::getenv(kLauncherPidVariable);
  if (!named || !*named) return false;
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  // The launcher may have died between our start and the prctl: then nobody would tell us.
  return std::to_string(getppid()) != named;
}

void name_as_launcher() { setenv(kLauncherPidVariable, std::to_string(getpid()).c_str(), 1); }

int run(const Options& given) {
  // Absolute: the discovery server runs in its log's folder (its backup files go there), and
  // the paths handed to children must not depend on where they run.
  Options o = given;
  if (!o.out.empty()) o.out = fs::absolute(o.out).lexically_normal().string();
  // Resolve once (random poses drawn with the seed), write it, and run from what was written:
  // every process, and an in-process rerun, reads the same file.
  const Scenario original = load_scenario(o.scenario, o.seed);
  if (o.in_process && original.network_model == "transport")
    throw InputError(o.scenario +
                     ": network.model: transport impairs the DDS datagrams: run it "
                     "over DDS (without --in-process), or use model: sim");
  if (const auto why = o.in_process ? std::nullopt : too_large_for_dds(original))
    throw InputError(o.scenario + ": " + *why);
  fs::create_directories(o.out);
  const std::string resolved = (fs::path(o.out) / "scenario.yaml").string();
  {
    std::ofstream f(resolved);
    f << original.resolved_yaml;
    if (!f) throw InputError(resolved + ": cannot write");
  }
  const Scenario sc = load_scenario(resolved);
  if (o.in_process) return in_process(sc, o.out);

  const std::string qos = dds::profiles_file(o.qos);
  // Spread over hosts, every service gets its host's profile (UDP on its address only) and is
  // started through its host's exec prefix.
  std::optional<HostsFile> hosts;
  std::map<std::string, std::string> host_qos;
  if (!o.hosts.empty()) {
    std::vector<std::uint32_t> ids;
    for (const auto& r : sc.run.robots) ids.push_back(r.id);
    hosts = load_hosts(o.hosts, ids);
    if (hosts->discovery == Discovery::kServer && !dds::security_dir().empty())
      throw InputError(o.hosts +
                       ": discovery: server with --security: Fast DDS 2.9 has no secure "
                       "discovery server (it came in 2.10); use discovery: peers");
    host_qos = write_host_profiles(*hosts, qos, (fs::path(o.out) / "hosts").string());
  }
  const auto host_of = [&](const std::string& service, std::uint32_t robot) -> const Host* {
    if (!hosts) return nullptr;
    return service == "robot" ? &hosts->host_of_robot(robot) : &hosts->host_of(service);
  };
  std::uint32_t domain = o.domain ? o.domain : dds::pick_domain();
  if (hosts) {
    // The hosts' participants are on the hosts' networks, not necessarily on this one's.
    log::info(
        "--hosts: domain {} is not probed for another run (two runs on one discovery "
        "server or domain would mix)",
        domain);
  }
  // Two runs on one domain would take each other's plans and ticks: a domain in use is
  // refused (given) or skipped (picked).
  for (int tries = 0; !hosts; ++tries) {
    // A run is made of echelon's services. Observers take no plan and no tick: a monitor, a
    // ROS 2 bridge or a status probe waiting for the run (or left from the last one) does not
    // make the domain busy, nor does another program's participant (a ROS 2 node reading the
    // bridge's topics); another launcher's probe does (two runs starting at once). The probe
    // listens up to 1.5 s, less once it hears a run: under load a 0.6 s probe heard nothing of
    // a run in full swing (CI), and the second run took the first one's ticks.
    const std::set<std::string> observers{"echelon.monitor", "echelon.status", "echelon.operator",
                                          "echelon.ros2_bridge"};
    const auto of_a_run = [&](const std::string& name) {
      return name.rfind("echelon.", 0) == 0 && !observers.count(name);
    };
    // (Secure: 5 s, since only a participant that authenticated counts, and a handshake under
    // load takes seconds.)
    const auto listen = std::chrono::milliseconds(dds::security_dir().empty() ? 1500 : 5000);
    auto heard = dds::participants_on(domain, qos, listen, of_a_run);
    std::set<std::string> others;
    for (const auto& n : heard)
      if (of_a_run(n)) others.insert(n);
    if (others.empty()) break;
    std::string who;
    for (const auto& n : others) who += (who.empty() ? "" : ", ") + n;
    if (o.domain)
      throw InputError("--domain " + std::to_string(domain) + " is in use (participants: " + who +
                       "): another run? Give another domain, or none to have one picked");
    if (tries == 10)
      throw InputError("no free DDS domain found (the last tried: " + std::to_string(domain) + ")");
    log::info("domain {} is in use ({}): trying {}", domain, who, domain % dds::kMaxDomain + 1);
    domain = domain % dds::kMaxDomain + 1;
  }
  // `service` as the host file names it (recorder) and as the command does (record).
  const auto common = [&](const std::string& service, const std::string& command,
                          std::uint32_t robot = 0) {
    const Host* host = host_of(service, robot);
    Child c;
    c.args = {"echelon",    "--log-level",
              o.log_level,  command,
              "--scenario", resolved,
              "--domain",   std::to_string(domain),
              "--qos",      host ? host_qos.at(host->name) : qos};
    if (o.startup_timeout_s > 0)
      c.args.insert(c.args.end(), {"--startup-timeout", std::to_string(o.startup_timeout_s)});
    if (host) {
      c.prefix = host->exec;
      c.host = host->name;
    }
    return c;
  };
  std::vector<Child> children;  // record, manager, the robots, the simulator
  const auto start = [&](const std::string& name, Child c) {
    c.name = name;
    c.pid = spawn(c);
    if (!c.host.empty()) log::info("{} on host {}", name, c.host);
    children.push_back(std::move(c));
  };
  dds::install_stop_handlers();
  name_as_launcher();
  log::info("scenario '{}' over DDS on domain {}: {} robots, {} s ({})", sc.name, domain,
            sc.run.robots.size(), sc.run.duration_s,
            sc.mode == TimingMode::kLockstep ? "lockstep" : "real time");
  // The discovery server first: clients that start before it retry until it answers.
  std::optional<Child> server;
  if (hosts && hosts->discovery == Discovery::kServer) {
    const Host& at = hosts->host_of("discovery_server");
    server.emplace();
    server->name = "discovery server";
    // (setpriv: it dies with the launcher, as the echelon services do by launcher_gone)
    server->args = {"setpriv", "--pdeathsig",
                    "TERM",    "fast-discovery-server",
                    "-x",      host_qos.at("discovery_server")};
    server->echelon = false;
    server->prefix = at.exec;
    server->host = at.name;
    server->output = (fs::path(o.out) / "hosts" / "discovery_server.log").string();
    server->pid = spawn(*server);
    log::info("discovery server on host {} ({}:{}), pid {}", at.name, at.address,
              hosts->server_port, server->pid);
  }
  auto record = common("recorder", "record");
  record.args.insert(record.args.end(), {"--out", o.out});
  if (o.mcap) record.args.push_back("--mcap");
  start("record", record);
  start("manager", common("manager", "manager"));
  // The robots' agents, --robots-per-process to a process (in the scenario's order), never
  // two hosts' in one.
  std::vector<std::vector<std::uint32_t>> groups;
  std::map<std::string, std::size_t> filling;  // host -> its group still filling
  for (const auto& r : sc.run.robots) {
    const Host* at = hosts ? &hosts->host_of_robot(r.id) : nullptr;
    const std::string host = at ? at->name : "";
    // (A host's own robots_per_process, else the run's.)
    const int per_process =
        at && at->robots_per_process > 0 ? at->robots_per_process : o.robots_per_process;
    const auto it = filling.find(host);
    if (it == filling.end() || groups[it->second].size() >= static_cast<std::size_t>(per_process)) {
      groups.emplace_back();
      filling[host] = groups.size() - 1;
    }
    groups[filling[host]].push_back(r.id);
  }
  for (const auto& group : groups) {
    if (group.size() == 1) {
      auto robot = common("robot", "robot", group[0]);
      robot.args.insert(robot.args.end(), {"--id", std::to_string(group[0])});
      start("robot " + std::to_string(group[0]), robot);
      continue;
    }
    std::string ids;
    for (const auto id : group) ids += (ids.empty() ? "" : ",") + std::to_string(id);
    auto robots = common("robot", "robots", group[0]);
    robots.args.insert(robots.args.end(), {"--ids", ids});
    start("robots " + ids, robots);
  }
  auto sim = common("sim", "sim");
  sim.args.insert(sim.args.end(), {"--checkpoint", o.out});
  start("sim", sim);

  // The run ends when the simulator and the recorder have exited; the others follow.
  // A longer start-up wait than the services' 30 s adds three such waits (a service waits for
  // several things in turn).
  const double limit = o.timeout_s > 0 ? o.timeout_s
                                       : 120.0 + 3.0 * std::max(0.0, o.startup_timeout_s - 30.0) +
                                             10.0 * sc.run.duration_s;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(static_cast<long>(limit * 1000));
  bool interrupted = false, timed_out = false;
  constexpr int kRestarts = 3;  // of each service
  constexpr auto kServerLease = std::chrono::seconds(kDiscoveryServerLeaseS);
  std::chrono::steady_clock::time_point server_died;
  while (true) {
    reap(children);
    // A service that died while the simulator runs is started again: the recorder resumes the
    // trajectory (the ticks it missed are a gap in the recording), the manager takes the plans
    // in force from the simulator, a robot's agent joins the running fleet (the supervisor
    // gives it its slot back once it commands again).
    // The simulator, killed by a signal, goes on from its checkpoint (one that exits with a
    // status has decided to: a start-up that failed, say, would only fail again).
    for (std::size_t c = 0; c < children.size(); ++c) {
      Child& service = children[c];  // record, manager, the robots, the simulator
      const bool is_sim = c + 1 == children.size();
      const bool died =
          is_sim ? service.status > 128 && service.status != 130 : service.status != 0;
      if (!service.done || !died || (!is_sim && children.back().done) || dds::g_stop ||
          service.restarts >= kRestarts)
        continue;
      ++service.restarts;
      log::warn("the {} died (status {}): starting it again ({} of {} restarts)",
                service.name == "record" ? "recorder"
                : service.name == "sim"  ? "simulator"
                                         : service.name,
                service.status, service.restarts, kRestarts);
      // The dead one's shared-memory segments go; the new one takes ports of its own
      // (--resume, dds.hpp).
      std::system("fastdds shm clean >/dev/null 2>&1");
      if (std::find(service.args.begin(), service.args.end(), "--resume") == service.args.end())
        service.args.push_back("--resume");
      service.done = false;
      service.status = -1;
      service.pid = spawn(service);
    }
    // The discovery server holds nothing of the run's own: the clients tell a new one what they
    // have. But only once their lease of the old one has run out (4 s, hosts.hpp): a server
    // back sooner, with the same GUID, renews that lease, and they never tell it anything (a
    // newcomer would find nobody through it). The others talk directly meanwhile.
    if (server && !dds::g_stop && !children.back().done) {
      if (!server->done && reap(*server)) {
        server_died = std::chrono::steady_clock::now();
        log::warn("the discovery server died (status {}){}", server->status,
                  server->restarts < kRestarts
                      ? ": starting it again once the clients' lease of it has run out"
                      : "");
      }
      if (server->done && server->restarts < kRestarts &&
          std::chrono::steady_clock::now() - server_died > kServerLease + std::chrono::seconds(1)) {
        ++server->restarts;
        log::warn("the discovery server starts again ({} of {} restarts)", server->restarts,
                  kRestarts);
        server->done = false;
        server->status = -1;
        server->pid = spawn(*server);
      }
    }
    const Child& recorder = children.front();
    const bool core_done = recorder.done && children.back().done;  // record, sim
    if (core_done) break;
    if (dds::g_stop && !interrupted) {
      interrupted = true;
      log::warn("interrupted: stopping every process");
      terminate(children, SIGTERM);
    }
    if (std::chrono::steady_clock::now() > deadline) {
      log::error("the run did not finish within {:g} s: stopping it (--timeout)", limit);
      terminate(children, dds::kTimeoutSignal);  // the recorder marks the run "timeout"
      timed_out = true;
      break;
    }
    // A failed simulator ends the run at once.
    if (children.back().done && children.back().status != 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // Give the others a moment to finish on their own, then stop them.
  const auto grace = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!reap(children) && std::chrono::steady_clock::now() < grace)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  terminate(children, SIGTERM);
  const auto hard = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!reap(children) && std::chrono::steady_clock::now() < hard)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  bool killed = false;
  for (auto& c : children)
    if (!c.done) {
      kill(c.pid, SIGKILL);
      waitpid(c.pid, nullptr, 0);
      killed = true;
      c.done = true;
      c.status = 137;
    }
  if (killed) std::system("fastdds shm clean >/dev/null 2>&1");  // segments of killed processes
  if (server && !reap(*server)) {  // last: the others may need it to the end
    kill(server->pid, SIGTERM);
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(3);
    while (!reap(*server) && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!server->done) {
      kill(server->pid, SIGKILL);
      waitpid(server->pid, nullptr, 0);
    }
  }

  // Killed for good, the recorder wrote no metrics: they are made here from what it had
  // flushed, marked as such.
  if (const Child& recorder = children.front(); recorder.status != 0 && recorder.status != 130)
    results::recover(o.out, sc, "recorder lost");
  int worst = 0;
  for (const auto& c : children)
    if (c.status == 130 && (interrupted || timed_out)) {
      log::info("{} stopped", c.name);  // 130: it obeyed the stop
    } else if (c.status != 0) {
      log::error("{} exited with status {}", c.name, c.status);
      worst = worst ? worst : c.status;
    }
  // Distinct exit statuses: 124 a timeout (as timeout(1)), 130 an interrupt.
  if (timed_out) {
    log::error("timed out: partial results in {}", o.out);
    return kTimeoutExit;
  }
  if (interrupted) {
    log::warn("interrupted: partial results in {}", o.out);
    return 130;
  }
  if (worst == 0) log::info("results in {}", o.out);
  return worst;
}

}  // namespace echelon::run
