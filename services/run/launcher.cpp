#include "launcher.hpp"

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
#include <thread>
#include <vector>

#include "echelon/common/dds.hpp"
#include "echelon/common/error.hpp"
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
  std::vector<std::string> args;
  int restarts = 0;
};

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("cannot start " + args[1]);
  return pid;
}

// Reaps children that have exited; true when all of `which` are done.
bool reap(std::vector<Child>& children) {
  bool all = true;
  for (auto& c : children) {
    if (c.done) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
      c.done = true;
      c.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    } else {
      all = false;
    }
  }
  return all;
}

void terminate(std::vector<Child>& children, int signal) {
  for (auto& c : children)
    if (!c.done) kill(c.pid, signal);
}

int in_process(const Scenario& sc, const std::string& out) {
  const auto started = std::chrono::steady_clock::now();
  const auto rows = formation::run_in_process(
      sc.run, [&](double t) { log::debug("t = {:.1f} / {:.0f} s", t, sc.run.duration_s); },
      log::switch_outcome, log::fleet_event);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  results::write_trajectory((fs::path(out) / "trajectory.csv").string(), rows);
  results::write_metrics((fs::path(out) / "metrics.json").string(), sc, rows, "in-process");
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

int run(const Options& o) {
  // Resolve once (random poses drawn with the seed), write it, and run from what was written:
  // every process, and an in-process rerun, reads the same file.
  const Scenario original = load_scenario(o.scenario, o.seed);
  if (o.in_process && original.network_model == "transport")
    throw InputError(o.scenario + ": network.model: transport impairs the DDS datagrams: run it "
                                  "over DDS (without --in-process), or use model: sim");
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
  // Two runs on one domain would take each other's plans and ticks: a domain in use is
  // refused (given) or skipped (picked).
  std::uint32_t domain = o.domain ? o.domain : dds::pick_domain();
  for (int tries = 0;; ++tries) {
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
    auto heard = dds::participants_on(domain, qos, std::chrono::milliseconds(1500), of_a_run);
    std::set<std::string> others;
    for (const auto& n : heard)
      if (of_a_run(n)) others.insert(n);
    if (others.empty()) break;
    std::string who;
    for (const auto& n : others) who += (who.empty() ? "" : ", ") + n;
    if (o.domain)
      throw InputError("--domain " + std::to_string(domain) + " is in use (participants: " + who +
                       "): another run? Give another domain, or none to have one picked");
    if (tries == 10) throw InputError("no free DDS domain found (the last tried: " + std::to_string(domain) + ")");
    log::info("domain {} is in use ({}): trying {}", domain, who, domain % dds::kMaxDomain + 1);
    domain = domain % dds::kMaxDomain + 1;
  }
  auto common = [&](const std::string& service) {
    return std::vector<std::string>{"echelon",   "--log-level", o.log_level, service,
                                    "--scenario", resolved,      "--domain",  std::to_string(domain),
                                    "--qos",      qos};
  };
  std::vector<Child> children;
  auto start = [&](const std::string& name, std::vector<std::string> args) {
    children.push_back({name, spawn(args), -1, false, args, 0});
  };
  dds::install_stop_handlers();
  name_as_launcher();
  log::info("scenario '{}' over DDS on domain {}: {} robots, {} s ({})", sc.name, domain,
            sc.run.robots.size(), sc.run.duration_s,
            sc.mode == TimingMode::kLockstep ? "lockstep" : "real time");
  auto record = common("record");
  record.insert(record.end(), {"--out", o.out});
  if (o.mcap) record.push_back("--mcap");
  start("record", record);
  start("manager", common("manager"));
  for (const auto& r : sc.run.robots) {
    auto args = common("robot");
    args.insert(args.end(), {"--id", std::to_string(r.id)});
    start("robot " + std::to_string(r.id), args);
  }
  auto sim = common("sim");
  sim.insert(sim.end(), {"--checkpoint", o.out});
  start("sim", sim);

  // The run ends when the simulator and the recorder have exited; the others follow.
  const double limit = o.timeout_s > 0 ? o.timeout_s : 120.0 + 10.0 * sc.run.duration_s;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<long>(limit * 1000));
  bool interrupted = false, timed_out = false;
  constexpr int kRestarts = 3;  // of each service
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
      const bool died = is_sim ? service.status > 128 && service.status != 130 : service.status != 0;
      if (!service.done || !died || (!is_sim && children.back().done) || dds::g_stop ||
          service.restarts >= kRestarts)
        continue;
      ++service.restarts;
      log::warn("the {} died (status {}): starting it again ({} of {} restarts)",
                service.name == "record" ? "recorder" : service.name == "sim" ? "simulator" : service.name,
                service.status, service.restarts, kRestarts);
      // The dead one's shared-memory segments go; the new one takes ports of its own
      // (--resume, dds.hpp).
      std::system("fastdds shm clean >/dev/null 2>&1");
      auto again = service.args;
      if (std::find(again.begin(), again.end(), "--resume") == again.end()) again.push_back("--resume");
      service = {service.name, spawn(again), -1, false, again, service.restarts};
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
