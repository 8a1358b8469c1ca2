// The ns-3 channel on its own (no robots): what arrives follows from distance and contention,
// and a seed repeats a run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>

#include "echelon/channels/ns3_channel.hpp"

namespace echelon::channels {
namespace {

using formation::Arrival;
using formation::RadioSpec;

constexpr double kPeriod = 0.02;

std::unique_ptr<formation::Channel> make_ns3_channel(const RadioSpec& r,
                                                     const std::vector<std::uint32_t>& ids,
                                                     std::uint64_t seed, double period_s) {
  return ns3_channel_factory()(r, ids, seed, period_s);
}

RadioSpec radio() {
  RadioSpec r;
  r.payload_bytes = 284;
  return r;
}

struct Outcome {
  std::vector<std::vector<Arrival>> per_tick;
  std::vector<formation::ChannelLink> links;
  std::size_t arrivals() const {
    std::size_t n = 0;
    for (const auto& a : per_tick) n += a.size();
    return n;
  }
};

// n robots on a line `spacing` apart, every one sending every tick, for `ticks` ticks.
Outcome run(const RadioSpec& r, std::size_t n, double spacing, std::uint64_t ticks,
            std::uint64_t seed = 7) {
  std::vector<std::uint32_t> ids(n);
  std::iota(ids.begin(), ids.end(), 1u);
  auto channel = make_ns3_channel(r, ids, seed, kPeriod);
  std::vector<double> x(n), y(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) x[i] = spacing * static_cast<double>(i);
  Outcome out;
  for (std::uint64_t k = 0; k < ticks; ++k)
    out.per_tick.push_back(channel->step(k, x, y, std::vector<bool>(n, true)));
  out.links = channel->links();
  return out;
}

TEST(Ns3Channel, CloseRobotsHearNearlyEverythingAtTheNextTick) {
  const Outcome o = run(radio(), 2, 5.0, 500);
  // Each of the 2 x 500 samples is heard by the other robot: at the next tick, or the one
  // after when it left late in its period (the send spread is the whole period).
  EXPECT_GE(o.arrivals(), 0.99 * 2 * 499);
  std::size_t late = 0;
  for (std::uint64_t k = 0; k < o.per_tick.size(); ++k)
    for (const Arrival& a : o.per_tick[k]) {
      EXPECT_TRUE(a.tick == k || a.tick + 1 == k)
          << "sample of tick " << a.tick << " read at tick " << k + 1;
      late += a.tick + 1 == k;
      EXPECT_NE(a.from, a.to);
      // One 6 Mbit/s frame of some 350 bytes and its preamble: half a millisecond, plus the send
      // spread.
      EXPECT_LT(a.delay_us, 2000u);
      EXPECT_GT(a.delay_us, 400u);
    }
  EXPECT_GT(late, 0u);
  EXPECT_LT(late, 0.1 * o.arrivals());  // a frame of half a millisecond in a 20 ms period
}

TEST(Ns3Channel, RobotsOutOfRangeHearNothing) {
  const Outcome o = run(radio(), 2, 3000.0, 200);
  EXPECT_EQ(o.arrivals(), 0u);
  for (const auto& l : o.links) {
    EXPECT_EQ(l.sent, 200u);
    EXPECT_EQ(l.delivered, 0u);
  }
}

TEST(Ns3Channel, DeliveryFallsWithDistance) {
  // 0 dBm: the edge of the 6 Mbit/s range is some tens of metres with the exponent 3.
  RadioSpec r = radio();
  r.tx_power_dbm = 0.0;
  double previous = 1.0;
  int fell = 0;
  for (double d : {5.0, 20.0, 30.0, 35.0, 40.0, 60.0}) {
    const Outcome o = run(r, 2, d, 300);
    const double ratio = static_cast<double>(o.arrivals()) / (2 * 300);
    EXPECT_LE(ratio, previous + 0.02) << d << " m";
    fell += ratio < previous - 0.05;
    previous = ratio;
  }
  EXPECT_GT(fell, 0);
  EXPECT_LT(previous, 0.01);  // 60 m
}

TEST(Ns3Channel, FadingTurnsTheEdgeOfReceptionIntoASlope) {
  // Without fading 16 dBm reaches some 50 m and nothing beyond; with Rayleigh fading the
  // delivery falls over tens of metres and some frames get through past the edge.
  RadioSpec r = radio();
  const auto ratio = [&](double d) {
    return static_cast<double>(run(r, 2, d, 300).arrivals()) / 600;
  };
  EXPECT_GT(ratio(45.0), 0.99);
  EXPECT_EQ(ratio(60.0), 0.0);
  r.nakagami_m = 1.0;
  const double near = ratio(15.0), mid = ratio(45.0), far = ratio(60.0);
  EXPECT_GT(near, 0.8);
  EXPECT_LT(mid, near - 0.1);
  EXPECT_GT(mid, 0.1);
  EXPECT_GT(far, 0.0);
  EXPECT_LT(far, mid);
}

TEST(Ns3Channel, ACrowdedChannelDeliversLessAndLater) {
  // 60 ticks: 2880 frames of 48 robots already contend (and ns-3 under the sanitizers is slow).
  const Outcome few = run(radio(), 4, 2.0, 60);
  const Outcome many = run(radio(), 48, 0.5, 60);
  const auto ratio = [](const Outcome& o) {
    double sent = 0, delivered = 0;
    for (const auto& l : o.links) sent += l.sent, delivered += l.delivered;
    return delivered / sent;
  };
  const auto mean_delay = [](const Outcome& o) {
    double sum = 0, n = 0;
    for (const auto& l : o.links) sum += l.delay_sum_ms, n += l.delivered;
    return sum / n;
  };
  std::printf(
      "delivered: %.3f of 4 robots' samples, %.3f of 48's; mean delay %.2f ms and %.2f ms\n",
      ratio(few), ratio(many), mean_delay(few), mean_delay(many));
  EXPECT_GT(ratio(few), 0.98);
  EXPECT_LT(ratio(many), ratio(few) - 0.05);
  EXPECT_GT(mean_delay(many), 2.0 * mean_delay(few));
}

TEST(Ns3Channel, ASeedRepeatsTheRunInOneProcess) {
  RadioSpec faded = radio();
  faded.nakagami_m = 1.0;  // fading draws too
  const Outcome a = run(faded, 16, 4.0, 60, 11);
  const Outcome b = run(faded, 16, 4.0, 60, 11);
  ASSERT_EQ(a.per_tick.size(), b.per_tick.size());
  for (std::size_t k = 0; k < a.per_tick.size(); ++k) {
    ASSERT_EQ(a.per_tick[k].size(), b.per_tick[k].size()) << k;
    for (std::size_t i = 0; i < a.per_tick[k].size(); ++i) {
      EXPECT_EQ(a.per_tick[k][i].from, b.per_tick[k][i].from);
      EXPECT_EQ(a.per_tick[k][i].to, b.per_tick[k][i].to);
      EXPECT_EQ(a.per_tick[k][i].tick, b.per_tick[k][i].tick);
      EXPECT_EQ(a.per_tick[k][i].delay_us, b.per_tick[k][i].delay_us);
    }
  }
  const Outcome c = run(faded, 16, 4.0, 60, 12);
  bool differs = c.arrivals() != a.arrivals();
  for (std::size_t k = 0; !differs && k < a.per_tick.size(); ++k)
    for (std::size_t i = 0; !differs && i < a.per_tick[k].size() && i < c.per_tick[k].size(); ++i)
      differs = a.per_tick[k][i].delay_us != c.per_tick[k][i].delay_us;
  EXPECT_TRUE(differs) << "another seed, the same contention";
}

TEST(Ns3Channel, OnlyOneAtATimeAndBadRadiosAreRefused) {
  const std::vector<std::uint32_t> ids{1, 2};
  auto first = make_ns3_channel(radio(), ids, 1, kPeriod);
  EXPECT_THROW(make_ns3_channel(radio(), ids, 1, kPeriod), std::logic_error);
  first.reset();
  RadioSpec r = radio();
  r.rate_mbps = 7.0;
  EXPECT_THROW(make_ns3_channel(r, ids, 1, kPeriod), std::invalid_argument);
  r = radio();
  r.standard = "80211b";
  EXPECT_THROW(make_ns3_channel(r, ids, 1, kPeriod), std::invalid_argument);
  EXPECT_NO_THROW(make_ns3_channel(radio(), ids, 1, kPeriod));  // the refusals held nothing
}

TEST(Ns3Channel, SendersOnlySend) {
  std::vector<std::uint32_t> ids{1, 2, 3};
  auto channel = make_ns3_channel(radio(), ids, 3, kPeriod);
  std::vector<double> x{0, 2, 4}, y{0, 0, 0};
  std::map<std::uint32_t, std::size_t> from;
  for (std::uint64_t k = 0; k < 50; ++k)
    for (const Arrival& a : channel->step(k, x, y, {true, false, true})) ++from[a.from];
  EXPECT_EQ(from[2], 0u);
  EXPECT_GE(from[1], 95u);  // to robots 2 and 3, 50 ticks
  EXPECT_GE(from[3], 95u);
}

}  // namespace
}  // namespace echelon::channels
