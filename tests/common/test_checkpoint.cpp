// The simulator's checkpoint: a fleet restored from it goes on bit for bit as the one it was
// taken from, and a slot cut short or altered is never taken for a checkpoint.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "echelon/common/checkpoint.hpp"
#include "echelon/common/scenario.hpp"

namespace echelon {
namespace {

struct Checkpoints : ::testing::Test {
  Scenario sc = load_scenario(std::string(ECHELON_SOURCE_DIR) + "/tests/data/failover.yaml");
  // Runs the fleet from `from` to `to` with a fixed torque pattern; the leader silent from 100.
  static void drive(experiment::Fleet& f, std::uint64_t from, std::uint64_t to) {
    for (std::uint64_t k = from; k < to; ++k) {
      f.supervise(k);
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (i == 0 && k >= 100)
          f.set_torque(i, std::optional<sim::WheelTorque>{});
        else
          f.set_torque(i, sim::WheelTorque{1.0 + 0.1 * static_cast<double>(i),
                                           1.2 - 0.01 * static_cast<double>(k % 7)});
      }
      f.step();
    }
  }
};

TEST_F(Checkpoints, ARestoredFleetGoesOnBitForBit) {
  experiment::Fleet a(sc.run);
  drive(a, 0, 150);  // past the leader's loss (0.5 s after tick 100): a supervisor plan is in
  const auto text = checkpoint::encode(a.checkpoint(150));
  const auto back = checkpoint::decode(text);
  ASSERT_TRUE(back);
  EXPECT_EQ(checkpoint::encode(*back), text);
  EXPECT_GT(back->plans.size(), sc.run.plans.size());
  EXPECT_TRUE(back->supervisor.lost.count(0));

  experiment::Fleet b(sc.run);
  b.restore(*back);
  drive(a, 150, 400);
  drive(b, 150, 400);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.world().state(i).x0_m, b.world().state(i).x0_m);
    EXPECT_EQ(a.world().state(i).y0_m, b.world().state(i).y0_m);
    EXPECT_EQ(a.world().state(i).wl_radps, b.world().state(i).wl_radps);
    EXPECT_EQ(a.driver(i).braking(), b.driver(i).braking());
  }
  EXPECT_EQ(a.plans().size(), b.plans().size());
}

TEST_F(Checkpoints, ASlotCutShortOrAlteredIsRefusedAndTheOtherIsRead) {
  experiment::Fleet f(sc.run);
  drive(f, 0, 10);
  const std::string text = checkpoint::encode(f.checkpoint(10));
  EXPECT_FALSE(checkpoint::decode(text.substr(0, text.size() / 2)));
  std::string altered = text;
  altered[text.find("robot ") + 7] ^= 1;
  EXPECT_FALSE(checkpoint::decode(altered));
  EXPECT_FALSE(checkpoint::decode(""));

  const auto dir =
      std::filesystem::temp_directory_path() / ("echelon-cp-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  {
    checkpoint::Writer w(dir.string());
    w.write(f.checkpoint(10));
    drive(f, 10, 11);
    w.write(f.checkpoint(11));  // a longer text over an older, shorter one is fine too
  }
  ASSERT_TRUE(checkpoint::read_newest(dir.string()));
  EXPECT_EQ(checkpoint::read_newest(dir.string())->tick, 11u);
  // Slot 1 (tick 11) torn by a kill mid-write: tick 10 from slot 0.
  std::filesystem::resize_file(dir / "checkpoint.1", 100);
  EXPECT_EQ(checkpoint::read_newest(dir.string())->tick, 10u);
  std::filesystem::remove_all(dir);
  EXPECT_FALSE(checkpoint::read_newest(dir.string()));
}

}  // namespace
}  // namespace echelon
