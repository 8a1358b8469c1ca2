#include "echelon/formation/channel.hpp"

#include <atomic>
#include <cmath>
#include <cstring>
#include <map>
#include <random>
#include <stdexcept>
#include <string>

#include "ns3/constant-position-mobility-model.h"
#include "ns3/double.h"
#include "ns3/inet-socket-address.h"
#include "ns3/internet-stack-helper.h"
#include "ns3/ipv4-address-helper.h"
#include "ns3/mobility-helper.h"
#include "ns3/node-container.h"
#include "ns3/packet.h"
#include "ns3/rng-seed-manager.h"
#include "ns3/simulator.h"
#include "ns3/socket.h"
#include "ns3/string.h"
#include "ns3/udp-socket-factory.h"
#include "ns3/wifi-helper.h"
#include "ns3/wifi-mac-helper.h"
#include "ns3/yans-wifi-helper.h"

namespace echelon::channels {

namespace {

// ns-3's simulator, node list and seed are global: one channel at a time.
std::atomic<bool> g_alive{false};

constexpr std::uint16_t kPort = 7400;  // RTPS's first user unicast port; any port would do
// What a packet carries in its first bytes (the rest is padding to the sample's size): the
// sender's index, the tick of its sample and when it left.
constexpr std::size_t kHeaderBytes = 4 + 8 + 8;

std::string ofdm_mode(const formation::RadioSpec& r) {
  const int rate = static_cast<int>(std::lround(r.rate_mbps));
  static const int kRates[] = {6, 9, 12, 18, 24, 36, 48, 54};
  bool known = std::abs(r.rate_mbps - rate) < 1e-9;
  if (known) {
    known = false;
    for (int k : kRates) known = known || k == rate;
  }
  if (!known)
    throw std::invalid_argument("network.radio.rate_mbps: " + std::to_string(r.rate_mbps) +
                                " is not an OFDM rate (6, 9, 12, 18, 24, 36, 48 or 54)");
  if (r.standard == "80211a") return "OfdmRate" + std::to_string(rate) + "Mbps";
  if (r.standard == "80211g") return "ErpOfdmRate" + std::to_string(rate) + "Mbps";
  throw std::invalid_argument("network.radio.standard: '" + r.standard +
                              "' is not one of 80211a, 80211g");
}

class Ns3Channel final : public formation::Channel {
 public:
  Ns3Channel(const formation::RadioSpec& radio, const std::vector<std::uint32_t>& ids,
             std::uint64_t seed, double period_s)
      : radio_(radio),
        ids_(ids),
        period_ns_(static_cast<std::int64_t>(std::llround(period_s * 1e9))),
        spread_ns_(static_cast<std::int64_t>(std::llround(
            (radio.send_spread_ms < 0.0 ? period_s * 1e3 : radio.send_spread_ms) * 1e6))),
        rng_(seed ^ 0x6e732d33ULL) {
    const std::string mode = ofdm_mode(radio);  // before taking the simulator: it may throw
    if (radio.payload_bytes < kHeaderBytes)
      throw std::invalid_argument("network.radio: a payload of " +
                                  std::to_string(radio.payload_bytes) +
                                  " bytes is too small to carry a sample");
    if (g_alive.exchange(true))
      throw std::logic_error("ns-3 channel: another one is alive in this process (ns-3 is global)");
    slot_.held = true;
    // Seeds are 32-bit and nonzero; the run number spreads the rest of the 64-bit seed.
    ns3::RngSeedManager::SetSeed(static_cast<std::uint32_t>(seed % 0xfffffffeULL) + 1);
    ns3::RngSeedManager::SetRun(1 + (seed >> 32));

    nodes_.Create(static_cast<std::uint32_t>(ids.size()));
    ns3::WifiHelper wifi;
    wifi.SetStandard(radio.standard == "80211a" ? ns3::WIFI_STANDARD_80211a
                                                : ns3::WIFI_STANDARD_80211g);
    // Poses go to every peer at once (group-addressed frames: sent once, at this rate, neither
    // acknowledged nor retried), as a multicast DDS writer's do.
    wifi.SetRemoteStationManager("ns3::ConstantRateWifiManager", "DataMode", ns3::StringValue(mode),
                                 "ControlMode", ns3::StringValue(mode), "NonUnicastMode",
                                 ns3::StringValue(mode));
    ns3::YansWifiChannelHelper channel;
    channel.SetPropagationDelay("ns3::ConstantSpeedPropagationDelayModel");
    if (radio.propagation == "friis")
      channel.AddPropagationLoss("ns3::FriisPropagationLossModel", "Frequency",
                                 ns3::DoubleValue(radio.standard == "80211a" ? 5.18e9 : 2.412e9));
    else
      channel.AddPropagationLoss("ns3::LogDistancePropagationLossModel", "Exponent",
                                 ns3::DoubleValue(radio.exponent), "ReferenceLoss",
                                 ns3::DoubleValue(radio.reference_loss_db));
    if (radio.nakagami_m > 0.0)
      channel.AddPropagationLoss(
          "ns3::NakagamiPropagationLossModel", "m0", ns3::DoubleValue(radio.nakagami_m), "m1",
          ns3::DoubleValue(radio.nakagami_m), "m2", ns3::DoubleValue(radio.nakagami_m));
    ns3::YansWifiPhyHelper phy;
    ns3::Ptr<ns3::YansWifiChannel> air = channel.Create();
    phy.SetChannel(air);
    phy.Set("TxPowerStart", ns3::DoubleValue(radio.tx_power_dbm));
    phy.Set("TxPowerEnd", ns3::DoubleValue(radio.tx_power_dbm));
    ns3::WifiMacHelper mac;
    mac.SetType("ns3::AdhocWifiMac");
    devices_ = wifi.Install(phy, mac, nodes_);

    ns3::MobilityHelper mobility;
    mobility.SetMobilityModel("ns3::ConstantPositionMobilityModel");
    mobility.Install(nodes_);
    ns3::InternetStackHelper internet;
    internet.Install(nodes_);
    // Every random stream numbered from the seed's run, not from how many ns-3 objects this
    // process made before: two runs in one process repeat each other.
    std::int64_t stream = wifi.AssignStreams(devices_, 0);
    stream += channel.AssignStreams(air, stream + 1) + 1;
    internet.AssignStreams(nodes_, stream + 1);
    ns3::Ipv4AddressHelper ip;
    ip.SetBase("10.0.0.0", "255.0.0.0");
    ip.Assign(devices_);

    for (std::uint32_t i = 0; i < nodes_.GetN(); ++i) {
      ns3::Ptr<ns3::Socket> s =
          ns3::Socket::CreateSocket(nodes_.Get(i), ns3::UdpSocketFactory::GetTypeId());
      s->SetAllowBroadcast(true);
      s->Bind(ns3::InetSocketAddress(ns3::Ipv4Address::GetAny(), kPort));
      s->Connect(ns3::InetSocketAddress(ns3::Ipv4Address("10.255.255.255"), kPort));
      s->SetRecvCallback(ns3::MakeCallback(&Ns3Channel::receive, this));
      index_of_node_[nodes_.Get(i)->GetId()] = i;
      sockets_.push_back(s);
    }
    for (std::size_t i = 0; i < ids.size(); ++i)
      for (std::size_t j = 0; j < ids.size(); ++j)
        if (i != j) links_[{i, j}] = formation::ChannelLink{ids[i], ids[j]};
  }

