#pragma once
/// The bridge's real sockets (what antiswing-mocap-bridge opens; the loopback test checks them).
#include <memory>

#include "antiswing/mocap_bridge_node/mocap_bridge_node.hpp"
#include "antiswing/udp/datagram_port.hpp"

namespace antiswing::mocap_bridge_node {

struct UdpPorts {
  std::unique_ptr<udp::UdpPort> command;  ///< bound to local_address, an ephemeral port
  std::unique_ptr<udp::UdpPort>
      data;  ///< unicast: local_address:data_port; multicast: group:data_port joined on local_address
};
/// Throws std::runtime_error (the address, port and errno text) when a socket cannot be opened.
UdpPorts open_udp_ports(const MocapBridgeConfig& cfg);

}  // namespace antiswing::mocap_bridge_node
