# antiswing-imu on the vehicle (deploy/graphs/vehicle.yaml; docs/imu.md): the IIO IMU in
# buffered mode. Set device (or device_name) and the body_* mounting axes for the airframe.
mode: buffered                 # /dev/iio:deviceN records; sysfs: poll in_*_raw
sysfs_root: /sys/bus/iio/devices
dev_root: /dev
device: iio:device0            # or device: "" and device_name: <the name file>
device_name: ""
configure: true                # enable scan elements, buffer, monotonic timestamps, frequency
sampling_frequency_hz: 500.0   # Hz
buffer_length: 64              # samples
body_x: "+x"                   # sensor axis along X_B (forward): set from the mounting
body_y: "+y"                   # sensor axis along Y_B (left)
body_z: "+z"                   # sensor axis along Z_B (up)
rate_hz: 500.0                 # Hz
use_sample_time: true
max_sample_age_s: 0.5          # s
max_gyro: 35.0                 # rad/s
max_accel: 160.0               # m/s^2
stale_timeout_s: 0.05          # s
reconnect_min_s: 0.1           # s
reconnect_max_s: 2.0           # s
status_period_s: 1.0           # s
log_period_s: 1.0              # s
