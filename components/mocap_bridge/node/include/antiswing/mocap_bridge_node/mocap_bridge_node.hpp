#pragma once
/// The antiswing-mocap-bridge node (docs/mocap_bridge.md): a NatNet client around
/// antiswing::mocap::BridgeCore. It holds two datagram ports (never a socket): `command`
/// (to and from the server's command port) and `data` (frames, unicast or multicast).
///
/// Per step(t_ns):
///  1. Until the server answers, NAT_CONNECT to server_address:command_port every
///     request_period_s; then NAT_REQUEST_MODELDEF every request_period_s while the body is
///     chosen by name and unresolved, or after a frame says the tracked models changed;
///     NAT_KEEPALIVE every keepalive_period_s in unicast.
///  2. Every waiting command datagram (NAT_SERVERINFO, NAT_MODELDEF) and data datagram
///     (at most max_datagrams_per_step) goes to the core; each pose is published on
///     mocap/pose (timestamp_sample = camera exposure, timestamp = t_ns).
///  3. The core's state: on a change it is logged (warning unless STREAMING) and mocap/status
///     is published at once; otherwise mocap/status every status_period_s. The heartbeat is
///     OK while STREAMING, DEGRADED otherwise; rejected_inputs = decode errors + out-of-order
///     + rejected poses.
#include <cstdint>
#include <optional>
#include <string>

#include "antiswing/bus/bus.hpp"
#include "antiswing/config/schema.hpp"
#include "antiswing/mocap_bridge/bridge_core.hpp"
#include "antiswing/runtime/heartbeat.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/udp/datagram_port.hpp"

namespace antiswing::mocap_bridge_node {

/// config/mocap_bridge.yaml
struct MocapBridgeConfig {
  std::string server_address = "127.0.0.1";       ///< the NatNet server (Motive, or the simulator)
  std::int64_t command_port = 1510;               ///< server's command port
  std::string local_address = "127.0.0.1";        ///< this host's interface: sockets bind here, multicast joins here
  std::string transport = "unicast";              ///< "unicast" or "multicast" (must match the server's setting)
  std::string multicast_group = "239.255.42.99";  ///< Motive's default group
  std::int64_t data_port = 1511;                  ///< where frames arrive
  std::string natnet_version = "auto";            ///< "auto" (the server's answer) or 3.0, 3.1, 4.0, 4.1
  std::string rigid_body_name = "quad";           ///< body by name (model definitions); empty: by rigid_body_id
  std::int64_t rigid_body_id = 1;                 ///< body id when rigid_body_name is empty
  std::string up_axis = "y";                      ///< Motive's streaming up axis: "y" (default) or "z"
  double rate_hz = 500.0;                         ///< loop rate (socket polling), Hz
  double request_period_s = 1.0;                  ///< retry period of NAT_CONNECT / NAT_REQUEST_MODELDEF, s
  double keepalive_period_s = 1.0;                ///< unicast NAT_KEEPALIVE period, s
  double connect_timeout_s = 2.0;                 ///< no server answer for this long: NO_SERVER, s
  double frame_timeout_s = 2.0;                   ///< server answered, no frame for this long: NO_FRAMES, s
  double stale_timeout_s = 0.1;                   ///< no frame for this long after frames: STALE, s
  double max_latency_s = 0.5;                     ///< larger exposure-to-transmit latencies are not trusted, s
  std::int64_t max_datagrams_per_step = 256;      ///< data datagrams handled per step at most
  double status_period_s = 1.0;                   ///< mocap/status and component/status period, s
};
void visit_config(config::Visitor& v, MocapBridgeConfig& c);

/// Checks what the schema cannot: IPv4 addresses, a multicast group, no 0.0.0.0. Throws
/// config::ConfigError (one line: file, key, value, expectation).
void check_addresses(const MocapBridgeConfig& c, const std::string& origin);

/// Loads `config_file` (empty: the defaults) with check_addresses: what both runners (the
/// process main and the lockstep runner) construct a MocapBridgeNode from. Throws config::ConfigError.
MocapBridgeConfig load_mocap_bridge_config(const std::string& config_file);

/// The core's configuration from the node's.
mocap::CoreConfig core_config(const MocapBridgeConfig& c);

class MocapBridgeNode {
 public:
  MocapBridgeNode(bus::Bus& bus, const MocapBridgeConfig& cfg, udp::DatagramPort& command, udp::DatagramPort& data);
  void step(std::int64_t t_ns, const runtime::LoopStats& stats = {});
  void stop(std::int64_t t_ns, const runtime::LoopStats& stats = {});
  const mocap::BridgeCore& core() const { return core_; }
  std::uint64_t send_errors() const { return send_errors_; }

 private:
  void send(const std::vector<std::uint8_t>& bytes);
  void publish_status(std::int64_t t_ns);
  std::uint64_t rejected_inputs() const;

  MocapBridgeConfig cfg_;
  mocap::BridgeCore core_;
  udp::DatagramPort& command_;
  udp::DatagramPort& data_;
  udp::Endpoint server_;
  bus::Publisher<msg::MocapPose> pose_pub_;
  bus::Publisher<msg::MocapStatus> status_pub_;
  runtime::Heartbeat heartbeat_;
  std::optional<std::int64_t> last_connect_ns_;
  std::optional<std::int64_t> last_modeldef_ns_;
  std::optional<std::int64_t> last_keepalive_ns_;
  std::optional<std::int64_t> last_status_ns_;
  bool logged_server_ = false;
  std::uint64_t send_errors_ = 0;
};

}  // namespace antiswing::mocap_bridge_node
