// Formations as data: shapes (slots relative to the leader or to the robot ahead), resolved
// into plans (who keeps station on whom, at what offset) that take effect at a switch time.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "echelon/controllers/paths.hpp"
#include "echelon/controllers/types.hpp"

namespace echelon::formation {

struct Slot {
  enum class Reference { kLeader, kPrevious };  // previous: the robot in the slot before
  Reference reference = Reference::kLeader;
  double distance_m = 0.0;
  double angle_rad = 0.0;  // in the reference robot's frame; pi = straight behind
};

// A shape of any size: its slots are made for as many followers as a plan has, so one file
// serves a fleet of 4 or of 1000 (config/formations/grid.yaml, vee.yaml, chain.yaml; over DDS a
// plan holds at most 64 followers, echelon/common/endpoints.hpp).
struct Pattern {
  enum class Kind {
    kGrid,    // rows of `columns` behind the leader, centred on its track (a short last row too)
    kVee,     // two arms from the leader at +-angle (pi: straight behind), left first
    kColumn,  // single file, each slot placed relative to the leader
    kChain,   // single file, each slot relative to the robot ahead
    kLine,    // abreast of the leader, alternating left and right
  };
  Kind kind = Kind::kColumn;
  double spacing_m = 3.5;     // between neighbours: along a row and between rows, along an arm
  std::uint32_t columns = 1;  // grid
  double angle_rad = 0.0;     // vee
};

struct Shape {
  std::string name;
  std::string description;
  std::vector<Slot> slots;         // filled in follower order
  std::optional<Pattern> pattern;  // instead of slots

  // The slots of a plan with `followers` followers: the first of `slots`, or the pattern's.
  // Fewer than asked when the shape has fewer.
  std::vector<Slot> slots_for(std::size_t followers) const;
  // "3 slots" or "any size": for listings.
  std::string size_text() const;
};

struct Assignment {
  std::uint32_t follower_id = 0;
  std::uint32_t reference_id = 0;
  control::FormationOffset offset;
};

struct Plan {
  std::string shape;
  std::uint32_t epoch = 0;
  double switch_time_s = 0.0;  // sim time from which it holds
  std::uint32_t leader_id = 0;
  std::vector<Assignment> assignments;
  // The leader takes its reference path this late (t_path = t - path_delay_s) and this far to
  // its left (negative: right): a follower promoted to lead continues the path from where it
  // is, beside a lost robot that stopped on it (supervisor.hpp).
  double path_delay_s = 0.0;
  double path_offset_m = 0.0;

  const Assignment* find(std::uint32_t follower_id) const;
};

// Shape + robots -> plan. Returns an error message instead when the shape has fewer slots than
// there are followers, or a robot appears twice.
struct Resolved {
  std::optional<Plan> plan;
  std::string error;
};
Resolved resolve(const Shape& shape, std::uint32_t leader_id,
                 const std::vector<std::uint32_t>& follower_ids, std::uint32_t epoch,
                 double switch_time_s);

// What makes a plan unusable for a fleet of these robots, or nullopt: a value that is not a
// finite number or beyond what a formation can mean (an offset over kMaxOffsetM, a switch time
// before 0, a path delay over kMaxDelayS), a robot the run does not have, a follower listed twice
// or following itself, a reference chain that does not end at the leader. A plan received from the
// domain is used only when this finds nothing (services/common/inbound.hpp).
inline constexpr double kMaxOffsetM = 1000.0;
inline constexpr double kMaxDelayS = 86400.0;
std::optional<std::string> check_plan(const Plan& plan,
                                      const std::vector<std::uint32_t>& robot_ids);

// The leader's reference at time t under `plan` (none: the path as it is): the path sample at
// t - path_delay_s, moved path_offset_m along its left normal (the speed and acceleration of
// the parallel curve: scaled by 1 - curvature * offset).
control::PathSample leader_reference(const control::ReferencePath& path, const Plan* plan,
                                     double t);

// Looks a robot's state up by id (nullptr when unknown or not received for this tick).
using StateLookup = std::function<const control::RobotMeasurement*(std::uint32_t)>;

// The plan in force at time t: the one with the latest switch time not after t (a later
// epoch wins a tie). nullptr when none has started.
const Plan* plan_at(const std::vector<Plan>& plans, double t_s);

// The plan of that epoch, nullptr when it is not (yet) among them.
const Plan* plan_with_epoch(const std::vector<Plan>& plans, std::uint32_t epoch);

}  // namespace echelon::formation
