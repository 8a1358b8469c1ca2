// What a run writes: the trajectory CSV and the metrics JSON (shared by the recorder and the
// in-process runner, so both write byte-identical files for identical runs).
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "echelon/common/scenario.hpp"

namespace echelon::results {

// Columns: tick,t,robot,x,y,phi,speed,yaw_rate,wl,wr,x_d,y_d,error,tau_l,tau_r,status,safety,
// safety_change
void write_trajectory(const std::string& path, const std::vector<experiment::TrajectoryRow>& rows);
// Reads what write_trajectory wrote (exactly: the file holds the doubles to 17 digits). Throws
// InputError naming the file, line and column of the first problem.
std::vector<experiment::TrajectoryRow> read_trajectory(const std::string& path);

// The recorder's file, written as the run goes: rows are appended and flushed to the kernel
// (a killed recorder loses nothing it flushed). Opening an existing file resumes it: a line
// torn by the death of the last writer is cut off, and so is a last tick with fewer rows than
// `robots` (the rest of it never made it out of that writer's buffer). The rows are not kept:
// `kept` (may be empty) hears of every row the file holds, the resumed ones first.
class TrajectoryAppender {
 public:
  using RowObserver = std::function<void(const experiment::TrajectoryRow&)>;
  TrajectoryAppender(const std::string& path, std::size_t robots, bool resume,
                     RowObserver kept = {});
  ~TrajectoryAppender();
  TrajectoryAppender(const TrajectoryAppender&) = delete;
  TrajectoryAppender& operator=(const TrajectoryAppender&) = delete;

  std::uint64_t rows() const { return rows_; }
  // The tick after the last row (0 when empty): where a resumed recording goes on.
  std::uint64_t next_tick() const { return next_tick_; }
  void append(const experiment::TrajectoryRow& row);
  void flush();  // throws InputError when the disk refused a write

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
  RowObserver kept_;
  std::uint64_t rows_ = 0, next_tick_ = 0;
};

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
                   const experiment::RunTally& tally, const std::string& mode,
                   const std::vector<LinkReport>& links = {},
                   const std::string& ended = "finished");
void write_metrics(const std::string& path, const Scenario& scenario,
                   const std::vector<experiment::TrajectoryRow>& rows, const std::string& mode,
                   const std::vector<LinkReport>& links = {},
                   const std::string& ended = "finished");
// The tally metrics.json is written from (the scenario's leader and metrics options).
experiment::RunTally tally_for(const Scenario& scenario);

// For a run whose recorder died: repairs DIR/trajectory.csv (TrajectoryAppender's resume) and
// writes DIR/metrics.json from it with `ended`. Never throws: a failure is logged.
void recover(const std::string& dir, const Scenario& scenario, const std::string& ended);

}  // namespace echelon::results
