// The recorder's MCAP file (echelon record --mcap): everything on the bus as CDR with the IDL
// as its schema (OMG IDL, which Foxglove decodes), plus what Foxglove draws with no conversion:
// /tf (foxglove.FrameTransforms: a frame robot_N per robot), /fleet (foxglove.SceneUpdate: the
// outlines, headings, desired positions and reference links) and /echelon/trajectory (the
// trajectory.csv rows of a tick as JSON, for plots in Foxglove and in tools/plot_run.py).
//
// Log and publish times are sim time (ns from the run's t = 0), the recorder's clock: a tick's
// samples carry their tick's time; requests, answers and link reports carry the sim time the
// recorder had written up to when they came. The run's wall-clock start is in the metadata.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "echelon.h"
#include "echelon/common/mcap.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/experiment/metrics.hpp"

namespace echelon::service {

class McapRecording {
 public:
  // Creates `path` (InputError naming it when it cannot).
  McapRecording(const std::string& path, const Scenario& sc, const std::string& mode);

  // One tick, in the order the file holds them: the world, the robots' torques and poses (by
  // robot id), then the Foxglove channels built from the trajectory rows.
  void tick(const msg::WorldState& world, const std::map<std::uint32_t, msg::WheelTorque>& torques,
            const std::map<std::uint32_t, msg::RobotPose>& poses,
            const std::vector<experiment::TrajectoryRow>& rows);

  // Messages that belong to no tick, stamped with the sim time `t` (s). A plan is written at
  // the tick the simulator's world first names it (or a later plan) in force.
  void request(const msg::FormationRequest& m, double t);
  void status(const msg::FormationStatus& m, double t);
  void link(const msg::LinkStatus& m, double t);
  void net_request(const msg::NetRequest& m, double t);
  void net_status(const msg::NetStatus& m, double t);
  void plan(const msg::FormationPlan& m, double t);

  // Writes the open chunk now: the simulator is gone, and a recorder killed while it waits
  // would lose up to a second of recording held in memory.
  void flush();
  void close();
  std::uint64_t messages() const { return writer_.messages(); }
  bool failed() const { return writer_.failed(); }

 private:
  struct Channel {
    std::uint16_t id = 0;
    std::uint32_t sequence = 0;
  };
  void put(Channel& c, double t, const std::string& data);
  void guarded(const std::function<void()>& call);
  void scene(const std::vector<experiment::TrajectoryRow>& rows,
             const std::map<std::uint32_t, msg::WheelTorque>& torques, double t);

  mcap::Writer writer_;
  formation::Footprint footprint_;
  std::uint64_t scene_every_;  // ticks between two /fleet messages
  Channel world_, torque_, pose_, plan_, request_, status_, link_, net_request_, net_status_;
  Channel tf_, fleet_, trajectory_;
};

}  // namespace echelon::service
