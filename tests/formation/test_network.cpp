// The sim-time link model and a robot's view of its peers: when a sample is read, how often it
// is lost, and that the same seed gives the same network.
#include <gtest/gtest.h>

#include <cmath>

#include "echelon/formation/network.hpp"

namespace echelon::formation {
namespace {

constexpr double kPeriod = 0.02;

PoseSample sample(std::uint32_t robot, std::uint64_t tick) {
  PoseSample s;
  s.robot = robot;
  s.tick = tick;
  s.state.x_m = static_cast<double>(tick);  // tells the samples apart
  return s;
}

NetworkSpec one_rule(const LinkImpairment& im) {
  return {{{std::nullopt, std::nullopt, im}}, 7, std::nullopt};
}

TEST(LinkModel, APerfectLinkDeliversEverySampleAtTheNextTick) {
  LinkModel link(0, 1, {}, 1, kPeriod);
  for (std::uint64_t m = 0; m < 100; ++m) {
    const Delivery d = link.next(m);
    EXPECT_FALSE(d.lost);
    EXPECT_EQ(d.usable_tick, m + 1);
  }
}

TEST(LinkModel, DelayIsQuantizedToTheTicksAfterTheSampleArrives) {
  // Sent just after tick m, 100 ms on the way: it arrives just after tick m + 5 and is read at
  // m + 6. 19 ms still makes the next tick; exactly one period does not.
  for (auto [delay, ticks] : {std::pair{100.0, 6u}, std::pair{19.0, 1u}, std::pair{20.0, 2u}}) {
    LinkImpairment im;
    im.delay_ms = delay;
    LinkModel link(0, 1, im, 1, kPeriod);
    EXPECT_EQ(link.next(10).usable_tick, 10u + ticks) << delay;
  }
}

// The share of n samples a link with `im` loses.
double lost_share(const LinkImpairment& im, std::uint64_t seed, int n) {
  LinkModel link(0, 1, im, seed, kPeriod);
  int lost = 0;
  for (int m = 0; m < n; ++m) lost += link.next(m).lost;
  return lost / double(n);
}

TEST(LinkModel, BernoulliLossLosesItsShare) {
  LinkImpairment im;
  im.loss = 0.2;
  // Binomial over 100000 samples: sd = sqrt(p (1 - p) / n) = 0.00126; 5 sd.
  EXPECT_NEAR(lost_share(im, 3, 100000), 0.2, 0.0064);
}

TEST(LinkModel, GilbertElliottLosesInBurstsAtTheChainsStationaryRate) {
  // Stationary share of the bad state: p_gb / (p_gb + p_bg) = 0.05 / 0.25 = 0.2; loss
  // 0.2 x 0.9 + 0.8 x 0.01 = 0.188. Runs of the bad state last 1 / p_bg = 5 samples on average,
  // so losses come in bursts: mean run of consecutive losses well above Bernoulli's 1/(1-p).
  LinkImpairment im;
  im.burst = BurstLoss{0.05, 0.2, 0.01, 0.9};
  LinkModel link(0, 1, im, 5, kPeriod);
  int lost = 0, runs = 0;
  bool previous = false;
  const int n = 200000;
  for (int m = 0; m < n; ++m) {
    const bool l = link.next(m).lost;
    lost += l;
    if (l && !previous) ++runs;
    previous = l;
  }
  EXPECT_NEAR(lost / double(n), 0.188, 0.01);
  const double mean_run = static_cast<double>(lost) / runs;
  EXPECT_GT(mean_run, 2.0 * (1.0 / (1.0 - 0.188)));
}

TEST(LinkModel, ADuplicateOnlyHelps) {
  // Both copies must be lost: 0.3^2 = 0.09 with every sample duplicated.
  LinkImpairment im;
  im.loss = 0.3;
  im.duplicate = 1.0;
  EXPECT_NEAR(lost_share(im, 9, 100000), 0.09, 0.005);
}

TEST(LinkModel, TheSameSeedGivesTheSameNetworkAndLinksDiffer) {
  LinkImpairment im;
  im.loss = 0.3;
  im.delay_ms = 50;
  im.jitter_ms = 30;
  LinkModel a(0, 1, im, 11, kPeriod), b(0, 1, im, 11, kPeriod), other(0, 2, im, 11, kPeriod);
  int differ = 0;
  for (std::uint64_t m = 0; m < 1000; ++m) {
    const Delivery x = a.next(m), y = b.next(m), z = other.next(m);
    EXPECT_EQ(x.lost, y.lost);
    EXPECT_EQ(x.usable_tick, y.usable_tick);
    EXPECT_EQ(x.noise[0], y.noise[0]);
    differ += x.lost != z.lost || x.usable_tick != z.usable_tick;
  }
  EXPECT_GT(differ, 300);
}

TEST(LinkModel, AFatesDrawsDoNotDependOnWhatIsConfigured) {
  // Noise switched on does not move the loss pattern: every sample takes the same draws.
  LinkImpairment lossy;
  lossy.loss = 0.25;
  LinkImpairment noisy = lossy;
  noisy.noise.position_m = 0.1;
  LinkModel a(0, 1, lossy, 13, kPeriod), b(0, 1, noisy, 13, kPeriod);
  for (std::uint64_t m = 0; m < 1000; ++m) EXPECT_EQ(a.next(m).lost, b.next(m).lost);
}

TEST(LinkModel, APerfectSpellSkipsItsDrawsAndMakesThemUpWhenImpaired) {
  // A perfect link draws nothing; impaired later (echelon net set), sample m's fate is still
  // what it is on a link impaired from the start: the skipped draws are made up first.
  LinkImpairment lossy;
  lossy.loss = 0.3;
  lossy.delay_ms = 30;
  lossy.jitter_ms = 20;
  lossy.noise.position_m = 0.1;
  LinkModel spell(4, 9, {}, 21, kPeriod), always(4, 9, lossy, 21, kPeriod);
  for (std::uint64_t m = 0; m < 200; ++m) {
    const Delivery d = spell.next(m);
    EXPECT_FALSE(d.lost);
    EXPECT_EQ(d.usable_tick, m + 1);
    EXPECT_EQ(d.noise[0], 0.0);
    always.next(m);
  }
  spell.set_impairment(lossy);
  int lost = 0;
  for (std::uint64_t m = 200; m < 1200; ++m) {
    const Delivery x = spell.next(m), y = always.next(m);
    EXPECT_EQ(x.lost, y.lost);
    EXPECT_EQ(x.usable_tick, y.usable_tick);
    EXPECT_EQ(x.noise[4], y.noise[4]);
    lost += x.lost;
  }
  EXPECT_GT(lost, 200);  // the impairment did take effect
}

TEST(NetworkSpec, ALaterRuleThatMatchesReplacesAnEarlierOne) {
  LinkImpairment everywhere, from_leader;
  everywhere.loss = 0.1;
  from_leader.delay_ms = 80;
  const NetworkSpec net{
      {{std::nullopt, std::nullopt, everywhere}, {0, std::nullopt, from_leader}}, 1, std::nullopt};
  EXPECT_EQ(net.between(0, 2).delay_ms, 80.0);
  EXPECT_EQ(net.between(0, 2).loss, 0.0);
  EXPECT_EQ(net.between(1, 2).loss, 0.1);
  EXPECT_TRUE(NetworkSpec{}.between(3, 4).perfect());
}

TEST(PeerView, ReadsThePoseOfTheTickBeforeOnAPerfectNetwork) {
  PeerView view(1, {0, 1, 2}, {}, kPeriod);
  view.advance(0);
  EXPECT_EQ(view.latest(0), nullptr);  // nothing can have come at the first tick
  for (std::uint64_t k = 0; k < 50; ++k) {
    view.receive(sample(0, k));
    view.receive(sample(2, k));
    view.advance(k + 1);
    ASSERT_NE(view.latest(0), nullptr);
    EXPECT_EQ(view.latest(0)->tick, k);
    EXPECT_EQ(view.latest(2)->tick, k);
  }
  EXPECT_EQ(view.latest(1), nullptr);  // itself: never a peer
}

TEST(PeerView, TakesSamplesOutOfOrderAndKeepsTheFirstCopyOfATick) {
  PeerView view(1, {0, 1}, {}, kPeriod);
  view.advance(0);
  view.receive(sample(0, 1));
  view.receive(sample(0, 0));  // older, after a newer one: still read in its turn
  PoseSample copy = sample(0, 1);
  copy.state.x_m = 100.0;
  view.receive(copy);  // a second copy of tick 1: the first one stays
  view.advance(1);
  ASSERT_NE(view.latest(0), nullptr);
  EXPECT_EQ(view.latest(0)->tick, 0u);
  view.advance(2);
  EXPECT_EQ(view.latest(0)->tick, 1u);
  EXPECT_EQ(view.latest(0)->state.x_m, 1.0);
  view.receive(sample(0, 0));  // older than what it reads: ignored
  view.advance(3);
  EXPECT_EQ(view.latest(0)->tick, 1u);
}

TEST(PeerView, SaysWhatALockstepReceiverMustWaitFor) {
  PeerView view(1, {0, 1, 2}, {}, kPeriod);
  view.advance(0);
  EXPECT_TRUE(view.missing(0, {0, 2}).empty());
  // At tick 1 the samples of tick 0 are due: missing until they come.
  const auto due = view.missing(1, {0, 2});
  ASSERT_EQ(due.size(), 2u);
  EXPECT_EQ(due[0], (std::pair<std::uint32_t, std::uint64_t>{0, 0}));
  view.receive(sample(0, 0));
  EXPECT_EQ(view.missing(1, {0, 2}).size(), 1u);
  EXPECT_TRUE(view.missing(1, {0}).empty());  // only who it listens to
  view.set_gone(2, true);                     // a peer whose process has gone: not waited for
  EXPECT_TRUE(view.missing(1, {0, 2}).empty());
}

TEST(PeerView, OnALossyLinkHoldsTheLastSampleAndNeverGoesBack) {
  LinkImpairment im;
  im.loss = 0.4;
  im.delay_ms = 40;
  im.jitter_ms = 40;  // reorders: a newer sample may come before an older one
  PeerView view(1, {0, 1}, one_rule(im), kPeriod);
  std::uint64_t last = 0;
  bool any = false;
  int held = 0;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    view.receive(sample(0, k));
    view.advance(k + 1);
    const PoseSample* s = view.latest(0);
    if (!s) continue;
    if (any) {
      EXPECT_GE(s->tick, last);
    }
    held += any && s->tick == last;
    last = s->tick;
    any = true;
    EXPECT_LE(s->tick, k);  // one tick at least on the way
  }
  EXPECT_TRUE(any);
  EXPECT_GT(held, 500);  // 40 % lost and 2-4 ticks late: often nothing newer
  const auto& c = view.counters(0);
  EXPECT_EQ(c.decided, 2000u);
  EXPECT_NEAR(static_cast<double>(c.lost) / c.decided, 0.4, 0.05);
}

TEST(PeerView, WithARadioReadsWhatTheChannelDeliveredAndWaitsForExactlyThat) {
  NetworkSpec net;
  net.radio = RadioSpec{};
  PeerView view(1, {0, 1, 2}, net, kPeriod);
  // Nothing delivered: nothing is waited for and nothing read, whatever came over DDS.
  view.receive(sample(0, 0));
  view.receive(sample(2, 0));
  EXPECT_TRUE(view.missing(1, {0, 2}).empty());
  view.advance(1);
  EXPECT_EQ(view.latest(0), nullptr);
  // The channel delivered robot 2's sample of tick 1 by tick 2; it has not come over DDS yet.
  view.deliver(2, 1, 2);
  view.deliver(2, 1, 2);  // the same word twice (a world sample taken again): once
  const auto due = view.missing(2, {0, 2});
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0], (std::pair<std::uint32_t, std::uint64_t>{2, 1}));
  view.receive(sample(2, 1));
  EXPECT_TRUE(view.missing(2, {0, 2}).empty());
  view.advance(2);
  ASSERT_NE(view.latest(2), nullptr);
  EXPECT_EQ(view.latest(2)->tick, 1u);
  EXPECT_EQ(view.latest(0), nullptr);
  // A delivery older than what is read is ignored; one that is not usable yet is not read.
  view.deliver(2, 0, 3);
  view.receive(sample(2, 3));
  view.deliver(2, 3, 5);
  view.advance(4);
  EXPECT_EQ(view.latest(2)->tick, 1u);
  view.advance(5);
  EXPECT_EQ(view.latest(2)->tick, 3u);
  // Every sample of ticks before 5 counts as sent; robot 2's two delivered, the rest lost.
  EXPECT_EQ(view.counters(2).decided, 5u);
  EXPECT_EQ(view.counters(2).lost, 3u);
  EXPECT_EQ(view.counters(0).lost, 5u);
}

