// What a run writes: the trajectory CSV and the metrics JSON (shared by the recorder and the
// in-process runner, so both write byte-identical files for identical runs).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "echelon/common/scenario.hpp"

namespace echelon::results {

// Columns: tick,t,robot,x,y,phi,speed,yaw_rate,wl,wr,x_d,y_d,error,tau_l,tau_r,status
void write_trajectory(const std::string& path, const std::vector<formation::TrajectoryRow>& rows);
// Reads what write_trajectory wrote (exactly: the file holds the doubles to 17 digits). Throws
// InputError naming the file, line and column of the first problem.
std::vector<formation::TrajectoryRow> read_trajectory(const std::string& path);

// A link into a robot as that robot measured it (echelon/link_status), for metrics.json.
struct LinkReport {
  std::uint32_t from = 0, to = 0;
  std::string model;
  double configured_delay_ms = 0, configured_jitter_ms = 0, configured_loss = 0;
  std::uint64_t received = 0, expected = 0;
  double loss = 0, median_latency_ms = 0, p99_latency_ms = 0, read_loss = 0;
};

// `ended` says how the run ended: "finished", "interrupted", "timeout", "simulator lost". The
// file is valid JSON whatever the rows: what could not be measured (a window the run never
// reached, no pair of robots) is null, and "notes" says why; "complete" is true only for a
// finished run with every tick recorded.
void write_metrics(const std::string& path, const Scenario& scenario,
                   const std::vector<formation::TrajectoryRow>& rows, const std::string& mode,
                   const std::vector<LinkReport>& links = {}, const std::string& ended = "finished");

}  // namespace echelon::results
