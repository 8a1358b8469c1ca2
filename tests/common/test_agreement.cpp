// Planned transitions agree across agents whose views of the network differ: under loss,
// delay and jitter no two agents act on different plans for the same planning input (and so
// for the same epoch), and every agent gets to plan. Runs the committed line-to-column
// scenario in process with the network impaired on every robot-to-robot link.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "echelon/common/scenario.hpp"
#include "echelon/experiment/run.hpp"

namespace echelon {
namespace {

struct Outcome {
  std::map<std::pair<std::uint32_t, std::uint64_t>, std::set<double>> plan_ends;  // (epoch, input)
  std::map<formation::Decision::Switch, int> kinds;
  std::map<std::uint32_t, int> planned_by;  // follower -> planned or replanned decisions
};

Outcome run(const std::string& scenario, std::uint64_t seed, const formation::LinkImpairment& im) {
  Scenario sc =
      load_scenario(std::string(ECHELON_SOURCE_DIR) + "/scenarios/" + scenario + ".yaml", seed);
  sc.run.network.links = {{std::nullopt, std::nullopt, im}};
  Outcome out;
  experiment::run_in_process(
      sc.run, {},
      [&](std::uint32_t robot, const formation::Plan& plan, double, const formation::Decision& d) {
        ++out.kinds[d.switched];
        if (d.switched == formation::Decision::Switch::kPlanned ||
            d.switched == formation::Decision::Switch::kReplanned) {
          out.plan_ends[{plan.epoch, d.input_tick}].insert(d.plan_end_s);
          ++out.planned_by[robot];
        }
      });
  return out;
}

TEST(Agreement, UnderLossAndDelayEveryAgentPlansTheSameTransitionFromTheSameInput) {
  formation::LinkImpairment im;
  im.delay_ms = 100;
  im.jitter_ms = 20;
  im.loss = 0.3;
  for (std::uint64_t seed : {101u, 102u, 103u}) {
    const Outcome o = run("line-to-column-push", seed, im);
    ASSERT_FALSE(o.plan_ends.empty()) << seed;
    for (const auto& [key, ends] : o.plan_ends)
      EXPECT_EQ(ends.size(), 1u) << "seed " << seed << ": epoch " << key.first << ", input tick "
                                 << key.second << ": " << ends.size() << " different plans";
    // Both switches (the approach from the starts, then line to column) were planned by all
    // three followers: nobody gave up waiting for the others' states.
    EXPECT_EQ(o.kinds.count(formation::Decision::Switch::kNoInput), 0u) << seed;
    for (std::uint32_t id : {1u, 2u, 3u}) EXPECT_GE(o.planned_by.at(id), 2) << seed;
  }
}

TEST(Agreement, BurstsLongerThanTheLimitMakeAgentsSwitchAtOnceRatherThanPlanApart) {
  // A link that is down for seconds at a time: offers can miss the 2 s limit. Those who do not
  // hear every offer switch at once (kNoInput); those who plan still plan the same.
  formation::LinkImpairment im;
  im.burst = formation::BurstLoss{0.02, 0.004, 0.0, 1.0};
  int gave_up = 0;
  for (std::uint64_t seed : {104u, 105u, 106u, 107u}) {
    const Outcome o = run("line-to-column", seed, im);
    for (const auto& [key, ends] : o.plan_ends) EXPECT_EQ(ends.size(), 1u) << seed;
    if (o.kinds.count(formation::Decision::Switch::kNoInput))
      gave_up += o.kinds.at(formation::Decision::Switch::kNoInput);
  }
  EXPECT_GT(gave_up, 0);  // the case this test is about did happen
}

}  // namespace
}  // namespace echelon
