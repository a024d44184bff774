#include "antiswing/mocap_bridge_node/mocap_bridge_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

#include "antiswing/bus/text.hpp"
#include "antiswing/bus/topics.hpp"
#include "antiswing/config/yaml_loader.hpp"

namespace antiswing::mocap_bridge_node {

namespace nn = antiswing::natnet;

void visit_config(config::Visitor& v, MocapBridgeConfig& c) {
  using config::field;
  field(v, "server_address", c.server_address, "IPv4 address of the NatNet server (Motive or antiswing-simulator)");
  field(v, "command_port", c.command_port,
        {.unit = "", .min = 1, .max = 65535, .description = "the server's command port (NatNet default 1510)"});
  field(v, "local_address", c.local_address,
        "IPv4 address of this host's interface toward the server: sockets bind here, multicast is joined here");
  v.choice("transport", c.transport, {"unicast", "multicast"},
           "data channel: unicast or multicast, as set in the server's streaming settings");
  field(v, "multicast_group", c.multicast_group, "multicast group of the data channel (Motive default 239.255.42.99)");
  field(v, "data_port", c.data_port,
        {.unit = "", .min = 1, .max = 65535, .description = "port the frames arrive on (NatNet default 1511)"});
  v.choice("natnet_version", c.natnet_version, {"auto", "3.0", "3.1", "4.0", "4.1"},
           "bitstream version of the frames: auto = the server's NAT_SERVERINFO answer");
  field(v, "rigid_body_name", c.rigid_body_name,
        "rigid body to publish, by its Motive name (model definitions); empty: by rigid_body_id");
  field(v, "rigid_body_id", c.rigid_body_id,
        {.unit = "", .min = 0, .max = 2147483647, .description = "rigid body id, used when rigid_body_name is empty"});
  v.choice("up_axis", c.up_axis, {"y", "z"}, "Motive's streaming up axis (Motive default: y)");
  field(v, "rate_hz", c.rate_hz,
        {.unit = "Hz", .min = 10.0, .max = 5000.0, .description = "loop rate (socket polling)"});
  field(v, "request_period_s", c.request_period_s,
        {.unit = "s", .min = 0.01, .max = 60.0, .description = "retry period of NAT_CONNECT and NAT_REQUEST_MODELDEF"});
  field(v, "keepalive_period_s", c.keepalive_period_s,
        {.unit = "s", .min = 0.01, .max = 60.0, .description = "NAT_KEEPALIVE period in unicast"});
  field(v, "connect_timeout_s", c.connect_timeout_s,
        {.unit = "s", .min = 0.01, .max = 600.0, .description = "no answer to NAT_CONNECT for this long: NO_SERVER"});
  field(v, "frame_timeout_s", c.frame_timeout_s,
        {.unit = "s", .min = 0.01, .max = 600.0, .description = "server answered, no frame for this long: NO_FRAMES"});
  field(v, "stale_timeout_s", c.stale_timeout_s,
        {.unit = "s", .min = 0.001, .max = 60.0, .description = "no frame for this long after frames: STALE"});
  field(v, "max_latency_s", c.max_latency_s,
        {.unit = "s",
         .min = 0.0,
         .max = 10.0,
         .description = "exposure-to-transmit latencies above this are not trusted"});
  field(v, "max_datagrams_per_step", c.max_datagrams_per_step,
        {.unit = "", .min = 1, .max = 100000, .description = "data datagrams handled per loop step at most"});
  field(v, "status_period_s", c.status_period_s,
        {.unit = "s", .min = 0.01, .max = 60.0, .description = "mocap/status and component/status period"});
}

void check_addresses(const MocapBridgeConfig& c, const std::string& origin) {
  const auto bad = [&](const char* key, const std::string& value, const char* what) {
    throw config::ConfigError(origin + ": key '" + key + "': value '" + value + "': expected " + what);
  };
  const auto server = udp::parse_ipv4(c.server_address);
  if (!server || *server == 0 || udp::Endpoint{*server, 0}.is_multicast())
    bad("server_address", c.server_address, "a unicast IPv4 address such as 127.0.0.1");
  const auto local = udp::parse_ipv4(c.local_address);
  if (!local || *local == 0 || udp::Endpoint{*local, 0}.is_multicast())
    bad("local_address", c.local_address, "this host's interface IPv4 address (not 0.0.0.0), such as 127.0.0.1");
  const auto group = udp::parse_ipv4(c.multicast_group);
  if (!group || !udp::Endpoint{*group, 0}.is_multicast())
    bad("multicast_group", c.multicast_group, "an IPv4 multicast address 224.0.0.0-239.255.255.255");
}

MocapBridgeConfig load_mocap_bridge_config(const std::string& config_file) {
  struct {
    MocapBridgeConfig cfg;
  } s;
  if (config_file.empty()) {
    config::validate(s.cfg, "<defaults>");
  } else {
    s.cfg = config::load_file<MocapBridgeConfig>(config_file);
  }
  check_addresses(s.cfg, config_file.empty() ? std::string("<defaults>") : config_file);
  return s.cfg;
}

mocap::CoreConfig core_config(const MocapBridgeConfig& c) {
  mocap::CoreConfig k;
  k.body_name = c.rigid_body_name;
  k.body_id = static_cast<std::int32_t>(c.rigid_body_id);
  k.up = c.up_axis == "z" ? nn::UpAxis::kZ : nn::UpAxis::kY;
  k.multicast = c.transport == "multicast";
  k.multicast_group = c.multicast_group;
  k.data_port = static_cast<std::uint16_t>(c.data_port);
  k.interface_address = c.local_address;
  if (c.natnet_version != "auto") k.version = nn::parse_version(c.natnet_version);
  k.connect_timeout_s = c.connect_timeout_s;
  k.frame_timeout_s = c.frame_timeout_s;
  k.stale_timeout_s = c.stale_timeout_s;
  k.max_latency_s = c.max_latency_s;
  return k;
}

MocapBridgeNode::MocapBridgeNode(bus::Bus& bus, const MocapBridgeConfig& cfg, udp::DatagramPort& command,
                                 udp::DatagramPort& data)
    : cfg_(cfg),
      core_(core_config(cfg)),
      command_(command),
      data_(data),
      server_{udp::parse_ipv4(cfg.server_address).value_or(0x7F000001u), static_cast<std::uint16_t>(cfg.command_port)},
      pose_pub_(bus.publisher(bus::topics::kMocapPose)),
      status_pub_(bus.publisher(bus::topics::kMocapStatus)),
      heartbeat_(bus, "mocap_bridge", cfg.rate_hz, cfg.status_period_s) {}

void MocapBridgeNode::send(const std::vector<std::uint8_t>& bytes) {
  if (!command_.send_to(server_, bytes)) ++send_errors_;
}

std::uint64_t MocapBridgeNode::rejected_inputs() const {
  const auto& c = core_.counters();
  return c.decode_errors + c.out_of_order + c.rejected + c.command_errors;
}

void MocapBridgeNode::step(std::int64_t t, const runtime::LoopStats& stats) {
  core_.start(t);
  const auto due = [t](const std::optional<std::int64_t>& last, double period_s) {
    return !last || static_cast<double>(t - *last) * 1e-9 >= period_s;
  };
  if (!core_.server_answered() && due(last_connect_ns_, cfg_.request_period_s)) {
    nn::ConnectRequest req;
    if (cfg_.natnet_version != "auto") {
      const auto v = nn::parse_version(cfg_.natnet_version);
      req.natnet_version = {v->major, v->minor, 0, 0};
    }
    send(nn::encode_connect(req));
    last_connect_ns_ = t;
  }
  if (core_.server_answered() && core_.want_model_definitions() && due(last_modeldef_ns_, cfg_.request_period_s)) {
    send(nn::encode_empty(nn::kNatRequestModelDef));
    last_modeldef_ns_ = t;
  }
  if (cfg_.transport == "unicast" && core_.server_answered() && due(last_keepalive_ns_, cfg_.keepalive_period_s)) {
    send(nn::encode_empty(nn::kNatKeepAlive));
    last_keepalive_ns_ = t;
  }

  while (auto d = command_.receive()) core_.on_command(d->bytes, t);
  if (core_.server_answered() && !logged_server_) {
    logged_server_ = true;
    const auto& s = *core_.server();
    spdlog::info("server {} {}.{}.{}.{} at {}: NatNet {}, {} (data port {}), clock {} Hz", s.application,
                 s.app_version[0], s.app_version[1], s.app_version[2], s.app_version[3], server_.str(),
                 s.version().str(), s.multicast ? "multicast" : "unicast", s.data_port, s.clock_frequency_hz);
    if (!nn::decodable(s.version()))
      spdlog::warn("the server's NatNet {} is not decoded (3.0, 3.1, 4.0, 4.1): set natnet_version", s.version().str());
  }
  for (std::int64_t i = 0; i < cfg_.max_datagrams_per_step; ++i) {
    auto d = data_.receive();
    if (!d) break;
    // The frame's time is its arrival (the kernel's stamp on a UDP socket), not this tick's:
    // a frame that waited in the socket buffer for the poll is as old as it is. Never after
    // the tick (a stamp from the future would only be a clock-conversion error).
    const std::int64_t arrived = std::min(d->received_ns.value_or(t), t);
    const auto pose = core_.on_data(d->bytes, d->truncated, arrived);
    if (!pose) continue;
    msg::MocapPose out;
    out.timestamp_sample(static_cast<std::uint64_t>(pose->t_sample_ns));
    out.timestamp(static_cast<std::uint64_t>(t));
    out.frame_number(static_cast<std::uint32_t>(pose->frame_number));
    out.rigid_body_id(static_cast<std::uint32_t>(pose->body_id));
    for (int k = 0; k < 3; ++k) out.p_WB()[static_cast<std::size_t>(k)] = pose->p_WB[k];
    out.q_WB() = {pose->q_WB.w(), pose->q_WB.x(), pose->q_WB.y(), pose->q_WB.z()};
    out.mean_marker_error(pose->mean_error);
    out.tracking_valid(pose->tracking_valid);
    pose_pub_.publish(out);
  }
  if (core_.update(t)) {
    if (core_.state() == mocap::State::kStreaming) {
      spdlog::info("{}: {}", mocap::state_name(core_.state()), core_.diagnosis());
    } else {
      spdlog::warn("{}: {}", mocap::state_name(core_.state()), core_.diagnosis());
    }
    publish_status(t);
  } else if (due(last_status_ns_, cfg_.status_period_s)) {
    publish_status(t);
  }
  heartbeat_.update(t, stats,
                    core_.state() == mocap::State::kStreaming ? runtime::Health::kOk : runtime::Health::kDegraded,
                    rejected_inputs());
}

void MocapBridgeNode::publish_status(std::int64_t t) {
  const auto& c = core_.counters();
  msg::MocapStatus s;
  s.timestamp_sample(static_cast<std::uint64_t>(t));
  s.timestamp(static_cast<std::uint64_t>(t));
  s.state(static_cast<std::uint8_t>(core_.state()));
  if (const auto v = core_.version()) {
    s.natnet_major(v->major);
    s.natnet_minor(v->minor);
  }
  s.multicast(cfg_.transport == "multicast");
  s.rigid_body_id(core_.body_id().value_or(-1));
  s.frames_received(c.datagrams);
  s.poses_published(c.poses);
  s.decode_errors(c.decode_errors);
  s.out_of_order(c.out_of_order);
  s.frames_missed(c.frames_missed);
  s.body_missing(c.body_missing);
  s.untracked(c.untracked);
  s.rejected(c.rejected);
  s.stale_episodes(c.stale_episodes);
  s.latency_s(core_.last_latency_s());
  s.frame_age_s(core_.frame_age_s(t));
  bus::set_text(s.diagnosis(), core_.diagnosis());
  status_pub_.publish(s);
  last_status_ns_ = t;
}

void MocapBridgeNode::stop(std::int64_t t, const runtime::LoopStats& stats) {
  if (cfg_.transport == "unicast" && core_.server_answered()) send(nn::encode_empty(nn::kNatDisconnect));
  publish_status(t);
  heartbeat_.publish_stopping(t, stats, rejected_inputs());
}

}  // namespace antiswing::mocap_bridge_node
