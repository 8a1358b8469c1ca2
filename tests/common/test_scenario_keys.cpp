// The keys that parameter structs declare (their `fields` member) are read and written by the
// same declaration: a resolved scenario states every one of them, and loading it again gives
// the same resolved scenario.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "echelon/common/error.hpp"
#include "echelon/common/scenario.hpp"

namespace echelon {
namespace {

namespace fs = std::filesystem;

std::string without_first_line(const std::string& s) { return s.substr(s.find('\n') + 1); }

// A key as `echelon keys` spells it ("controllers.follower.brake_speed_gain",
// "network.links[].loss") looked up in a resolved scenario; list entries: the first one.
YAML::Node find(const YAML::Node& root, const std::string& key) {
  YAML::Node n = root;  // rebound with reset(): assigning to a node writes into the tree
  std::stringstream parts(key);
  for (std::string part; std::getline(parts, part, '.');) {
    const bool list = part.size() > 2 && part.substr(part.size() - 2) == "[]";
    if (list) part.resize(part.size() - 2);
    if (!n.IsMap() || !n[part]) return YAML::Node(YAML::NodeType::Undefined);
    n.reset(n[part]);
    if (list) {
      if (!n.IsSequence() || n.size() == 0) return YAML::Node(YAML::NodeType::Undefined);
      n.reset(n[0]);
    }
  }
  return n;
}

class Resolved : public ::testing::TestWithParam<const char*> {};

TEST_P(Resolved, LoadsBackToItself) {
  const Scenario first =
      load_scenario(std::string(ECHELON_SOURCE_DIR) + "/" + GetParam(), std::uint64_t{5});
  const fs::path file =
      fs::temp_directory_path() / ("echelon-resolved-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << first.resolved_yaml;
  const Scenario again = load_scenario(file.string());
  fs::remove(file);
  EXPECT_EQ(without_first_line(again.resolved_yaml), without_first_line(first.resolved_yaml));
  EXPECT_EQ(again.seed, first.seed);
  ASSERT_EQ(again.run.agents.size(), first.run.agents.size());
  EXPECT_EQ(again.run.robots.front().initial.x0_m, first.run.robots.front().initial.x0_m);
  EXPECT_EQ(again.run.robots.back().initial.phi_rad, first.run.robots.back().initial.phi_rad);
}

TEST_P(Resolved, StatesEveryDeclaredKeyOfItsSections) {
  const Scenario sc = load_scenario(std::string(ECHELON_SOURCE_DIR) + "/" + GetParam());
  const YAML::Node resolved = YAML::Load(sc.resolved_yaml);
  int checked = 0;
  for (const ScenarioKey& k : scenario_keys()) {
    if (k.derived) continue;  // stated only where the scenario states it
    const std::string section = k.key.substr(0, k.key.rfind('.'));
    // Sections a scenario may leave out (then nothing of theirs applies) and the random
    // starts, which a resolved scenario replaces with the starts drawn.
    if (section.rfind("network", 0) == 0 || section.rfind("initial_poses", 0) == 0) {
      if (!find(resolved, section).IsDefined()) continue;
      if (section == "network.links[].burst" || section == "network.links[].noise") continue;
    }
    EXPECT_TRUE(find(resolved, k.key).IsDefined()) << GetParam() << ": " << k.key;
    ++checked;
  }
  EXPECT_GE(checked, 80);  // of the 114 declared (the network's and derived ones need not be)
}

INSTANTIATE_TEST_SUITE_P(Scenarios, Resolved,
                         ::testing::Values("scenarios/circle-column.yaml",
                                           "tests/data/impaired-switch.yaml",
                                           "tests/data/radio-switch.yaml",
                                           "tests/data/failover.yaml"));

// The resolved circle-column scenario, edited, loaded again: what load_scenario says.
struct EditedResolved : ::testing::Test {
  YAML::Node tree =
      YAML::Load(load_scenario(std::string(ECHELON_SOURCE_DIR) + "/scenarios/circle-column.yaml")
                     .resolved_yaml);
  fs::path file =
      fs::temp_directory_path() / ("echelon-edited-" + std::to_string(::getpid()) + ".yaml");
  void TearDown() override { fs::remove(file); }
  Scenario load() {
    YAML::Emitter out;
    out << tree;
    std::ofstream(file) << out.c_str();
    return load_scenario(file.string());
  }
  std::string problems() {
    try {
      load();
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(EditedResolved, InlineControllersAreCheckedAsAFileIs) {
  tree["controllers"]["follower"].remove("brake_speed_gain");
  tree["controllers"]["tracker"]["k_x_per_s"] = -1;
  tree["controllers"]["chain"]["colour"] = "red";
  const std::string p = problems();
  EXPECT_NE(p.find("controllers.follower.brake_speed_gain: missing"), std::string::npos) << p;
  EXPECT_NE(p.find("controllers.tracker.k_x_per_s: must be > 0"), std::string::npos) << p;
  EXPECT_NE(p.find("controllers.chain.colour: unknown key"), std::string::npos) << p;
}

TEST_F(EditedResolved, ASectionThatIsNotAMapIsRefused) {
  tree["metrics"] = 5;
  std::string p = problems();
  EXPECT_NE(p.find("metrics: must be a map of keys"), std::string::npos) << p;
  tree["metrics"] = YAML::Load("{window_start_s: 20}");
  tree["safety"] = YAML::Load("[1, 2]");  // (read once the rest is consistent)
  p = problems();
  EXPECT_NE(p.find("safety: must be a map of keys"), std::string::npos) << p;
}

TEST_F(EditedResolved, ADerivedDefaultFollowsItsKey) {
  // Not stated by circle-column, so not by its resolved copy: it follows the window.
  ASSERT_FALSE(tree["metrics"]["clearance_from_s"]);
  tree["metrics"]["window_start_s"] = 33;
  tree["timing"]["control_period_s"] = 0.01;
  const Scenario sc = load();
  EXPECT_EQ(sc.metrics.clearance_from_s, 33.0);
  EXPECT_EQ(sc.metrics.control_period_s, 0.01);
}

TEST(ScenarioKeys, AreEachDeclaredOnceWithARange) {
  std::set<std::string> seen;
  for (const ScenarioKey& k : scenario_keys()) {
    EXPECT_TRUE(seen.insert(k.key).second) << k.key << " is declared twice";
    EXPECT_FALSE(k.range.empty()) << k.key;
  }
  EXPECT_TRUE(seen.count("controllers.transition.max_yaw_accel_radps2"));
  EXPECT_TRUE(seen.count("safety.yield_speed_mps"));
}

}  // namespace
}  // namespace echelon
