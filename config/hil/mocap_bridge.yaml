# antiswing-mocap-bridge in hardware-in-the-loop emulation (deploy/graphs/hil.yaml):
# config/hw/mocap_bridge.yaml with the NatNet server on loopback (antiswing-simulator serves
# NatNet there, config/hil/simulator.yaml) and this host on loopback. Unicast: no multicast
# leaves or enters loopback.
server_address: 127.0.0.1     # NatNet server: antiswing-simulator
command_port: 1510            # the server's command port
local_address: 127.0.0.1      # loopback only
transport: unicast            # the simulator serves unicast clients
multicast_group: 239.255.42.99
data_port: 1511
natnet_version: auto          # the server's answer
rigid_body_name: quad         # the rigid body's name in Motive
rigid_body_id: 1
up_axis: y                    # Motive's default streaming up axis
rate_hz: 500.0                # Hz, socket polling (mocap arrives at 120 Hz)
request_period_s: 1.0
keepalive_period_s: 1.0
connect_timeout_s: 2.0
frame_timeout_s: 2.0
stale_timeout_s: 0.1
max_latency_s: 0.5
max_datagrams_per_step: 256
status_period_s: 1.0
