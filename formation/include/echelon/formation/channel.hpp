// A radio channel behind the formation network (network.model: ns3): a network simulator that
// carries every robot's pose sample as a packet from where the robot is, so that whether and
// when a sample arrives follows from distance, propagation and contention instead of a fixed
// per-link impairment. The interface is pure; the simulators live in their own adapters
// (channels/ns3 for ns-3), as Fast DDS lives in services/.
//
// The tick object (fleet.hpp) owns the channel and advances it by one control period per tick,
// in sim time: the in-process runner and the DDS simulator give it the same positions and the
// same senders, so both runs get the same arrivals.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace echelon::formation {

// The radio of every robot and the channel between them (docs/scenarios.md, network.radio).
struct RadioSpec {
  std::string standard = "80211a";  // 80211a (5 GHz OFDM) or 80211g (2.4 GHz ERP-OFDM)
  double rate_mbps = 6.0;           // the rate of every frame (group-addressed: no ACK, no retry)
  double tx_power_dbm = 16.0;
  std::string propagation = "log-distance";  // or "friis"
  double exponent = 3.0;                     // log-distance path-loss exponent
  double reference_loss_db = 46.6777;        // log-distance: loss at 1 m (Friis at 5.15 GHz)
  // Multipath fading on top (Nakagami-m, drawn per frame and receiver; 1 is Rayleigh), 0 for
  // none: the path loss alone is a sharp edge of reception.
  double nakagami_m = 0.0;
  // Each robot's sample leaves up to this long after its tick, uniform and seeded: robots'
  // loops are not in phase (robots that all sent at one instant would collide every tick, and
  // crowd a fraction of the period). Negative: the whole control period (the default).
  double send_spread_ms = -1.0;
  // A robot's pose goes on the air every this many ticks (network.radio.pose_rate_hz; 1: every
  // tick, the control rate): robot r's at the ticks k with (k + r) % pose_every_ticks == 0, so
  // that the fleet's samples spread over the ticks. The agents decide every tick.
  std::uint32_t pose_every_ticks = 1;
  // The sample's size on the air above UDP (the serialized RobotPose in its RTPS message):
  // resolved when the scenario loads, from the DDS type.
  std::uint32_t payload_bytes = 0;

  // Its keys under `network.radio:` (services/common/src/yaml_fields.hpp); pose_rate_hz, which
  // gives pose_every_ticks, is read with the control period.
  template <class Fields>
  void fields(Fields& f) {
    f.one_of("standard", standard, {"80211a", "80211g"});
    f.positive("rate_mbps", rate_mbps);
    f.between("tx_power_dbm", tx_power_dbm, -30.0, 30.0, "dBm");
    f.one_of("propagation", propagation, {"log-distance", "friis"});
    f.positive("exponent", exponent);
    f.non_negative("reference_loss_db", reference_loss_db);
    f.non_negative("nakagami_m", nakagami_m);
    f.non_negative("send_spread_ms", send_spread_ms);
  }
};

// Robot `from`'s sample of tick `tick` is read by robot `to` from the tick this arrival is
// reported for; it took `delay_us` from leaving `from` to arriving.
struct Arrival {
  std::uint32_t from = 0, to = 0;
  std::uint64_t tick = 0;
  std::uint32_t delay_us = 0;
};

// What the channel did on one directed link over the run.
struct ChannelLink {
  std::uint32_t from = 0, to = 0;
  std::uint64_t sent = 0, delivered = 0;
  double delay_sum_ms = 0.0, delay_max_ms = 0.0;
};

// What crosses the boundary to a channel built apart (a loaded module): changed whenever
// RadioSpec, Arrival, ChannelLink or Channel change, so that a stale module is refused.
inline constexpr std::uint64_t kChannelAbi = (std::uint64_t{3} << 48) | (sizeof(RadioSpec) << 32) |
                                             (sizeof(Arrival) << 16) | sizeof(ChannelLink);

// Whether robot `robot`'s pose of tick k goes on the air (RadioSpec::pose_every_ticks).
inline bool on_air(std::uint32_t pose_every_ticks, std::uint32_t robot, std::uint64_t k) {
  return pose_every_ticks <= 1 || (k + robot) % pose_every_ticks == 0;
}

class Channel {
 public:
  virtual ~Channel() = default;
  // Tick k's samples leave the robots with sent[i] (robot order) from (x[i], y[i]); the channel
  // runs to tick k + 1 and returns what arrived meanwhile, each usable at tick k + 1.
  virtual std::vector<Arrival> step(std::uint64_t k, const std::vector<double>& x,
                                    const std::vector<double>& y,
                                    const std::vector<bool>& sent) = 0;
  virtual std::vector<ChannelLink> links() const = 0;
};

// Makes the channel of a run: the radio, the robots' ids (robot order), the run's network seed
// and its control period.
using ChannelFactory = std::function<std::unique_ptr<Channel>(const RadioSpec& radio,
                                                              const std::vector<std::uint32_t>& ids,
                                                              std::uint64_t seed, double period_s)>;

}  // namespace echelon::formation
