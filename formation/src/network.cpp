#include "echelon/formation/network.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <stdexcept>

namespace echelon::formation {

namespace {

// How far back a view keeps samples that were not read (500 ticks: 10 s at 50 Hz, far beyond
// any delay worth running).
constexpr std::uint64_t kWindowTicks = 500;

// splitmix64: spreads (seed, from, to) into independent generator seeds.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

LinkImpairment NetworkSpec::between(std::uint32_t from, std::uint32_t to) const {
  LinkImpairment out;
  for (const LinkRule& r : links)
    if ((!r.from || *r.from == from) && (!r.to || *r.to == to)) out = r.impairment;
  return out;
}

LinkModel::LinkModel(std::uint32_t from, std::uint32_t to, const LinkImpairment& impairment,
                     std::uint64_t seed, double period_s)
    : impairment_(impairment),
      period_s_(period_s),
      rng_(mix(mix(seed) ^ (static_cast<std::uint64_t>(from) << 32 | to))) {
  if (!(period_s > 0.0)) throw std::invalid_argument("link model: the period must be > 0");
}

std::array<double, 6> LinkModel::draw(double (&noise)[5]) {
  // In this order (a braced list is evaluated left to right).
  const std::array<double, 6> u = {uniform_(rng_), uniform_(rng_), gauss_(rng_),
                                   uniform_(rng_), uniform_(rng_), gauss_(rng_)};
  for (double& n : noise) n = gauss_(rng_);
  return u;
}

Delivery LinkModel::next(std::uint64_t tick) {
  Delivery d;
  // A perfect link delivers every sample at the next tick, whatever it would draw: it draws
  // nothing (in a large fleet the draws were most of the cost), and owes them. (So a sample
  // decided on a perfect link and read after noise was switched on, which only real time can
  // do, is read without noise; the draws owed are made in the tick the link changes.)
  if (impairment_.perfect()) {
    ++owed_;
    d.usable_tick = tick + 1;
    return d;
  }
  // Otherwise always the same eleven draws, whatever is configured, so that the fate of a
  // sample does not depend on which impairments are on; first those a perfect spell skipped
  // (echelon net set), so that it depends on the seed and the sample's number alone.
  for (; owed_ > 0; --owed_) draw(d.noise);
  const auto [u_state, u_loss, g_delay, u_dup, u_loss2, g_delay2] = draw(d.noise);
  const LinkImpairment& im = impairment_;
  double loss = im.loss;
  if (im.burst) {
    bad_ = bad_ ? u_state >= im.burst->p_bad_to_good : u_state < im.burst->p_good_to_bad;
    loss = bad_ ? im.burst->loss_bad : im.burst->loss_good;
  }
  // A sample sent after tick m is read at the first tick after it arrives: m + 1 at best.
  const auto usable = [&](double g) {
    const double delay_s = std::max(0.0, im.delay_ms + im.jitter_ms * g) * 1e-3;
    return tick + 1 + static_cast<std::uint64_t>(std::floor(delay_s / period_s_ + 1e-9));
  };
  const bool first_lost = u_loss < loss;
  const bool copy = u_dup < im.duplicate;
  const bool copy_lost = !copy || u_loss2 < loss;
  d.lost = first_lost && copy_lost;
  if (!first_lost) d.usable_tick = usable(g_delay);
  if (!copy_lost) {
    const std::uint64_t second = usable(g_delay2);
    d.usable_tick = first_lost ? second : std::min(d.usable_tick, second);
  }
  return d;
}

PeerView::PeerView(std::uint32_t self, const std::vector<std::uint32_t>& robots,
                   const NetworkSpec& net, double period_s)
    : channel_(net.radio.has_value()),
      every_(net.radio ? std::max<std::uint32_t>(1, net.radio->pose_every_ticks) : 1) {
  std::vector<std::uint32_t> ids;
  for (std::uint32_t id : robots)
    if (id != self) ids.push_back(id);
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  peers_.reserve(ids.size());
  for (std::uint32_t id : ids) {
    peers_.emplace_back(LinkModel(id, self, net.between(id, self), net.seed, period_s));
    peers_.back().id = id;
  }
}

PeerView::Peer* PeerView::find(std::uint32_t id) {
  const auto it = std::lower_bound(peers_.begin(), peers_.end(), id,
                                   [](const Peer& p, std::uint32_t v) { return p.id < v; });
  return it != peers_.end() && it->id == id ? &*it : nullptr;
}

const PeerView::Peer* PeerView::find(std::uint32_t id) const {
  return const_cast<PeerView*>(this)->find(id);
}

namespace {
// The first received sample of a tick not below `tick` (received is sorted by tick).
std::vector<PoseSample>::iterator first_from(std::vector<PoseSample>& v, std::uint64_t tick) {
  return std::lower_bound(v.begin(), v.end(), tick,
                          [](const PoseSample& s, std::uint64_t t) { return s.tick < t; });
}
}  // namespace

void PeerView::receive(const PoseSample& s) {
  Peer* found = find(s.robot);
  if (!found) return;  // itself, or a stranger
  Peer& p = *found;
  p.gone = false;
  if (p.latest && s.tick <= p.latest->tick) return;  // older than what it reads already
  // In tick order as a rule: at the back, else in its place; a copy of one held is ignored.
  if (p.received.empty() || p.received.back().tick < s.tick) {
    p.received.push_back(s);
    return;
  }
  const auto at = first_from(p.received, s.tick);
  if (at->tick != s.tick) p.received.insert(at, s);
}

void PeerView::deliver(std::uint32_t peer, std::uint64_t tick, std::uint64_t usable) {
  Peer* found = find(peer);
  if (!channel_ || !found) return;
  Peer& p = *found;
  if (p.latest && tick <= p.latest->tick) return;
  if (tick >= usable) return;  // never before the tick after it was sent: not the channel's word
  // In tick order (a channel delivers a sender's samples in order, but nothing relies on it).
  auto at = p.pending.end();
  while (at != p.pending.begin() && std::prev(at)->first >= tick) --at;
  if (at != p.pending.end() && at->first == tick) return;
  Delivery d;
  d.usable_tick = usable;
  p.pending.insert(at, {tick, d});
  ++p.delivered;
}

std::optional<std::pair<std::uint64_t, Delivery>> PeerView::target(Peer& p, std::uint64_t k) {
  // The channel's samples: every one of ticks before k that went on the air (pose_rate_hz) was
  // sent; what did not come is lost.
  if (channel_ && p.decided_up_to < k) {
    // The ticks t in [decided_up_to, k) with (t + peer) % e == 0 (on_air).
    const std::uint64_t e = every_, r = p.id;
    p.counters.decided += (k + r + e - 1) / e - (p.decided_up_to + r + e - 1) / e;
    p.decided_up_to = k;
    p.counters.lost = p.counters.decided - std::min(p.delivered, p.counters.decided);
  }
  for (; !channel_ && p.decided_up_to < k; ++p.decided_up_to) {
    Delivery d = p.link.next(p.decided_up_to);
    ++p.counters.decided;
    if (d.lost)
      ++p.counters.lost;
    else
      p.pending.emplace_back(p.decided_up_to, d);
  }
  for (auto it = p.pending.rbegin(); it != p.pending.rend(); ++it)
    if (it->second.usable_tick <= k) return *it;
  return std::nullopt;
}

std::vector<std::pair<std::uint32_t, std::uint64_t>> PeerView::missing(
    std::uint64_t k, const std::vector<std::uint32_t>& peers) {
  std::vector<std::pair<std::uint32_t, std::uint64_t>> out;
  for (std::uint32_t id : peers) {
    Peer* found = find(id);
    if (!found) continue;
    Peer& p = *found;
    const auto t = target(p, k);
    if (!t || p.gone || (p.latest && p.latest->tick >= t->first)) continue;
    const auto got = first_from(p.received, t->first);
    if (got == p.received.end() || got->tick != t->first) out.emplace_back(id, t->first);
  }
  return out;
}

void PeerView::advance(std::uint64_t k) {
  for (Peer& p : peers_) {
    target(p, k);
    // The newest sample that is usable by k and has come (over DDS in real time it may not
    // have: then an older one, or the one read before).
    for (auto it = p.pending.rbegin(); it != p.pending.rend(); ++it) {
      if (it->second.usable_tick > k) continue;
      if (p.latest && it->first <= p.latest->tick) break;
      const auto got = first_from(p.received, it->first);
      if (got == p.received.end() || got->tick != it->first) continue;
      PoseSample s = *got;
      const LinkNoise& n = p.link.impairment().noise;
      const double* g = it->second.noise;
      s.state.x_m += n.position_m * g[0];
      s.state.y_m += n.position_m * g[1];
      s.state.heading_rad += n.heading_rad * g[2];
      s.state.speed_mps += n.speed_mps * g[3];
      s.state.yaw_rate_radps += n.yaw_rate_radps * g[4];
      p.latest = s;
      ++p.counters.used;
      break;
    }
    // A peer that has gone quiet (or a link that loses everything) must not grow these: a
    // sample older than the window can only be read when nothing newer ever arrives.
    while (p.pending.size() > kWindowTicks) p.pending.pop_front();
    if (k > kWindowTicks)
      p.received.erase(p.received.begin(), first_from(p.received, k - kWindowTicks));
    if (!p.latest) continue;
    // What is not newer than the sample read can never be read.
    const std::uint64_t read = p.latest->tick;
    while (!p.pending.empty() && p.pending.front().first <= read) p.pending.pop_front();
    p.received.erase(p.received.begin(), first_from(p.received, read + 1));
  }
}

const PoseSample* PeerView::latest(std::uint32_t peer) const {
  const Peer* p = find(peer);
  return !p || !p->latest ? nullptr : &*p->latest;
}

void PeerView::set_gone(std::uint32_t peer, bool gone) {
  if (Peer* p = find(peer)) p->gone = gone;
}

bool PeerView::set_link(std::uint32_t peer, const LinkImpairment& impairment) {
  Peer* p = find(peer);
  if (!p) return false;
  p->link.set_impairment(impairment);
  return true;
}

const LinkImpairment* PeerView::link(std::uint32_t peer) const {
  const Peer* p = find(peer);
  return p ? &p->link.impairment() : nullptr;
}

const PeerView::Counters& PeerView::counters(std::uint32_t peer) const {
  static const Counters none;
  const Peer* p = find(peer);
  return p ? p->counters : none;
}

control::RobotMeasurement predict(const control::RobotMeasurement& m, double age_s) {
  control::RobotMeasurement out = m;
  const double dphi = m.yaw_rate_radps * age_s;
  if (std::abs(dphi) < 1e-9) {
    out.x_m += m.speed_mps * age_s * std::cos(m.heading_rad);
    out.y_m += m.speed_mps * age_s * std::sin(m.heading_rad);
  } else {
    const double r = m.speed_mps / m.yaw_rate_radps;
    out.x_m += r * (std::sin(m.heading_rad + dphi) - std::sin(m.heading_rad));
    out.y_m -= r * (std::cos(m.heading_rad + dphi) - std::cos(m.heading_rad));
  }
  out.heading_rad += dphi;
  return out;
}

}  // namespace echelon::formation
