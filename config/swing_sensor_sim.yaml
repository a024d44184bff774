# antiswing-swing-sensor in simulation: payload/swing_raw from antiswing-simulator through the
# same calibration and filter (docs/swing_sensor.md). For the evdev path in simulation, set
# source: evdev and device_path to the simulator's swing_fifo.path instead.
source: swing_raw
device_path: /tmp/antiswing_swing_pot
rate_hz: 250.0
attitude_source: vehicle_state   # R_WB for the body-to-world step, from the estimator (pose_valid): it dead-reckons the attitude through mocap occlusions of up to 1 s (docs/estimator.md, "Validity"), a held mocap attitude would go stale in one
attitude_timeout_s: 0.3          # s, no vehicle/state with pose_valid for this long: payload/swing valid = false
