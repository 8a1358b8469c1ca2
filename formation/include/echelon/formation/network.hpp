// The formation network: what robots tell each other (their poses), and the sim-time link model
// that decides, per link and per sample, whether and when a sample arrives and how noisy it is
// read. Pure and seeded: the in-process runner and the DDS robot agents apply the same model
// where samples are received, so a lockstep run over DDS equals the in-process run with any
// impairment.
//
// Time is in ticks. A robot publishes its pose after deciding tick m; the sample can be used at
// tick m + 1 + floor(delay / period) at the earliest (a perfect link: the pose of tick k - 1 at
// tick k; docs/architecture.md says why not tick k).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "echelon/controllers/types.hpp"
#include "echelon/formation/channel.hpp"

namespace echelon::formation {

// What a robot publishes to the others once per tick (the robot-to-robot pose topic).
struct PoseSample {
  std::uint32_t robot = 0;
  std::uint64_t tick = 0;           // the tick whose state it carries
  control::RobotMeasurement state;  // its own, from on-board sensing
  // What a follower of this robot needs (chains): what this robot keeps station on, as it
  // sees it (a follower's received reference; none for the leader or an idle robot).
  bool has_station = false;
  control::RobotMeasurement station;
  // Agreement on planned transitions: the plan this robot acts on, and the planning inputs it
  // offers for it: its own state at the plan's switch tick, and at input_tick (a later
  // replan's; the switch tick when none has been asked for).
  std::uint32_t epoch = 0;
  control::RobotMeasurement switch_state;
  std::uint64_t input_tick = 0;
  control::RobotMeasurement input_state;
  // The torques it commanded for the period after `tick` (its safety filter's output): the
  // others' safety filters step it forward exactly.
  std::optional<control::WheelTorqueCommand> command;
};

// Gaussian noise on a received sample's state (one draw per sample and link).
struct LinkNoise {
  double position_m = 0.0;
  double heading_rad = 0.0;
  double speed_mps = 0.0;
  double yaw_rate_radps = 0.0;
  bool any() const {
    return position_m > 0 || heading_rad > 0 || speed_mps > 0 || yaw_rate_radps > 0;
  }
  // Its keys under a link's `noise:` (standard deviations).
  template <class Fields>
  void fields(Fields& f) {
    f.non_negative("position_m", position_m);
    f.non_negative("heading_rad", heading_rad);
    f.non_negative("speed_mps", speed_mps);
    f.non_negative("yaw_rate_radps", yaw_rate_radps);
  }
};

// Gilbert-Elliott burst loss: a two-state chain advanced once per sample.
struct BurstLoss {
  double p_good_to_bad = 0.0;
  double p_bad_to_good = 1.0;
  double loss_good = 0.0;
  double loss_bad = 1.0;
  // Its keys under a link's `burst:`.
  template <class Fields>
  void fields(Fields& f) {
    f.probability("p_good_to_bad", p_good_to_bad);
    f.probability("p_bad_to_good", p_bad_to_good);
    f.probability("loss_good", loss_good);
    f.probability("loss_bad", loss_bad);
  }
};

// One directed link's impairment (what a `network.links` entry resolves to).
struct LinkImpairment {
  double delay_ms = 0.0;
  double jitter_ms = 0.0;  // standard deviation of a Gaussian added to the delay (cut at 0)
  double loss = 0.0;       // Bernoulli, per sample (ignored when burst is given)
  std::optional<BurstLoss> burst;
  double duplicate = 0.0;  // probability of a second copy with its own delay
  // The wire's capacity (transport model only; 0: unlimited): each datagram takes size / rate
  // on the link after those before it, and one that would wait more than a second is dropped.
  double bandwidth_kbps = 0.0;
  LinkNoise noise;
  bool perfect() const {
    return delay_ms == 0 && jitter_ms == 0 && loss == 0 && !burst && duplicate == 0 &&
           bandwidth_kbps == 0 && !noise.any();
  }
  // Its keys in a `network.links` entry (burst and noise are maps of their own).
  template <class Fields>
  void fields(Fields& f) {
    f.non_negative("delay_ms", delay_ms);
    f.non_negative("jitter_ms", jitter_ms);
    f.probability("loss", loss);
    f.probability("duplicate", duplicate);
    f.non_negative("bandwidth_kbps", bandwidth_kbps);
  }
};

// A `network.links` entry: from and to are robot ids, nullopt for '*'.
struct LinkRule {
  std::optional<std::uint32_t> from, to;
  LinkImpairment impairment;
};

// The network of a run: rules applied in order (a later rule that matches a link replaces an
// earlier one), and the seed of every link's random stream. With a radio, a channel
// (channel.hpp) decides every delivery instead, and there are no rules.
struct NetworkSpec {
  std::vector<LinkRule> links;
  std::uint64_t seed = 0;
  std::optional<RadioSpec> radio;
  LinkImpairment between(std::uint32_t from, std::uint32_t to) const;
};

// What the link model says of one sample on one link.
struct Delivery {
  bool lost = false;
  std::uint64_t usable_tick = 0;      // the first tick at which the receiver has it
  double noise[5] = {0, 0, 0, 0, 0};  // standard normal draws: x, y, heading, speed, yaw rate
};

// One directed link's model: decides samples in tick order, the same draws for every sample
// whatever its outcome, so that the outcome of sample m depends on the seed and m alone (a
// perfect link skips them, and makes them up if it stops being perfect).
class LinkModel {
 public:
  LinkModel(std::uint32_t from, std::uint32_t to, const LinkImpairment& impairment,
            std::uint64_t seed, double period_s);
  // The next sample's fate (samples are decided for ticks 0, 1, 2, ... in order).
  Delivery next(std::uint64_t tick);
  const LinkImpairment& impairment() const { return impairment_; }
  // From the next sample on (echelon net set in a real-time run).
  void set_impairment(const LinkImpairment& impairment) { impairment_ = impairment; }

