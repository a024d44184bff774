#include "antiswing/mocap_bridge_node/udp_ports.hpp"

namespace antiswing::mocap_bridge_node {

UdpPorts open_udp_ports(const MocapBridgeConfig& cfg) {
  UdpPorts p;
  udp::UdpOptions c;
  c.bind_address = cfg.local_address;
  c.multicast_interface = cfg.local_address;
  p.command = std::make_unique<udp::UdpPort>(c);
  udp::UdpOptions d = c;
  d.port = static_cast<std::uint16_t>(cfg.data_port);
  if (cfg.transport == "multicast") {
    d.bind_address = cfg.multicast_group;  // only this group's datagrams
    d.multicast_group = cfg.multicast_group;
    d.reuse_address = true;  // several receivers of one group on a host, as with Motive
  }
  p.data = std::make_unique<udp::UdpPort>(d);
  return p;
}

}  // namespace antiswing::mocap_bridge_node
