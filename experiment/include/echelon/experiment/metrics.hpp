// What a run's trajectory rows say about it (metrics.json): per-robot errors, effort and
// braking, the closest approach and clearance between robots, and which ticks have rows. The
// rows are tallied as they come, so that a recorder of a long run keeps sums, not rows.
#pragma once

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "echelon/formation/channel.hpp"
#include "echelon/formation/footprint.hpp"

namespace echelon::experiment {

// From the formation core: what the metrics are about.
using formation::Arrival;
using formation::ChannelLink;
using formation::Footprint;
using formation::on_air;

// TrajectoryRow::status of a robot whose command for the tick never arrived (DDS runs).
constexpr std::uint8_t kNoCommandStatus = 255;

// One row per robot per control tick: the state at tick k and the torque commanded at tick k
// (applied over [t_k, t_k+1]).
struct TrajectoryRow {
  std::uint64_t tick = 0;
  double t_s = 0.0;
  std::uint32_t robot = 0;
  double x_m = 0, y_m = 0, phi_rad = 0, speed_mps = 0, yaw_rate_radps = 0;
  double wl_radps = 0, wr_radps = 0;
  double x_d_m = 0, y_d_m = 0, error_m = 0;  // desired pose and the true distance to it
  double tau_l_nm = 0, tau_r_nm = 0;
  std::uint8_t status = 0;
  // The safety filter (Safety in agent.hpp: 0 passed, 1 changed, 2 braking: nothing was safe)
  // and by how much it changed the command (N m, the norm over the two wheels).
  std::uint8_t safety = 0;
  double safety_change_nm = 0;
};

struct RobotMetrics {
  std::uint32_t robot = 0;
  bool leader = false;
  double rms_error_m = 0;        // whole run
  double rms_error_after_m = 0;  // from window_start_s
  double max_error_after_m = 0;
  double final_error_m = 0;
  double settling_time_s = 0;       // last time the error exceeded the threshold
  double control_effort = 0;        // integral of tau_l^2 + tau_r^2, N^2 m^2 s
  double energy_j = 0;              // integral of |tau_l wl| + |tau_r wr|
  double max_torque_nm = 0;         // largest |tau_l| or |tau_r| commanded
  std::uint64_t braking_ticks = 0;  // its agent braked (invalid or stale input)
  std::uint64_t silent_ticks = 0;   // no command from its agent arrived (status 255)
  // The safety filter changed its command, or found even braking below the clearance.
  std::uint64_t safety_filtered_ticks = 0;
  // Of those, below the clearance whatever the torque: no worse than braking (the name is the
  // first version's, in which the filter braked then).
  std::uint64_t safety_braking_ticks = 0;
  double max_safety_change_nm = 0;
};

struct MetricsOptions {
  double window_start_s = 20.0;
  double settling_threshold_m = 0.1;
  double control_period_s = 0.02;
  Footprint footprint;
  double safety_clearance_m = 0.3;  // the smallest gap between two outlines that counts as safe
  double clearance_from_s = 20.0;   // the safety check's start (after the approach from the starts)
  std::uint32_t pose_every_ticks =
      1;  // network.radio: its poses on the air (on_air in channel.hpp)
  // Its keys under `metrics:` (services/common/src/yaml_fields.hpp); the rest comes from the
  // scenario's other sections.
  template <class Fields>
  void fields(Fields& f) {
    f.non_negative("window_start_s", window_start_s);
    f.positive("settling_threshold_m", settling_threshold_m);
    f.non_negative("safety_clearance_m", safety_clearance_m);
    f.non_negative("clearance_from_s", clearance_from_s);
  }
};

// Smallest distance between two robots over the run (and when and who); infinite when no two
// robots shared a tick.
struct Closest {
  double distance_m = 0.0;
  double t_s = 0.0;
  std::uint32_t a = 0, b = 0;
};

// Rows go in tick by tick (a tick's rows together, ticks increasing, gaps allowed). Memory is
// per robot, not per row.
class RunTally {
 public:
  RunTally(std::uint32_t leader_id, const MetricsOptions& options);

  void add(const TrajectoryRow& row);
  // The radio channel's arrivals (network.radio), as they come.
  void add(const std::vector<Arrival>& arrivals);

  std::vector<RobotMetrics> robots() const;  // by robot id
  // Every directed link between robots with rows: the samples sent (the ticks its agent
  // decided, less the last tick's, which the run ends before it can arrive) and those the
  // channel delivered, with their delay.
  std::vector<ChannelLink> channel_links() const;
  // The arrivals of part of the run only (a recorder restarted, results recovered from the rows
  // alone): the delivery figures understate it.
  void set_channel_partial() { channel_partial_ = true; }
  bool channel_partial() const { return channel_partial_; }
  const Closest& closest() const { return closest_; }      // axle midpoints, whole run
  const Closest& contact() const { return contact_; }      // outlines, whole run (0: touched)
  const Closest& clearance() const { return clearance_; }  // outlines, from clearance_from_s
  std::uint64_t rows() const { return rows_; }
  std::uint64_t ticks() const { return ticks_; }  // ticks with at least one row
  std::uint64_t last_tick() const { return last_tick_; }
  double last_t_s() const { return last_t_; }
  // The ticks missing between the first row's tick 0 and the last row (first and last of
  // each gap), all of them counted, the first kGapsKept kept.
  static constexpr std::size_t kGapsKept = 50;
  std::uint64_t gap_count() const { return gap_count_; }
  const std::vector<std::pair<std::uint64_t, std::uint64_t>>& gaps() const { return gaps_; }

 private:
  struct Sums {
    RobotMetrics m;
    double all = 0, after = 0;
    std::uint64_t n_all = 0, n_after = 0;
  };
  void pair(const TrajectoryRow& a, const TrajectoryRow& b);

  std::uint32_t leader_id_;
  MetricsOptions o_;
  std::map<std::uint32_t, Sums> robots_;
  std::vector<TrajectoryRow> tick_rows_;  // the current tick's rows so far
  Closest closest_, contact_, clearance_;
  std::uint64_t rows_ = 0, ticks_ = 0, last_tick_ = 0, gap_count_ = 0;
  double last_t_ = 0.0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> gaps_;
  std::map<std::uint32_t, std::pair<std::uint64_t, std::uint64_t>> decided_;  // count, last tick
  std::map<std::pair<std::uint32_t, std::uint32_t>, ChannelLink> arrived_;
  bool channel_partial_ = false;
};

// The same over rows in memory.
std::vector<RobotMetrics> compute_metrics(const std::vector<TrajectoryRow>& rows,
                                          std::uint32_t leader_id, const MetricsOptions& options);
// Between axle midpoints.
Closest closest_approach(const std::vector<TrajectoryRow>& rows);
// Between outlines (0 when they overlap: a collision).
Closest smallest_clearance(const std::vector<TrajectoryRow>& rows, const Footprint& footprint,
                           double from_s = 0.0);

}  // namespace echelon::experiment