 private:
  // A sample's draws: the Gilbert-Elliott state's, loss, delay, the copy's, its loss, its
  // delay; and the noise.
  std::array<double, 6> draw(double (&noise)[5]);

  LinkImpairment impairment_;
  double period_s_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::normal_distribution<double> gauss_{0.0, 1.0};
  bool bad_ = false;        // Gilbert-Elliott state
  std::uint64_t owed_ = 0;  // samples decided while perfect, whose draws were skipped
};

// One robot's view of the others: the samples that have come over the network, and the link
// model that decides which of them this robot has at each tick (with a radio, the channel
// decides: its arrivals are given to deliver()).
class PeerView {
 public:
  PeerView(std::uint32_t self, const std::vector<std::uint32_t>& robots, const NetworkSpec& net,
           double period_s);

  // The channel's word (network.radio): the peer's sample of `tick` is read from tick `usable`.
  // Given again, or for a sample older than the one read, it is ignored.
  void deliver(std::uint32_t peer, std::uint64_t tick, std::uint64_t usable);

  // A sample from the network (any order; a copy of one already held is ignored).
  void receive(const PoseSample& sample);
  // The samples of `peers` that the link model delivers by tick k and that have not come over
  // the network yet (peer, tick): a lockstep receiver waits for them. Peers marked gone are not
  // waited for.
  std::vector<std::pair<std::uint32_t, std::uint64_t>> missing(
      std::uint64_t k, const std::vector<std::uint32_t>& peers);
  // Moves to tick k: for each peer, the newest sample the model delivers by k that has come.
  void advance(std::uint64_t k);
  // The newest sample of a peer as this robot reads it (the link's noise applied), nullptr
  // when none has come.
  const PoseSample* latest(std::uint32_t peer) const;
  // A peer whose process has gone (its writer unmatched): not waited for until it is back.
  void set_gone(std::uint32_t peer, bool gone);
  // The link from a peer (a real-time run changed at run time; false: no such peer).
  bool set_link(std::uint32_t peer, const LinkImpairment& impairment);
  const LinkImpairment* link(std::uint32_t peer) const;

  struct Counters {
    std::uint64_t decided = 0, lost = 0, used = 0;
  };
  const Counters& counters(std::uint32_t peer) const;

 private:
  struct Peer {
    explicit Peer(LinkModel l) : link(std::move(l)) {}
    LinkModel link;
    std::uint64_t decided_up_to = 0;  // samples of ticks below this are decided
    std::deque<std::pair<std::uint64_t, Delivery>> pending;  // not lost, not yet usable or newer
    std::vector<PoseSample> received;  // come over the network, unused; by tick, one per tick
    std::optional<PoseSample> latest;  // as read (noise applied)
    bool gone = false;
    Counters counters;
    std::uint64_t delivered = 0;  // by the channel
    std::uint32_t id = 0;
  };
  // Decides every sample of ticks before k; returns the newest one usable at k, if any.
  std::optional<std::pair<std::uint64_t, Delivery>> target(Peer& p, std::uint64_t k);

  // By id. Flat containers: at scale every robot hears every other, and a tree node per peer
  // and per sample was most of an in-process run's time (docs/results.md, "A large fleet").
  Peer* find(std::uint32_t id);
  const Peer* find(std::uint32_t id) const;
  std::vector<Peer> peers_;
  bool channel_ = false;     // deliveries come from deliver(), not from the link models
  std::uint32_t every_ = 1;  // the channel carries the samples of every this many ticks
};

// A pose predicted forward by `age_s` at constant speed and yaw rate (a unicycle arc): how a
// follower compensates the age of what it received.
control::RobotMeasurement predict(const control::RobotMeasurement& m, double age_s);

}  // namespace echelon::formation
