# antiswing-mocap-bridge (schema: antiswing::mocap_bridge_node::MocapBridgeConfig, docs/mocap_bridge.md).
# Defaults: loopback only, against antiswing-simulator. In the lab: server_address = the Motive
# PC, local_address = this host's address on that network, transport as set in Motive.
server_address: 127.0.0.1   # NatNet server (Motive or antiswing-simulator)
command_port: 1510          # the server's command port
local_address: 127.0.0.1    # this host's interface: sockets bind here, multicast joins here
transport: unicast          # unicast | multicast (as in Motive's streaming settings)
multicast_group: 239.255.42.99
data_port: 1511
natnet_version: auto        # auto (the server's answer) | 3.0 | 3.1 | 4.0 | 4.1
rigid_body_name: quad       # by Motive name; empty: by rigid_body_id
rigid_body_id: 1
up_axis: y                  # Motive's streaming up axis
rate_hz: 500.0              # Hz, socket polling (mocap arrives at 120 Hz)
request_period_s: 1.0
keepalive_period_s: 1.0
connect_timeout_s: 2.0
frame_timeout_s: 2.0
stale_timeout_s: 0.1
max_latency_s: 0.5
max_datagrams_per_step: 256
status_period_s: 1.0
