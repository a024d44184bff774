# antiswing-swing-sensor on the vehicle (schema: antiswing::swing_node::SwingSensorNodeConfig,
# docs/swing_sensor.md). The pot is a two-axis joystick read by the kernel as an evdev device.
source: evdev
device_path: /dev/input/event0   # better: the stable /dev/input/by-id/...-event-joystick link
rate_hz: 250.0                   # Hz
code_x: 0                        # ABS_X
code_y: 1                        # ABS_Y
use_device_range: true           # limits from EVIOCGABS
range_x_min: 0                   # counts, used when the device cannot tell (FIFO, recording)
range_x_max: 1023
range_y_min: 0
range_y_max: 1023
use_event_time: true             # input_event stamps (CLOCK_MONOTONIC via EVIOCSCLOCKID)
max_event_age_s: 0.5
max_events_per_step: 4096
calibration:                     # measure on the bench: docs/swing_sensor.md "Calibration"
  beta_x: {axis: 0, centre_counts: 511.5, counts_per_rad: 366.34, inverted: false}
  beta_y: {axis: 1, centre_counts: 511.5, counts_per_rad: 366.34, inverted: false}
  max_angle: 1.3963              # rad (80 deg): a pot with +-80 deg of travel (the simulated one; 1023 counts over 160 deg)
filter:
  accel_psd: 0.5                 # rad^2/s^3
  measurement_std: 0.0022        # rad
  initial_rate_std: 1.0          # rad/s
  max_gap_s: 0.1                 # s
attitude_source: mocap_pose      # R_WB for the body-to-world step
attitude_timeout_s: 0.1          # s
stale_timeout_s: 0.05            # s
reconnect_min_s: 0.1             # s
reconnect_max_s: 2.0             # s
status_period_s: 1.0             # s
log_period_s: 1.0                # s
