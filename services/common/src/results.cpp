#include "echelon/common/results.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>

#include "echelon/common/csv.hpp"
#include "echelon/common/error.hpp"
#include "echelon/common/log.hpp"

namespace echelon::results {

namespace {

// A number as JSON has it: JSON has no inf or NaN (a window the run never reached, no pair of
// robots to measure), those are null. %.9g as the stream wrote before.
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string J(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
const std::vector<std::string> kHeader = {
    "tick", "t",   "robot", "x",     "y",     "phi",   "speed",  "yaw_rate", "wl",
    "wr",   "x_d", "y_d",   "error", "tau_l", "tau_r", "status", "safety",   "safety_change"};

struct File {
  std::FILE* f;
  ~File() {
    if (f) std::fclose(f);
  }
};

void write_header(std::FILE* f) {
  for (std::size_t i = 0; i < kHeader.size(); ++i)
    std::fprintf(f, "%s%s", i ? "," : "", kHeader[i].c_str());
  std::fprintf(f, "\n");
}

// %.17g: the file holds the doubles exactly, so two runs can be compared byte for byte.
void write_row(std::FILE* f, const experiment::TrajectoryRow& r) {
  std::fprintf(f,
               "%" PRIu64
               ",%.17g,%u,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
               "%.17g,%.17g,%.17g,%u,%u,%.17g\n",
               r.tick, r.t_s, r.robot, r.x_m, r.y_m, r.phi_rad, r.speed_mps, r.yaw_rate_radps,
               r.wl_radps, r.wr_radps, r.x_d_m, r.y_d_m, r.error_m, r.tau_l_nm, r.tau_r_nm,
               static_cast<unsigned>(r.status), static_cast<unsigned>(r.safety),
               r.safety_change_nm);
}

}  // namespace

void write_trajectory(const std::string& path, const std::vector<experiment::TrajectoryRow>& rows) {
  File out{std::fopen(path.c_str(), "w")};
  if (!out.f) throw InputError(path + ": cannot write file");
  write_header(out.f);
  for (const auto& r : rows) write_row(out.f, r);
  if (std::ferror(out.f)) throw InputError(path + ": write failed");
}

TrajectoryAppender::TrajectoryAppender(const std::string& path, std::size_t robots, bool resume,
                                       RowObserver kept)
    : path_(path), kept_(std::move(kept)) {
  std::vector<experiment::TrajectoryRow> resumed;
  std::error_code ec;
  if (resume && std::filesystem::exists(path, ec)) {
    // Cut a torn last line, read what is whole, drop an incomplete last tick, write it back.
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    std::filesystem::resize_file(path,
                                 text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
    if (std::filesystem::file_size(path) > 0) resumed = read_trajectory(path);
    if (!resumed.empty()) {
      const std::uint64_t last = resumed.back().tick;
      std::size_t in_last = 0;
      for (auto it = resumed.rbegin(); it != resumed.rend() && it->tick == last; ++it) ++in_last;
      if (in_last < robots) resumed.resize(resumed.size() - in_last);
    }
  }
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw InputError(path + ": cannot write file");
  write_header(file_);
  for (const auto& r : resumed) append(r);
  flush();
}

TrajectoryAppender::~TrajectoryAppender() {
  if (file_) std::fclose(file_);
}

void TrajectoryAppender::append(const experiment::TrajectoryRow& row) {
  write_row(file_, row);
  ++rows_;
  next_tick_ = row.tick + 1;
  if (kept_) kept_(row);
}

void TrajectoryAppender::flush() {
  if (std::fflush(file_) != 0 || std::ferror(file_)) throw InputError(path_ + ": write failed");
}

std::vector<experiment::TrajectoryRow> read_trajectory(const std::string& path) {
  const csv::Table t = csv::read_numeric(path, kHeader);
  std::vector<experiment::TrajectoryRow> rows;
  rows.reserve(t.rows.size());
  for (const auto& v : t.rows) {
    experiment::TrajectoryRow r;
    r.tick = static_cast<std::uint64_t>(v[0]);
    r.t_s = v[1];
    r.robot = static_cast<std::uint32_t>(v[2]);
    r.x_m = v[3], r.y_m = v[4], r.phi_rad = v[5], r.speed_mps = v[6], r.yaw_rate_radps = v[7];
    r.wl_radps = v[8], r.wr_radps = v[9], r.x_d_m = v[10], r.y_d_m = v[11], r.error_m = v[12];
    r.tau_l_nm = v[13], r.tau_r_nm = v[14];
    r.status = static_cast<std::uint8_t>(v[15]);
    r.safety = static_cast<std::uint8_t>(v[16]);
    r.safety_change_nm = v[17];
    rows.push_back(r);
  }
  return rows;
}

experiment::RunTally tally_for(const Scenario& sc) {
  return experiment::RunTally(sc.run.leader_id, sc.metrics);
}

void write_metrics(const std::string& path, const Scenario& sc,
                   const std::vector<experiment::TrajectoryRow>& rows, const std::string& mode,
                   const std::vector<LinkReport>& links, const std::string& ended) {
  experiment::RunTally tally = tally_for(sc);
  for (const auto& r : rows) tally.add(r);
  write_metrics(path, sc, tally, mode, links, ended);
}

void write_metrics(const std::string& path, const Scenario& sc, const experiment::RunTally& tally,
                   const std::string& mode, const std::vector<LinkReport>& links,
                   const std::string& ended) {
  const auto metrics = tally.robots();
  const auto& closest = tally.closest();
  const auto& contact = tally.contact();
  const auto& clearance = tally.clearance();
  // Rows come tick by tick: the ticks that have any, against the run's, and the gaps between
  // them (a recorder restarted, world samples lost on the way).
  const std::uint64_t ticks = tally.ticks();
  const auto& gaps = tally.gaps();
  const std::uint64_t expected = sc.run.final_tick() + 1;
  const double last_t = tally.last_t_s();
  std::vector<std::string> notes;
  if (ended != "finished")
    notes.push_back("the run ended early (" + ended + ") at t = " + J(last_t) + " s of " +
                    J(sc.run.duration_s) + " s");
  if (ticks < expected)
    notes.push_back(std::to_string(expected - ticks) + " of " + std::to_string(expected) +
                    " ticks have no rows");
  if (sc.run.network.radio && tally.channel_partial())
    notes.push_back(
        "the channel's arrivals of part of the run only (a recorder restarted, or results "
        "recovered from the rows): its delivery figures understate it");
  if (tally.rows() == 0 || last_t < sc.metrics.window_start_s)
    notes.push_back("no row after the metrics window (from " + J(sc.metrics.window_start_s) +
                    " s): the errors after it are null");
  const bool clearance_measured = std::isfinite(clearance.distance_m);
  if (!clearance_measured)
    notes.push_back("no two robots in the same tick from " + J(sc.metrics.clearance_from_s) +
                    " s: clearance and safe are null");
  const bool complete = ended == "finished" && ticks == expected;
  // Written next to the target and renamed over it: a reader never sees half a file.
  const std::string partial = path + ".partial";
  std::ofstream out(partial);
  if (!out) throw InputError(partial + ": cannot write file");
  out << "{\n  \"scenario\": \"" << sc.name << "\",\n  \"mode\": \"" << mode << "\",\n"
      << "  \"ended\": \"" << ended << "\",\n  \"complete\": " << (complete ? "true" : "false")
      << ",\n  \"notes\": [";
  for (std::size_t i = 0; i < notes.size(); ++i) out << (i ? ", " : "") << "\"" << notes[i] << "\"";
  out << "],\n"
      << "  \"duration_s\": " << J(sc.run.duration_s) << ",\n"
      << "  \"window_start_s\": " << J(sc.metrics.window_start_s) << ",\n"
      << "  \"settling_threshold_m\": " << J(sc.metrics.settling_threshold_m) << ",\n"
      << "  \"recording\": {\"ticks_expected\": " << expected << ", \"ticks_recorded\": " << ticks
      << ", \"complete\": " << (ticks == expected ? "true" : "false")
      << ", \"gap_count\": " << tally.gap_count() << ", \"gaps\": [";
  for (std::size_t i = 0; i < gaps.size(); ++i)
    out << (i ? ", " : "") << "[" << gaps[i].first << ", " << gaps[i].second << "]";
  out << "]},\n"
      << "  \"closest_approach\": {\"distance_m\": " << J(closest.distance_m)
      << ", \"t_s\": " << J(closest.t_s) << ", \"robots\": [" << closest.a << ", " << closest.b
      << "]},\n  \"contact\": {\"smallest_clearance_m\": " << J(contact.distance_m)
      << ", \"t_s\": " << J(contact.t_s) << ", \"robots\": [" << contact.a << ", " << contact.b
      << "]},\n  \"clearance\": {\"from_s\": " << J(sc.metrics.clearance_from_s)
      << ", \"smallest_m\": " << J(clearance.distance_m) << ", \"t_s\": " << J(clearance.t_s)
      << ", \"robots\": [" << clearance.a << ", " << clearance.b
      << "], \"safety_m\": " << J(sc.metrics.safety_clearance_m) << ", \"safe\": "
      << (!clearance_measured                                     ? "null"
          : clearance.distance_m >= sc.metrics.safety_clearance_m ? "true"
                                                                  : "false")
      << "},\n";
  // The radio channel (network.model: ns3): per directed link, what it carried.
  if (sc.run.network.radio) {
    const auto links = tally.channel_links();
    std::uint64_t sent = 0, delivered = 0;
    for (const auto& l : links) sent += l.sent, delivered += l.delivered;
    out << "  \"channel\": {\"model\": \"ns3\", \"complete\": "
        << (tally.channel_partial() ? "false" : "true") << ", \"sent\": " << sent
        << ", \"delivered\": " << delivered
        << ", \"delivery\": " << J(sent ? static_cast<double>(delivered) / sent : kNaN)
        << ", \"links\": [";
    for (std::size_t i = 0; i < links.size(); ++i) {
      const auto& l = links[i];
      out << (i ? ", " : "") << "\n    {\"from\": " << l.from << ", \"to\": " << l.to
          << ", \"sent\": " << l.sent << ", \"delivered\": " << l.delivered
          << ", \"delivery\": " << J(l.sent ? static_cast<double>(l.delivered) / l.sent : kNaN)
          << ", \"mean_delay_ms\": " << J(l.delivered ? l.delay_sum_ms / l.delivered : kNaN)
          << ", \"max_delay_ms\": " << J(l.delivered ? l.delay_max_ms : kNaN) << "}";
    }
    out << "]},\n";
  }
  out << "  \"robots\": [\n";
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    const auto& m = metrics[i];
    out << "    {\"robot\": " << m.robot << ", \"role\": \"" << (m.leader ? "leader" : "follower")
        << "\", \"rms_error_m\": " << J(m.rms_error_m)
        << ", \"rms_error_after_window_m\": " << J(m.rms_error_after_m)
        << ", \"max_error_after_window_m\": " << J(m.max_error_after_m)
        << ", \"final_error_m\": " << J(m.final_error_m)
        << ", \"settling_time_s\": " << J(m.settling_time_s)
        << ", \"control_effort_n2m2s\": " << J(m.control_effort)
        << ", \"energy_j\": " << J(m.energy_j) << ", \"max_torque_nm\": " << J(m.max_torque_nm)
        << ", \"braking_ticks\": " << m.braking_ticks << ", \"silent_ticks\": " << m.silent_ticks
        << ", \"safety_filtered_ticks\": " << m.safety_filtered_ticks
        << ", \"safety_braking_ticks\": " << m.safety_braking_ticks
        << ", \"max_safety_change_nm\": " << J(m.max_safety_change_nm) << "}"
        << (i + 1 < metrics.size() ? "," : "") << "\n";
  }
  out << "  ]";
  if (!links.empty()) {
    // What each robot measured of the links into it (DDS runs only).
    out << ",\n  \"links\": [\n";
    for (std::size_t i = 0; i < links.size(); ++i) {
      const LinkReport& l = links[i];
      out << "    {\"from\": " << l.from << ", \"to\": " << l.to << ", \"model\": \"" << l.model
          << "\", \"configured_delay_ms\": " << J(l.configured_delay_ms)
          << ", \"configured_jitter_ms\": " << J(l.configured_jitter_ms)
          << ", \"configured_loss\": " << J(l.configured_loss) << ", \"received\": " << l.received
          << ", \"expected\": " << l.expected << ", \"loss\": " << J(l.loss)
          << ", \"median_latency_ms\": " << J(l.median_latency_ms)
          << ", \"p99_latency_ms\": " << J(l.p99_latency_ms)
          << ", \"read_loss\": " << J(l.read_loss) << "}" << (i + 1 < links.size() ? "," : "")
          << "\n";
    }
    out << "  ]";
  }
  out << "\n}\n";
  out.close();
  if (!out) throw InputError(partial + ": write failed");
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) throw InputError(path + ": cannot replace it: " + ec.message());
}

void recover(const std::string& dir, const Scenario& sc, const std::string& ended) {
  const std::filesystem::path d(dir);
  try {
    experiment::RunTally tally = tally_for(sc);
    tally.set_channel_partial();  // the rows alone: no arrivals
    const TrajectoryAppender trajectory((d / "trajectory.csv").string(), sc.run.robots.size(), true,
                                        [&](const experiment::TrajectoryRow& r) { tally.add(r); });
    write_metrics((d / "metrics.json").string(), sc, tally,
                  sc.mode == TimingMode::kLockstep ? "dds-lockstep" : "dds-realtime", {}, ended);
    log::warn("metrics.json written from the {} rows the recorder had flushed ({})",
              trajectory.rows(), ended);
  } catch (const std::exception& e) {
    log::error("{}: could not recover the results: {}", dir, e.what());
  }
}

}  // namespace echelon::results
