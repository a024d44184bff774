#pragma once
/// The simulator's NatNet server: answers the command channel like Motive (NAT_CONNECT ->
/// NAT_SERVERINFO, NAT_REQUEST_MODELDEF -> NAT_MODELDEF with the vehicle's rigid body) and
/// sends every frame of data to the multicast group or to every connected unicast client
/// (its address, natnet.port), in the configured bitstream version. Datagram ports only; the
/// real sockets are opened by open_natnet_udp() (bound to natnet.host, loopback).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "antiswing/natnet/natnet.hpp"
#include "antiswing/udp/datagram_port.hpp"
#include "simulator_node.hpp"

namespace antiswing::sim {

class NatNetServer final : public NatNetSink {
 public:
  /// `command`: bound to the server's command port; `data`: any local port, sends the frames.
  NatNetServer(const NatNetOutConfig& cfg, udp::DatagramPort& command, udp::DatagramPort& data);
  /// Sends one frame of data to the clients (unicast) or the group (multicast).
  void send(std::span<const std::uint8_t> datagram) override;
  /// Answers every waiting command datagram.
  void poll(std::int64_t t_ns) override;
  natnet::Version version() const override { return version_; }

  std::size_t clients() const { return clients_.size(); }
  std::uint64_t send_errors() const { return send_errors_; }
  std::uint64_t requests() const { return requests_; }
  std::uint64_t bad_requests() const { return bad_requests_; }

 private:
  void reply(const udp::Endpoint& to, const std::vector<std::uint8_t>& bytes);

  NatNetOutConfig cfg_;
  natnet::Version version_;
  udp::DatagramPort& command_;
  udp::DatagramPort& data_;
  natnet::ServerInfo info_;
  natnet::ModelDefinitions models_;
  std::vector<udp::Endpoint> clients_;  // unicast destinations (address, natnet.port)
  std::uint64_t send_errors_ = 0;
  std::uint64_t requests_ = 0;
  std::uint64_t bad_requests_ = 0;
};

/// The server's real sockets: command bound to natnet.host:natnet.command_port, data bound to
/// natnet.host (an ephemeral port; multicast sent from natnet.host, TTL 0). Throws
/// std::runtime_error when a socket cannot be opened.
struct NatNetUdp {
  std::unique_ptr<udp::UdpPort> command;
  std::unique_ptr<udp::UdpPort> data;
  std::unique_ptr<NatNetServer> server;
};
NatNetUdp open_natnet_udp(const NatNetOutConfig& cfg);

}  // namespace antiswing::sim
