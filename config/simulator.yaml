# antiswing-simulator (schema: antiswing::sim::SimulatorConfig, docs/simulator.md).
scenario: config/scenarios/hover_push_wind.yaml  # relative to base_dir
base_dir: "."                 # run from the repository root (deploy scripts do)
rate_hz: 250.0                # Hz, node loop; the plant steps at the scenario's sim_rate_hz (1 kHz)
seed: 0                       # 0: the scenario's seed
max_steps_per_tick: 40        # RK4 steps per tick at most (40 ms of simulated time per 4 ms tick)
motor_timeout_s: 0.1          # s, older motor commands count as stale (DEGRADED)
publish_mocap_pose: false     # the mocap bridge publishes mocap/pose from the NatNet stream
natnet:
  enabled: true
  host: 127.0.0.1             # loopback only: the server's sockets bind here
  port: 1511                  # NatNet data port (clients receive frames on it)
  command_port: 1510          # NatNet command port (NAT_CONNECT, NAT_REQUEST_MODELDEF)
  version: "3.1"              # bitstream: 3.0 | 3.1 | 4.0 | 4.1
  transport: unicast          # unicast (to connected clients) | multicast (to multicast_group)
  multicast_group: 239.255.42.99
  up_axis: y                  # emulate Motive's default Y-up streaming
  rigid_body_id: 1
  rigid_body_name: quad
status_period_s: 1.0          # s
swing_fifo:
  path: ""                    # e.g. /tmp/antiswing_swing_pot: pot frames as input_event records (docs/swing_sensor.md)