TEST(PeerView, AppliesTheLinksNoiseToTheStateOnly) {
  LinkImpairment im;
  im.noise.position_m = 0.1;
  PeerView view(1, {0, 1}, one_rule(im), kPeriod);
  PoseSample s = sample(0, 0);
  s.input_state.x_m = 4.0;
  view.receive(s);
  view.advance(1);
  ASSERT_NE(view.latest(0), nullptr);
  EXPECT_NE(view.latest(0)->state.x_m, 0.0);
  // The planning input is data every agent must hold alike: untouched.
  EXPECT_EQ(view.latest(0)->input_state.x_m, 4.0);
}

TEST(Predict, FollowsTheArcOfConstantSpeedAndYawRate) {
  // A quarter circle of radius 2 m at 1 m/s: yaw rate 0.5 rad/s, pi seconds.
  const control::RobotMeasurement m{2.0, 0.0, M_PI / 2, 1.0, 0.5};
  const auto p = predict(m, M_PI);
  EXPECT_NEAR(p.x_m, 0.0, 1e-12);
  EXPECT_NEAR(p.y_m, 2.0, 1e-12);
  EXPECT_NEAR(p.heading_rad, M_PI, 1e-12);
  // Straight on.
  const auto q = predict({1.0, 1.0, 0.0, 2.0, 0.0}, 0.5);
  EXPECT_NEAR(q.x_m, 2.0, 1e-12);
  EXPECT_NEAR(q.y_m, 1.0, 1e-12);
}

}  // namespace
}  // namespace echelon::formation
