# antiswing-mocap-bridge on the vehicle (deploy/graphs/vehicle.yaml; docs/mocap_bridge.md):
# NatNet from OptiTrack Motive on the lab network. The two addresses are placeholders of a
# typical lab subnet: set server_address to the Motive PC and local_address to this host's
# address on that network (the bridge binds there), and transport/multicast_group as in
# Motive's streaming settings (Motive's default: multicast on 239.255.42.99).
server_address: 192.168.1.10  # NatNet server: the Motive PC
command_port: 1510            # the server's command port
local_address: 192.168.1.20   # this host's interface on the Motive network
transport: multicast          # Motive's default streaming type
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
