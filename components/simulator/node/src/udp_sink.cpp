#include "udp_sink.hpp"

#include <algorithm>

namespace antiswing::sim {

namespace nn = antiswing::natnet;

namespace {
constexpr std::size_t kMaxClients = 16;
}

NatNetServer::NatNetServer(const NatNetOutConfig& cfg, udp::DatagramPort& command, udp::DatagramPort& data)
    : cfg_(cfg), version_(nn::parse_version(cfg.version).value_or(nn::kV31)), command_(command), data_(data) {
  info_.application = "antiswing-simulator";
  info_.app_version = {1, 0, 0, 0};
  info_.natnet_version = {version_.major, version_.minor, 0, 0};
  info_.clock_frequency_hz = 1'000'000'000;  // frame ticks are the runtime clock's ns
  info_.data_port = static_cast<std::uint16_t>(cfg.port);
  info_.multicast = cfg.transport == "multicast";
  const auto g = udp::parse_ipv4(cfg.multicast_group).value_or(0xEFFF2A63u);
  info_.multicast_group = {static_cast<std::uint8_t>(g >> 24), static_cast<std::uint8_t>(g >> 16),
                           static_cast<std::uint8_t>(g >> 8), static_cast<std::uint8_t>(g)};
  nn::RigidBodyDescription rb;
  rb.name = cfg.rigid_body_name;
  rb.id = static_cast<std::int32_t>(cfg.rigid_body_id);
  models_.rigid_bodies = {rb};
}

void NatNetServer::reply(const udp::Endpoint& to, const std::vector<std::uint8_t>& bytes) {
  if (bytes.empty() || !command_.send_to(to, bytes)) ++send_errors_;
}

void NatNetServer::poll(std::int64_t /*t_ns*/) {
  while (auto d = command_.receive()) {
    ++requests_;
    const auto id = nn::message_id(d->bytes);
    const udp::Endpoint client{d->from.address, static_cast<std::uint16_t>(cfg_.port)};
    const auto known = std::find(clients_.begin(), clients_.end(), client);
    const auto add_client = [&] {
      if (known == clients_.end() && clients_.size() < kMaxClients) clients_.push_back(client);
    };
    if (!id) {
      ++bad_requests_;
    } else if (*id == nn::kNatConnect) {
      if (!nn::decode_connect(d->bytes).ok()) {
        ++bad_requests_;
        continue;
      }
      add_client();
      reply(d->from, nn::encode_server_info(info_));
    } else if (*id == nn::kNatRequestModelDef) {
      reply(d->from, nn::encode_model_definitions(models_, version_));
    } else if (*id == nn::kNatKeepAlive) {
      add_client();
    } else if (*id == nn::kNatDisconnect) {
      if (known != clients_.end()) clients_.erase(known);
    } else {
      ++bad_requests_;
      reply(d->from, nn::encode_empty(nn::kNatUnrecognizedRequest));
    }
  }
}

void NatNetServer::send(std::span<const std::uint8_t> datagram) {
  if (info_.multicast) {
    const auto g = udp::parse_ipv4(cfg_.multicast_group).value_or(0xEFFF2A63u);
    if (!data_.send_to({g, static_cast<std::uint16_t>(cfg_.port)}, datagram)) ++send_errors_;
    return;
  }
  for (const auto& c : clients_)
    if (!data_.send_to(c, datagram)) ++send_errors_;
}

NatNetUdp open_natnet_udp(const NatNetOutConfig& cfg) {
  NatNetUdp u;
  udp::UdpOptions c;
  c.bind_address = cfg.host;
  c.multicast_interface = cfg.host;
  c.port = static_cast<std::uint16_t>(cfg.command_port);
  u.command = std::make_unique<udp::UdpPort>(c);
  udp::UdpOptions d = c;
  d.port = 0;
  d.multicast_ttl = 0;  // multicast stays on this host
  u.data = std::make_unique<udp::UdpPort>(d);
  u.server = std::make_unique<NatNetServer>(cfg, *u.command, *u.data);
  return u;
}

}  // namespace antiswing::sim
