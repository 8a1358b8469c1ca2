// The ns-3 radio channel (network.model: ns3): every robot an 802.11 ad hoc node at its
// simulated position, its pose sample a UDP broadcast of the sample's real size
// (channels/ns3/src/ns3_channel.cpp, the only code that sees ns-3).
//
// ns-3 is a module loaded when a run first makes a channel (libechelon_ns3.so): linked into
// every process, its libraries' start-up cost some 20 MB of resident memory in each, robots
// included, although only the simulator (and the in-process runner) ever makes a channel.
// ns-3's simulator is one per process: at most one channel exists at a time.
#pragma once

#include "echelon/formation/channel.hpp"

namespace echelon::channels {

// The factory behind network.model: ns3. Making a channel loads the module (found from
// $ECHELON_NS3_MODULE, the build tree, or beside the executable) and throws
// std::runtime_error naming where it looked when it is not there; std::invalid_argument for a
// radio ns-3 cannot build; std::logic_error when another channel is alive in this process.
formation::ChannelFactory ns3_channel_factory();

}  // namespace echelon::channels
