# antiswing-swing-sensor in simulation: payload/swing_raw from antiswing-simulator through the
# same calibration and filter (docs/swing_sensor.md). For the evdev path in simulation, set
# source: evdev and device_path to the simulator's swing_fifo.path instead.
source: swing_raw
device_path: /tmp/antiswing_swing_pot
rate_hz: 250.0
attitude_source: mocap_pose
attitude_timeout_s: 0.3          # s, above the longest mocap dropout the estimator dead-reckons through