  ~Ns3Channel() override { ns3::Simulator::Destroy(); }

  std::vector<formation::Arrival> step(std::uint64_t k, const std::vector<double>& x,
                                       const std::vector<double>& y,
                                       const std::vector<bool>& sent) override {
    const std::size_t n = ids_.size();
    if (x.size() != n || y.size() != n || sent.size() != n)
      throw std::invalid_argument("ns-3 channel: one position and one flag per robot");
    // A robot whose state is not a number (a diverged simulation) stays where it was last.
    for (std::size_t i = 0; i < n; ++i)
      if (std::isfinite(x[i]) && std::isfinite(y[i]))
        nodes_.Get(static_cast<std::uint32_t>(i))
            ->GetObject<ns3::MobilityModel>()
            ->SetPosition(ns3::Vector(x[i], y[i], 0.0));
    std::uniform_int_distribution<std::int64_t> spread(0,
                                                       std::max<std::int64_t>(spread_ns_ - 1, 0));
    for (std::size_t i = 0; i < n; ++i) {
      const std::int64_t after =
          spread(rng_);  // drawn for every robot: the draws do not depend on who sends
      if (!sent[i]) continue;
      ns3::Simulator::Schedule(ns3::NanoSeconds(after), &Ns3Channel::send, this, i, k);
      for (std::size_t j = 0; j < n; ++j)
        if (j != i) ++links_[{i, j}].sent;
    }
    arrivals_.clear();
    ns3::Simulator::Stop(ns3::NanoSeconds(period_ns_));
    ns3::Simulator::Run();
    return arrivals_;
  }

