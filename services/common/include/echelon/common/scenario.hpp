// Scenario files (YAML): loaded once, validated with every problem listed (file, key, line,
// what), and turned into the plain structs of the pure cores. A run writes the resolved
// scenario (files inlined, random poses drawn) beside its results; the services load that.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "echelon/experiment/run.hpp"

namespace echelon {

enum class TimingMode { kLockstep, kRealtime };

struct Scenario {
  std::string file;
  std::string name;
  std::string description;
  std::uint64_t seed = 0;
  TimingMode mode = TimingMode::kLockstep;
  double realtime_factor = 1.0;    // sim seconds per wall second (lockstep: a ceiling, 0 = none)
  double torque_lifespan_s = 0.1;  // realtime mode: older torques are not applied
  // network.model: "sim" (the sim-time link model, run.network) or "transport" (the same
  // impairments applied to the RTPS datagrams in real time).
  std::string network_model = "sim";
  experiment::RunSpec run;
  std::vector<std::uint32_t> follower_ids;
  std::map<std::string, formation::Shape> shapes;  // every shape in shapes_dir
  experiment::MetricsOptions metrics;
  std::string resolved_yaml;  // the scenario with everything inlined, poses drawn
};

// Throws InputError listing every problem ("file:line: key: what"). `seed` replaces the
// file's seed (repeating an experiment over seeds). A YAML error the loader does not check for
// by name still comes as an InputError, its message ending with kUncheckedYaml.
inline constexpr const char* kUncheckedYaml =
    "a case the loader does not check yet: please report it";
Scenario load_scenario(const std::string& path, std::optional<std::uint64_t> seed = std::nullopt);
// Why this fleet cannot run over DDS (more robots than a world sample holds, more followers than
// a plan, endpoints.hpp), or nullopt. In process it can.
std::optional<std::string> too_large_for_dds(const Scenario& sc);

// The scenario keys that parameter structs declare (their `fields` member,
// services/common/src/yaml_fields.hpp): what each must be and its default ("" when it must be
// given). `echelon keys` prints them; docs/scenario-keys.md is that list.
struct ScenarioKey {
  std::string key;  // as a scenario spells it, "controllers.follower.brake_speed_gain"
  std::string range;
  std::string fallback;
  // Its default is another key's value: a resolved scenario states it only if the scenario did.
  bool derived = false;
};
std::vector<ScenarioKey> scenario_keys();

// Formation shape files (config/formations/*.yaml); throws InputError.
formation::Shape load_shape(const std::string& path);
std::map<std::string, formation::Shape> load_shapes(const std::string& folder);

// The robot model file (config/robots/*.yaml); throws InputError.
sim::RobotModel load_robot_model(const std::string& path);

}  // namespace echelon
