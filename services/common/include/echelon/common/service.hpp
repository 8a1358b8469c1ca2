// What every service process takes on its command line, and the entry points of the services.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace echelon::service {

struct Options {
  std::string scenario;  // a resolved scenario (echelon run writes one)
  std::uint32_t domain = 0;
  std::string qos;                  // profiles file; empty: $ECHELON_QOS or the project default
  std::uint32_t robot_id = 0;       // robot
  int torque_readers = 2;           // robot: simulator and recorder
  std::string out;                  // record: results folder
  bool resume = false;              // record: continue the trajectory already in `out`;
                                    // manager: take the plans in force from the simulator;
                                    // robot: join a running domain;
                                    // sim: go on from the newest checkpoint
  bool mcap = false;                // record: also write everything on the bus to out/run.mcap
  std::string checkpoint_dir;       // sim: checkpoint every tick there (checkpoint.hpp)
  double sim_grace_s = 10.0;        // robot, record, manager: how long a simulator that went
                                    // away mid-run is waited for (a restarted one resumes)
  int extra_state_readers = 2;      // sim: state readers besides the robots (recorder, manager)
  double startup_timeout_s = 30.0;  // discovery
  double dead_robot_timeout_s =
      5.0;              // lockstep: a robot (sim) or a peer's pose (robot) silent this long is dead
  int agent_index = 0;  // robot: its place among the agents of its process (run_robots)
};

int run_sim(const Options& o);
int run_robot(const Options& o);
// Several robots' agents in one process (echelon robots --ids), each still its own
// DomainParticipant on a thread of its own, so that a large fleet need not be a process per
// robot; o.robot_id is not used. Exits with the first failing agent's status (130 when
// stopped).
int run_robots(const Options& o, const std::vector<std::uint32_t>& ids);
// At most this many agents to a process: the participant ids a process's resuming agents take
// (late_participant_id, 50 of them) must not repeat within it.
inline constexpr int kMaxAgentsPerProcess = 50;
// "0-3,7" -> 0 1 2 3 7; throws InputError naming the problem (an id twice, a reversed range).
std::vector<std::uint32_t> parse_ids(const std::string& list);
int run_manager(const Options& o);
int run_record(const Options& o);

}  // namespace echelon::service
