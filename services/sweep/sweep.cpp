#include "sweep.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "../run/launcher.hpp"
#include "echelon/common/dds.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/results.hpp"
#include "echelon/common/scenario.hpp"

extern char** environ;

namespace echelon::sweep {

namespace fs = std::filesystem;

std::vector<double> parse_list(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end || !std::isfinite(v) || v < 0.0)
      throw InputError(what + ": '" + item + "' is not a non-negative number");
    out.push_back(v);
  }
  if (out.empty()) throw InputError(what + ": empty list");
  return out;
}

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::uint64_t> out;
  std::stringstream ss(text);
  std::string item;
  const auto number = [&](const std::string& s) {
    char* end = nullptr;
    if (s.empty() || s[0] == '-')
      throw InputError("--seeds: '" + text + "' is not seeds (1-20 or 1,4,9)");
    const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
    if (*end) throw InputError("--seeds: '" + text + "' is not seeds (1-20 or 1,4,9)");
    return static_cast<std::uint64_t>(v);
  };
  while (std::getline(ss, item, ',')) {
    const auto dash = item.find('-', 1);
    if (dash == std::string::npos) {
      out.push_back(number(item));
      continue;
    }
    const std::uint64_t a = number(item.substr(0, dash)), b = number(item.substr(dash + 1));
    if (b < a || b - a > 100000) throw InputError("--seeds: bad range '" + item + "'");
    for (std::uint64_t s = a; s <= b; ++s) out.push_back(s);
  }
  if (out.empty()) throw InputError("--seeds: empty");
  return out;
}

