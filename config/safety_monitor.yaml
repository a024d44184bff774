# antiswing-safety-monitor (docs/safety.md). Units: SI except keys named *_deg / *_deg_s.
# Every rule: enabled, severity (warning | failsafe | kill), trigger_time_s (the violation must
# persist this long), clear_time_s (below the clear threshold this long to release),
# armed_only (evaluated only while actuators/status says ARMED or FAILSAFE).
rate_hz: 100                 # Hz, rule evaluation
publish_period_s: 0.02       # s, safety/status at least this often (and on every transition)
status_period_s: 1.0         # s, component/status heartbeat
min_dwell_s: 1.0             # s, a state is kept this long before a less severe one
startup_grace_s: 8.0         # s, never-seen topics / heartbeats are missing only after this: it covers the launcher's start sequence under load (the last component can start 3 s after the monitor, and cross-vendor discovery can take 2-3 s more)
latch_kill: true             # KILL kept until the monitor restarts

geofence:                    # p_WB (vehicle/state, mocap/pose) outside the box in W
  severity: failsafe
  trigger_time_s: 0.0
  clear_time_s: 0.5
  min_W: [-3.0, -3.0, -0.5]  # m
  max_W: [3.0, 3.0, 3.0]     # m
  clear_margin_m: 0.2        # m, inside by this to clear
tilt:                        # acos(cos(phi) cos(theta))
  severity: kill
  trigger_time_s: 0.1
  clear_time_s: 0.5
  limit_deg: 60.0
  clear_deg: 45.0
position_error:              # |p_WB - setpoint|, once a set-point arrived
  severity: warning
  trigger_time_s: 0.5
  clear_time_s: 1.0
  armed_only: true
  limit_m: 1.0
  clear_m: 0.7
swing_angle:                 # human safety: sqrt(alpha_x^2 + alpha_y^2); 70 deg is above the ~62 deg of the envelope's largest push, below cable slack (90)
  severity: failsafe
  trigger_time_s: 0.05
  clear_time_s: 1.0
  limit_deg: 70.0
  clear_deg: 50.0
swing_rate:                  # sqrt(alpha_x_rate^2 + alpha_y_rate^2): a warning (pushes on short cables and unclasps exceed any useful limit)
  severity: warning
  trigger_time_s: 0.05
  clear_time_s: 1.0
  limit_deg_s: 400.0
  clear_deg_s: 300.0
stale_data:                  # per topic timeout, s; 0 = not watched
  severity: failsafe
  trigger_time_s: 0.0
  clear_time_s: 0.5
  mocap_pose_s: 0.3           # the stream itself (untracked frames refresh it too): an occlusion is the estimator's (pose_timeout_s)
  imu_s: 0.0
  swing_s: 0.1
  vehicle_state_s: 0.1
  control_wrench_s: 0.1
  motors_s: 0.0
  allocation_s: 0.0
  check_sample_age: true
  use_deadline_missed: true
liveness:                    # component/status heartbeats and DDS liveliness
  severity: failsafe
  trigger_time_s: 0.0
  clear_time_s: 1.0
  use_dds_liveliness: true
  components:
    - {name: controller, timeout_s: 3.0}
    - {name: mixer, timeout_s: 3.0}
    - {name: estimator, timeout_s: 3.0}
    - {name: mocap_bridge, timeout_s: 3.0}
    - {name: swing_sensor, timeout_s: 3.0}
estimator:                   # vehicle/state validity flags
  severity: failsafe
  trigger_time_s: 0.0
  clear_time_s: 0.5
  require_pose_valid: true
  require_swing_valid: true
non_finite:                  # NaN/inf in any watched field (counted, ignored)
  severity: failsafe
  trigger_time_s: 0.0
  clear_time_s: 1.0
saturation:                  # actuators/allocation saturated without a break
  severity: warning
  trigger_time_s: 0.0
  clear_time_s: 0.5
  armed_only: true
  limit_s: 1.0
