// The transport model's decisions on datagrams (network.model: transport): who is impaired,
// and the wire's capacity as a queue that delays, then drops.
#include <gtest/gtest.h>

#include <chrono>

#include "echelon/common/impaired_transport.hpp"

namespace echelon::dds {
namespace {

using namespace std::chrono_literals;

formation::NetworkSpec capacity(double kbps) {
  formation::LinkImpairment im;
  im.bandwidth_kbps = kbps;
  return {{{0, std::nullopt, im}}, 1, std::nullopt};
}

const GuidPrefix kRobot0{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};

TEST(WireImpairment, OnlyDatagramsFromKnownRobotsAreImpaired) {
  WireImpairment wire(1, capacity(80));
  const GuidPrefix stranger{9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9, 9};
  EXPECT_FALSE(wire.decide(kRobot0.data(), 100).impaired);  // not learnt yet: the simulator, say
  wire.learn(kRobot0, 0);
  EXPECT_TRUE(wire.decide(kRobot0.data(), 100).impaired);
  EXPECT_FALSE(wire.decide(stranger.data(), 100).impaired);
}

TEST(WireImpairment, ACapacityQueuesDatagramsAndDropsWhatWouldWaitOverASecond) {
  // 80 kbit/s: a 1000-byte datagram takes 8000 / 80 = 100 ms on the link.
  WireImpairment wire(1, capacity(80));
  wire.learn(kRobot0, 0);
  const auto t0 = std::chrono::steady_clock::now();
  WireImpairment::Fate f = wire.decide(kRobot0.data(), 1000, t0);
  EXPECT_FALSE(f.drop);
  EXPECT_NEAR(f.delay_ms, 100.0, 1e-6);
  f = wire.decide(kRobot0.data(), 1000, t0);  // behind the first
  EXPECT_NEAR(f.delay_ms, 200.0, 1e-6);
  // Ten in a burst fill the second of buffer: the next waits 1000 ms, the one after is dropped.
  for (int i = 0; i < 8; ++i) wire.decide(kRobot0.data(), 1000, t0);
  EXPECT_NEAR(wire.decide(kRobot0.data(), 1000, t0).delay_ms, 1100.0, 1e-6);
  EXPECT_TRUE(wire.decide(kRobot0.data(), 1000, t0).drop);
  // Once the link has drained, a datagram goes straight on again.
  EXPECT_NEAR(wire.decide(kRobot0.data(), 1000, t0 + 5s).delay_ms, 100.0, 1e-6);
}

TEST(WireImpairment, NetSetReplacesTheLinksImpairment) {
  WireImpairment wire(1, capacity(0));
  wire.learn(kRobot0, 0);
  formation::LinkImpairment im;
  im.delay_ms = 150;
  wire.set(0, im);
  EXPECT_EQ(wire.between(0).delay_ms, 150.0);
  EXPECT_NEAR(wire.decide(kRobot0.data(), 100).delay_ms, 150.0, 1e-9);
}

}  // namespace
}  // namespace echelon::dds