namespace {

struct Job {
  double delay_ms, loss;
  std::uint64_t seed;
  bool compensation;
};

struct Result {
  Job job;
  std::vector<std::pair<std::uint32_t, double>> rms_after;  // per follower
  double formation_rms = 0, worst_final = 0, worst_settling = 0, clearance = 0;
  bool contact = false, switch_done = true;
  double switch_completion_s = std::numeric_limits<double>::quiet_NaN();
  // Transport cells: what the robots measured on their links (means over the links).
  double measured_latency_ms = std::numeric_limits<double>::quiet_NaN();
  double measured_loss = std::numeric_limits<double>::quiet_NaN();
};

// The cell's delay and loss on every robot-to-robot link; the scenario's jitter and noise
// stay, bursts give way to the cell's Bernoulli loss.
void apply(const Job& job, Scenario& sc) {
  auto& links = sc.run.network.links;
  if (links.empty()) links.push_back({});
  for (auto& l : links) {
    l.impairment.delay_ms = job.delay_ms;
    l.impairment.loss = job.loss;
    l.impairment.burst.reset();
  }
  for (auto& a : sc.run.agents) {
    if (!job.compensation)
      a.compensation.reset();
    else if (!a.compensation)
      a.compensation.emplace();
  }
}

// The same cell as a scenario file for a real-time run over DDS with the transport model: the
// edits of apply() made to the resolved scenario, at 1 x real time (the wire delays in wall
// time: only at 1 x is that the cell's delay in sim time).
std::string transport_cell(const Job& job, const Scenario& sc) {
  YAML::Node root = YAML::Load(sc.resolved_yaml);
  root["timing"]["mode"] = "realtime";
  root["timing"]["realtime_factor"] = 1;
  if (!root["network"]) root["network"] = YAML::Node(YAML::NodeType::Map);
  YAML::Node net = root["network"];
  net["model"] = "transport";
  if (!net["links"] || net["links"].size() == 0) {
    YAML::Node every(YAML::NodeType::Map);
    every["from"] = "*";
    every["to"] = "*";
    net["links"].push_back(every);
  }
  for (YAML::Node l : net["links"]) {
    l["delay_ms"] = job.delay_ms;
    l["loss"] = job.loss;
    l.remove("burst");
  }
  if (!job.compensation)
    net.remove("compensation");
  else if (!net["compensation"])
    net["compensation"]["max_age_s"] = formation::CompensationParams{}.max_age_s;
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << root;
  return std::string(out.c_str()) + "\n";
}

Result measure(const Job& job, const Scenario& sc,
               const std::vector<experiment::TrajectoryRow>& rows) {
  experiment::RunTally tally(sc.run.leader_id, sc.metrics);
  for (const auto& row : rows) tally.add(row);
  const auto metrics = tally.robots();
  Result r{job, {}};
  double sum = 0;
  int followers = 0;
  for (const auto& m : metrics) {
    if (m.leader) continue;
    r.rms_after.emplace_back(m.robot, m.rms_error_after_m);
    sum += m.rms_error_after_m * m.rms_error_after_m;
    ++followers;
    r.worst_final = std::max(r.worst_final, m.final_error_m);
    r.worst_settling = std::max(r.worst_settling, m.settling_time_s);
  }
  r.formation_rms = followers ? std::sqrt(sum / followers) : 0.0;
  r.clearance = tally.clearance().distance_m;
  r.contact = tally.contact().distance_m <= 0.0;
  // The last scheduled switch: how long after it every follower was within the settling
  // threshold for good (NaN without a switch).
  double last_switch = 0;
  for (const auto& p : sc.run.plans) last_switch = std::max(last_switch, p.switch_time_s);
  if (last_switch > 0) {
    r.switch_completion_s = r.worst_settling - last_switch;
    r.switch_done = r.worst_settling < sc.run.duration_s - 1e-9;
  }
  return r;
}

Result run_in_process(Scenario sc, const Job& job) {
  apply(job, sc);
  return measure(job, sc, experiment::run_in_process(sc.run));
}

std::string cell_name(const Job& job) {
  char b[96];
  std::snprintf(b, sizeof b, "d%g_l%g_s%llu_c%d", job.delay_ms, job.loss,
                static_cast<unsigned long long>(job.seed), job.compensation ? 1 : 0);
  return b;
}

// One cell over DDS: `echelon run` of the cell's scenario as a child process on its own domain
// (it inherits this process's network namespace), its log in the cell's folder; the cell is
// measured from the trajectory the recorder wrote, as an in-process cell is.
Result run_over_dds(const Scenario& sc, const Job& job, const Options& o, std::uint32_t domain) {
  const fs::path dir = fs::path(o.out) / "cells" / cell_name(job);
  fs::create_directories(dir);
  const std::string input = (dir / "cell.yaml").string(), log_file = (dir / "log.txt").string();
  {
    std::ofstream f(input);
    f << transport_cell(job, sc);
    if (!f) throw InputError(input + ": cannot write file");
  }
  std::vector<std::string> args = {"echelon",    "--log-level", "info",
                                   "run",        input,         "--out",
                                   dir.string(), "--domain",    std::to_string(domain)};
  if (!o.qos.empty()) args.insert(args.end(), {"--qos", o.qos});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 1, log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  pid_t pid = -1;
  const int failed = posix_spawn(&pid, "/proc/self/exe", &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (failed) throw InputError("cannot start echelon run for cell " + cell_name(job));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError("cell " + cell_name(job) + ": echelon run failed (" +
                     (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                        : "signal " + std::to_string(WTERMSIG(status))) +
                     "); its log: " + log_file);
  Result r = measure(job, sc, results::read_trajectory((dir / "trajectory.csv").string()));
  // metrics.json is JSON, which YAML reads.
  const YAML::Node m = YAML::LoadFile((dir / "metrics.json").string());
  double latency = 0, loss = 0;
  int n = 0;
  for (const auto& l : m["links"]) {
    if (!l["median_latency_ms"].IsScalar() || l["median_latency_ms"].Scalar() == "null") continue;
    latency += l["median_latency_ms"].as<double>(), loss += l["loss"].as<double>(), ++n;
  }
  if (n) r.measured_latency_ms = latency / n, r.measured_loss = loss / n;
  return r;
}

std::string fmt(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

int run(const Options& o) {
  if (o.model != "sim" && o.model != "transport")
    throw InputError("--model: must be sim or transport");
  const bool transport = o.model == "transport";
  if (o.compensation != "on" && o.compensation != "off" && o.compensation != "both")
    throw InputError("--compensation: must be on, off or both");
  for (double p : o.losses)
    if (p > 1.0) throw InputError("--loss: " + fmt(p) + " is a probability: at most 1");
  const Scenario first = load_scenario(o.scenario);  // refuse a bad file before any work
  if (first.run.network.radio)
    throw InputError(o.scenario +
                     ": network.model: ns3: its channel decides every delay and loss, "
                     "which a sweep sets per cell (tools/radio_study.py studies the channel)");
  if (!transport && first.mode != TimingMode::kLockstep)
    log::warn("sweep: the scenario's real-time timing is ignored: cells run in process, lockstep");
  if (transport && (first.mode != TimingMode::kRealtime || first.realtime_factor != 1.0))
    log::info("sweep: cells run over DDS in real time at 1 x (the wire delays in wall time)");
  const std::vector<std::uint64_t> seeds = o.seeds.empty() ? parse_seeds("1-20") : o.seeds;

  std::vector<Job> jobs;
  for (int c = 0; c < 2; ++c) {
    const bool comp = c == 1;
    if ((comp && o.compensation == "off") || (!comp && o.compensation == "on")) continue;
    for (double d : o.delays_ms)
      for (double p : o.losses)
        for (std::uint64_t s : seeds) jobs.push_back({d, p, s, comp});
  }
  fs::create_directories(o.out);
  // Real-time cells share the cores with their own five-plus processes: one at a time unless
  // asked, or the machine's load becomes part of the measured network.
  const int workers =
      std::max(1, o.jobs > 0  ? o.jobs
                  : transport ? 1
                              : static_cast<int>(std::thread::hardware_concurrency()));
  const std::uint32_t base_domain = o.domain ? o.domain : dds::pick_domain();
  if (transport && base_domain + workers - 1 > dds::kMaxDomain)
    throw InputError("--domain: cells use domains " + std::to_string(base_domain) + " to " +
                     std::to_string(base_domain + workers - 1) + "; at most " +
                     std::to_string(dds::kMaxDomain) + " fits the RTPS port formula");
  log::info("sweep of {}: {} delays x {} losses x {} seeds{} = {} runs, {} at a time{}", first.name,
            o.delays_ms.size(), o.losses.size(), seeds.size(),
            o.compensation == "both" ? " x 2 (compensation off, on)" : "", jobs.size(), workers,
            transport ? ", over DDS from domain " + std::to_string(base_domain) : " in process");
  if (transport) {
    dds::install_stop_handlers();
    run::name_as_launcher();  // a cell's run dies with the sweep
  }

  // Each seed's scenario is loaded once (starts drawn), every cell of it runs on a copy; a
  // transport cell's file is checked before any run starts.
  std::map<std::uint64_t, Scenario> scenario_of;
  for (std::uint64_t seed : seeds) scenario_of.emplace(seed, load_scenario(o.scenario, seed));
  if (transport) {
    const fs::path check = fs::path(o.out) / "cell-check.yaml";
    for (const Job& job : jobs) {
      std::ofstream(check) << transport_cell(job, scenario_of.at(job.seed));
      load_scenario(check.string());
    }
    fs::remove(check);
  }
  std::vector<Result> results(jobs.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex failure_mutex;
  std::string failure;
  const auto started = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w)
    pool.emplace_back([&, w] {
      for (std::size_t i; (i = next++) < jobs.size();) {
        try {
          const Scenario& sc = scenario_of.at(jobs[i].seed);
          results[i] = transport ? run_over_dds(sc, jobs[i], o, base_domain + w)
                                 : run_in_process(sc, jobs[i]);
          if (dds::g_stop) throw InputError("interrupted");
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(failure_mutex);
          failure = e.what();
          next = jobs.size();
        }
        ++done;
      }
    });
  // Progress on stderr while the workers run: a line redrawn on a terminal, a line per
  // finished run into a file.
  const bool terminal = isatty(STDERR_FILENO);
  std::size_t shown = 0;
  while (done < jobs.size() && failure.empty()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const std::size_t d = done;
    if (!terminal && d == shown) continue;
    shown = d;
    std::fprintf(stderr, "%ssweep: %zu / %zu runs (%.0f %%), %.0f s, about %.0f s left%s",
                 terminal ? "\r" : "", d, jobs.size(), 100.0 * d / jobs.size(), wall,
                 d ? wall * (jobs.size() - d) / d : 0.0, terminal ? "   " : "\n");
  }
  for (auto& t : pool) t.join();
  if (terminal) std::fprintf(stderr, "\n");
  if (!failure.empty()) throw InputError("sweep: a run failed: " + failure);

  const std::string csv = (fs::path(o.out) / "sweep.csv").string();
  std::ofstream f(csv);
  if (!f) throw InputError(csv + ": cannot write file");
  f << "delay_ms,loss,seed,compensation,formation_rms_after_m,worst_final_error_m,"
       "worst_settling_s,smallest_clearance_m,contact,switch_completion_s,switch_completed,"
       "measured_latency_ms,measured_loss";
  for (const auto& [id, v] : results.front().rms_after) f << ",rms_after_" << id << "_m";
  f << "\n";
  for (const Result& r : results) {
    f << fmt(r.job.delay_ms) << "," << fmt(r.job.loss) << "," << r.job.seed << ","
      << (r.job.compensation ? 1 : 0) << "," << fmt(r.formation_rms) << "," << fmt(r.worst_final)
      << "," << fmt(r.worst_settling) << "," << fmt(r.clearance) << "," << (r.contact ? 1 : 0)
      << "," << fmt(r.switch_completion_s) << "," << (r.switch_done ? 1 : 0) << ","
      << fmt(r.measured_latency_ms) << "," << fmt(r.measured_loss);
    for (const auto& [id, v] : r.rms_after) f << "," << fmt(v);
    f << "\n";
  }
  f.close();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  log::info("sweep: {} runs in {:.1f} s; {}", jobs.size(), wall, csv);
  if (o.plots) {
    const std::string cmd = std::string("/usr/bin/python3 '") + ECHELON_SOURCE_DIR +
                            "/tools/plot_sweep.py' '" + o.out + "'";
    if (std::system(cmd.c_str()) != 0) {
      log::error("sweep: the heatmaps could not be drawn ({})", cmd);
      return 1;
    }
  }
  return 0;
}

}  // namespace echelon::sweep