  std::vector<formation::ChannelLink> links() const override {
    std::vector<formation::ChannelLink> out;
    for (const auto& [key, l] : links_) out.push_back(l);
    return out;
  }

 private:
  void send(std::size_t i, std::uint64_t k) {
    std::vector<std::uint8_t> bytes(radio_.payload_bytes, 0);
    const auto from = static_cast<std::uint32_t>(i);
    const std::int64_t now = ns3::Simulator::Now().GetNanoSeconds();
    std::memcpy(bytes.data(), &from, 4);
    std::memcpy(bytes.data() + 4, &k, 8);
    std::memcpy(bytes.data() + 12, &now, 8);
    sockets_[i]->Send(
        ns3::Create<ns3::Packet>(bytes.data(), static_cast<std::uint32_t>(bytes.size())));
  }

  // Whatever arrives while the channel runs from tick k to k + 1 is read at tick k + 1 (the
  // first tick at or after its arrival; never before the tick after it was sent).
  void receive(ns3::Ptr<ns3::Socket> socket) {
    const std::size_t to = index_of_node_.at(socket->GetNode()->GetId());
    ns3::Address address;
    while (ns3::Ptr<ns3::Packet> p = socket->RecvFrom(address)) {
      std::uint8_t head[kHeaderBytes];
      if (p->GetSize() < kHeaderBytes) continue;
      p->CopyData(head, kHeaderBytes);
      std::uint32_t from = 0;
      std::uint64_t tick = 0;
      std::int64_t sent_ns = 0;
      std::memcpy(&from, head, 4);
      std::memcpy(&tick, head + 4, 8);
      std::memcpy(&sent_ns, head + 12, 8);
      if (from == to || from >= ids_.size()) continue;  // its own broadcast
      const double delay_ms = (ns3::Simulator::Now().GetNanoSeconds() - sent_ns) * 1e-6;
      formation::ChannelLink& l = links_[{from, to}];
      ++l.delivered;
      l.delay_sum_ms += delay_ms;
      l.delay_max_ms = std::max(l.delay_max_ms, delay_ms);
      arrivals_.push_back(
          {ids_[from], ids_[to], tick, static_cast<std::uint32_t>(std::llround(delay_ms * 1e3))});
    }
  }

  formation::RadioSpec radio_;
  std::vector<std::uint32_t> ids_;
  std::int64_t period_ns_, spread_ns_;
  std::mt19937_64 rng_;
  ns3::NodeContainer nodes_;
  ns3::NetDeviceContainer devices_;
  std::vector<ns3::Ptr<ns3::Socket>> sockets_;
  std::map<std::uint32_t, std::size_t> index_of_node_;
  std::map<std::pair<std::size_t, std::size_t>, formation::ChannelLink> links_;
  std::vector<formation::Arrival> arrivals_;
  // Frees the one-channel slot when the channel goes, or when its constructor throws after
  // taking it (a member: destroyed in either case, after the destructor's body).
  struct Slot {
    bool held = false;
    ~Slot() {
      if (held) g_alive = false;
    }
  } slot_;
};

}  // namespace

}  // namespace echelon::channels

// The module's entry points (ns3_loader.cpp finds them by name): what it was built from, which
// the loader compares with its own before anything else, and the factory.
extern "C" std::uint64_t echelon_ns3_abi() { return echelon::formation::kChannelAbi; }

extern "C" echelon::formation::Channel* echelon_make_ns3_channel(
    const echelon::formation::RadioSpec* radio, const std::vector<std::uint32_t>* ids,
    std::uint64_t seed, double period_s) {
  return new echelon::channels::Ns3Channel(*radio, *ids, seed, period_s);
}
