#include "echelon/common/results.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "echelon/common/error.hpp"

namespace echelon::results {

namespace {

// A number as JSON has it: JSON has no inf or NaN (a window the run never reached, no pair of
// robots to measure), those are null. %.9g as the stream wrote before.
std::string J(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}
const std::vector<std::string> kHeader = {"tick", "t",       "robot", "x",     "y",   "phi",
                                          "speed", "yaw_rate", "wl",    "wr",    "x_d", "y_d",
                                          "error", "tau_l",   "tau_r", "status"};

struct File {
  std::FILE* f;
  ~File() {
    if (f) std::fclose(f);
  }
};
}  // namespace

void write_trajectory(const std::string& path, const std::vector<formation::TrajectoryRow>& rows) {
  File out{std::fopen(path.c_str(), "w")};
  if (!out.f) throw InputError(path + ": cannot write file");
  for (std::size_t i = 0; i < kHeader.size(); ++i)
    std::fprintf(out.f, "%s%s", i ? "," : "", kHeader[i].c_str());
  std::fprintf(out.f, "\n");
  // %.17g: the file holds the doubles exactly, so two runs can be compared byte for byte.
  for (const auto& r : rows)
    std::fprintf(out.f,
                 "%" PRIu64 ",%.17g,%u,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                 "%.17g,%.17g,%.17g,%u\n",
                 r.tick, r.t_s, r.robot, r.x_m, r.y_m, r.phi_rad, r.speed_mps, r.yaw_rate_radps,
                 r.wl_radps, r.wr_radps, r.x_d_m, r.y_d_m, r.error_m, r.tau_l_nm, r.tau_r_nm,
                 static_cast<unsigned>(r.status));
  if (std::ferror(out.f)) throw InputError(path + ": write failed");
}

void write_metrics(const std::string& path, const Scenario& sc,
                   const std::vector<formation::TrajectoryRow>& rows, const std::string& mode,
                   const std::vector<LinkReport>& links) {
  const auto metrics = formation::compute_metrics(rows, sc.run.leader_id, sc.metrics);
  const auto closest = formation::closest_approach(rows);
  const auto contact = formation::smallest_clearance(rows, sc.metrics.footprint);
  const auto clearance = formation::smallest_clearance(rows, sc.metrics.footprint,
                                                       sc.metrics.clearance_from_s);
  // Rows come tick by tick: count the ticks that have any, against the run's.
  std::uint64_t ticks = 0;
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (i == 0 || rows[i].tick != rows[i - 1].tick) ++ticks;
  const auto expected =
      static_cast<std::uint64_t>(std::llround(sc.run.duration_s / sc.run.control_period_s)) + 1;
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot write file");
  out << "{\n  \"scenario\": \"" << sc.name << "\",\n  \"mode\": \"" << mode << "\",\n"
      << "  \"duration_s\": " << J(sc.run.duration_s) << ",\n"
      << "  \"window_start_s\": " << J(sc.metrics.window_start_s) << ",\n"
      << "  \"settling_threshold_m\": " << J(sc.metrics.settling_threshold_m) << ",\n"
      << "  \"recording\": {\"ticks_expected\": " << expected << ", \"ticks_recorded\": " << ticks
      << ", \"complete\": " << (ticks == expected ? "true" : "false") << "},\n"
      << "  \"closest_approach\": {\"distance_m\": " << J(closest.distance_m)
      << ", \"t_s\": " << J(closest.t_s) << ", \"robots\": [" << closest.a << ", " << closest.b
      << "]},\n  \"contact\": {\"smallest_clearance_m\": " << J(contact.distance_m)
      << ", \"t_s\": " << J(contact.t_s) << ", \"robots\": [" << contact.a << ", " << contact.b
      << "]},\n  \"clearance\": {\"from_s\": " << J(sc.metrics.clearance_from_s)
      << ", \"smallest_m\": " << J(clearance.distance_m)
      << ", \"t_s\": " << J(clearance.t_s) << ", \"robots\": [" << clearance.a << ", " << clearance.b
      << "], \"safety_m\": " << J(sc.metrics.safety_clearance_m) << ", \"safe\": "
      << (clearance.distance_m >= sc.metrics.safety_clearance_m ? "true" : "false")
      << "},\n  \"robots\": [\n";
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
        << ", \"braking_ticks\": " << m.braking_ticks << "}"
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
          << ", \"p99_latency_ms\": " << J(l.p99_latency_ms) << ", \"read_loss\": " << J(l.read_loss)
          << "}" << (i + 1 < links.size() ? "," : "") << "\n";
    }
    out << "  ]";
  }
  out << "\n}\n";
}

}  // namespace echelon::results
