#include "sweep.hpp"

#include <atomic>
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

#include "echelon/common/error.hpp"
#include "echelon/common/log.hpp"
#include "echelon/common/scenario.hpp"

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
    if (s.empty() || s[0] == '-') throw InputError("--seeds: '" + text + "' is not seeds (1-20 or 1,4,9)");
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
  double used_share = 1.0;  // of the samples decided on the followers' reference links: read
};

Result run_one(Scenario sc, const Job& job) {
  // The cell's delay and loss on every robot-to-robot link; the scenario's jitter and noise
  // stay, bursts give way to the cell's Bernoulli loss.
  auto& links = sc.run.network.links;
  if (links.empty()) links.push_back({});
  for (auto& l : links) {
    l.impairment.delay_ms = job.delay_ms;
    l.impairment.loss = job.loss;
    l.impairment.burst.reset();
  }
  for (auto& a : sc.run.agents) {
    if (!job.compensation) a.compensation.reset();
    else if (!a.compensation) a.compensation.emplace();
  }
  const auto rows = formation::run_in_process(sc.run);
  const auto metrics = formation::compute_metrics(rows, sc.run.leader_id, sc.metrics);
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
  r.clearance = formation::smallest_clearance(rows, sc.metrics.footprint, sc.metrics.clearance_from_s)
                    .distance_m;
  r.contact = formation::smallest_clearance(rows, sc.metrics.footprint).distance_m <= 0.0;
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

std::string fmt(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

}  // namespace

int run(const Options& o) {
  if (o.model == "transport")
    throw InputError(
        "--model transport (RTPS datagrams impaired in real time over DDS) is not built yet; "
        "--model sim runs the grid on the sim-time link model");
  if (o.model != "sim") throw InputError("--model: must be sim or transport");
  if (o.compensation != "on" && o.compensation != "off" && o.compensation != "both")
    throw InputError("--compensation: must be on, off or both");
  for (double p : o.losses)
    if (p > 1.0) throw InputError("--loss: " + fmt(p) + " is a probability: at most 1");
  const Scenario first = load_scenario(o.scenario);  // refuse a bad file before any work
  if (first.mode != TimingMode::kLockstep)
    log::warn("sweep: the scenario's real-time timing is ignored: cells run in process, lockstep");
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
  const int workers = std::max(1, o.jobs > 0 ? o.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  log::info("sweep of {}: {} delays x {} losses x {} seeds{} = {} runs on {} threads",
            first.name, o.delays_ms.size(), o.losses.size(), seeds.size(),
            o.compensation == "both" ? " x 2 (compensation off, on)" : "", jobs.size(), workers);

  // Each seed's scenario is loaded once (starts drawn), every cell of it runs on a copy.
  std::map<std::uint64_t, Scenario> scenario_of;
  for (std::uint64_t seed : seeds) scenario_of.emplace(seed, load_scenario(o.scenario, seed));
  std::vector<Result> results(jobs.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex failure_mutex;
  std::string failure;
  const auto started = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w)
    pool.emplace_back([&] {
      for (std::size_t i; (i = next++) < jobs.size();) {
        try {
          results[i] = run_one(scenario_of.at(jobs[i].seed), jobs[i]);
        } catch (const std::exception& e) {
          std::lock_guard<std::mutex> lock(failure_mutex);
          failure = e.what();
          next = jobs.size();
        }
        ++done;
      }
    });
  // Progress on stderr while the workers run.
  while (done < jobs.size() && failure.empty()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const std::size_t d = done;
    std::fprintf(stderr, "\rsweep: %zu / %zu runs (%.0f %%), %.0f s, about %.0f s left   ", d,
                 jobs.size(), 100.0 * d / jobs.size(), wall,
                 d ? wall * (jobs.size() - d) / d : 0.0);
  }
  for (auto& t : pool) t.join();
  std::fprintf(stderr, "\n");
  if (!failure.empty()) throw InputError("sweep: a run failed: " + failure);

  const std::string csv = (fs::path(o.out) / "sweep.csv").string();
  std::ofstream f(csv);
  if (!f) throw InputError(csv + ": cannot write file");
  f << "delay_ms,loss,seed,compensation,formation_rms_after_m,worst_final_error_m,"
       "worst_settling_s,smallest_clearance_m,contact,switch_completion_s,switch_completed";
  for (const auto& [id, v] : results.front().rms_after) f << ",rms_after_" << id << "_m";
  f << "\n";
  for (const Result& r : results) {
    f << fmt(r.job.delay_ms) << "," << fmt(r.job.loss) << "," << r.job.seed << ","
      << (r.job.compensation ? 1 : 0) << "," << fmt(r.formation_rms) << "," << fmt(r.worst_final)
      << "," << fmt(r.worst_settling) << "," << fmt(r.clearance) << "," << (r.contact ? 1 : 0)
      << "," << fmt(r.switch_completion_s) << "," << (r.switch_done ? 1 : 0);
    for (const auto& [id, v] : r.rms_after) f << "," << fmt(v);
    f << "\n";
  }
  f.close();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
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
