// The safety filter in whole runs (in process; the agents run it as they do over DDS): a run in
// which no robot comes near another is the same bytes with the filter on, and the paper's
// pursuit from random starts, which makes outlines touch, keeps the clearance with it.
#include <gtest/gtest.h>

#include <cstring>

#include "echelon/common/scenario.hpp"
#include "echelon/experiment/run.hpp"

namespace echelon {
namespace {

Scenario with_safety(const std::string& file, bool on, std::optional<std::uint64_t> seed = {}) {
  Scenario sc = load_scenario(std::string(ECHELON_SOURCE_DIR) + "/" + file, seed);
  formation::SafetyParams p;
  p.enabled = true;
  for (auto& a : sc.run.agents) {
    a.safety.reset();
    if (on) a.safety = p;
  }
  return sc;
}

TEST(SafetyRuns, ARunThatNeverComesCloseIsTheSameBytesWithTheFilterOn) {
  // Line abreast 3.5 m apart on a straight path: no command is ever changed.
  const auto off = experiment::run_in_process(with_safety("tests/data/switch.yaml", false).run);
  const auto on = experiment::run_in_process(with_safety("tests/data/switch.yaml", true).run);
  ASSERT_EQ(off.size(), on.size());
  for (std::size_t i = 0; i < off.size(); ++i) {
    EXPECT_EQ(on[i].safety, 0) << "row " << i;
    ASSERT_EQ(std::memcmp(&off[i].x_m, &on[i].x_m, sizeof(double)), 0) << "row " << i;
    ASSERT_EQ(std::memcmp(&off[i].tau_l_nm, &on[i].tau_l_nm, sizeof(double)), 0) << "row " << i;
    ASSERT_EQ(std::memcmp(&off[i].tau_r_nm, &on[i].tau_r_nm, sizeof(double)), 0) << "row " << i;
  }
}

TEST(SafetyRuns, ThePapersPursuitFromRandomStartsKeepsTheClearanceWithTheFilter) {
  // Seed 201: robots 0 and 1 touch without the filter.
  const Scenario off_sc = with_safety("scenarios/circle-column.yaml", false, 201);
  const auto off = experiment::run_in_process(off_sc.run);
  ASSERT_EQ(experiment::smallest_clearance(off, off_sc.metrics.footprint).distance_m, 0.0);
  const Scenario on_sc = with_safety("scenarios/circle-column.yaml", true, 201);
  const auto on = experiment::run_in_process(on_sc.run);
  EXPECT_GE(experiment::smallest_clearance(on, on_sc.metrics.footprint).distance_m, 0.3 - 1e-3);
  std::uint64_t changed = 0;
  for (const auto& r : on) changed += r.safety != 0;
  EXPECT_GT(changed, 0u);
  // And the formation still assembles in this seed (robots that were held gave way).
  const auto metrics = experiment::compute_metrics(on, on_sc.run.leader_id, on_sc.metrics);
  for (const auto& m : metrics) EXPECT_LT(m.rms_error_after_m, 0.1) << "robot " << m.robot;
}

}  // namespace
}  // namespace echelon
