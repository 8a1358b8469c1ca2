// The ns-3 radio channel in formation runs (network.model: ns3), as the services load them:
// the packets are the size of the real samples, a close formation holds as on a perfect
// network, and robots out of range hear nothing.
#include <gtest/gtest.h>

#include <cmath>

#include "echelon.h"
#include "echelon/common/results.hpp"
#include "echelon/common/scenario.hpp"
#include "echelon/experiment/run.hpp"
#include "echelonPubSubTypes.h"

namespace echelon {
namespace {

Scenario radio_column(std::uint64_t seed) {
  return load_scenario(std::string(ECHELON_SOURCE_DIR) + "/scenarios/radio-column.yaml", seed);
}

struct Outcome {
  experiment::RunTally tally;
  std::uint64_t sent = 0, delivered = 0;
  double worst_rms_after = 0, worst_final = 0;
};

Outcome run(const Scenario& sc) {
  Outcome o{results::tally_for(sc)};
  const auto rows = experiment::run_in_process(
      sc.run, {}, {}, {}, [&](const auto& arrivals) { o.tally.add(arrivals); });
  for (const auto& r : rows) o.tally.add(r);
  for (const auto& l : o.tally.channel_links()) o.sent += l.sent, o.delivered += l.delivered;
  for (const auto& m : o.tally.robots())
    if (!m.leader) {
      o.worst_rms_after = std::max(o.worst_rms_after, m.rms_error_after_m);
      o.worst_final = std::max(o.worst_final, m.final_error_m);
    }
  return o;
}

TEST(Radio, APacketIsTheSerializedPoseInItsRtpsMessage) {
  const Scenario sc = radio_column(7);
  ASSERT_TRUE(sc.run.network.radio);
  msg::RobotPose pose;
  msg::RobotPosePubSubType type;
  const std::uint32_t serialized =
      type.getSerializedSizeProvider(&pose)();  // with its 4-byte header
  // RTPS header 20, INFO_TS 12, DATA's header 24, its key hash as inline QoS 24.
  EXPECT_EQ(sc.run.network.radio->payload_bytes, serialized + 20 + 12 + 24 + 24);
}

TEST(Radio, AClosePlannedColumnHoldsAsOnAPerfectNetwork) {
  // Seeds the scenario was not written with.
  for (std::uint64_t seed : {311u, 312u, 313u}) {
    const Scenario sc = radio_column(seed);
    const Outcome radio = run(sc);
    Scenario perfect = sc;
    perfect.run.network.radio.reset();
    const Outcome ideal = run(perfect);
    EXPECT_GT(radio.delivered, 0.98 * radio.sent) << seed;
    EXPECT_LT(radio.delivered, radio.sent)
        << seed << ": an 802.11 channel with contention loses some";
    EXPECT_LT(radio.worst_rms_after, 0.05) << seed;
    EXPECT_LT(radio.worst_rms_after, 1.1 * ideal.worst_rms_after + 0.002) << seed;
  }
}

TEST(Radio, AtALowerPoseRateTheChannelCarriesFewerSamplesAndDeliversThemAll) {
  Scenario sc = radio_column(311);
  sc.run.network.radio->pose_every_ticks = 5;  // 10 Hz
  sc.metrics.pose_every_ticks = 5;
  const Outcome slow = run(sc);
  const Outcome full = run(radio_column(311));
  EXPECT_NEAR(static_cast<double>(slow.sent), full.sent / 5.0, 12.0);  // one in five, every link
  EXPECT_GT(slow.delivered, 0.98 * slow.sent);  // a close formation: nearly all of them
  // Samples five times older on average, and no compensation in this scenario: the formation
  // holds, a little worse.
  EXPECT_GT(slow.worst_rms_after, full.worst_rms_after);
  EXPECT_LT(slow.worst_rms_after, 0.1);
}

TEST(Radio, RobotsOutOfRangeHearNothingAndNeverFormUp) {
  Scenario sc = radio_column(311);
  sc.run.network.radio->tx_power_dbm = -30.0;  // under -82 dBm beyond about half a metre
  const Outcome o = run(sc);
  EXPECT_GT(o.sent, 0u);
  EXPECT_EQ(o.delivered, 0u);
  EXPECT_GT(o.worst_final, 1.0);  // no follower has its reference's pose: none reaches its slot
}

}  // namespace
}  // namespace echelon
