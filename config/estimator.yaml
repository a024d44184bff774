# antiswing-estimator (docs/estimator.md). Units: SI; frames: world W (X forward, Y left, Z up), body B.
# Each key: value, unit, [allowed range], meaning. `antiswing-estimator --config-docs` prints the same table.
rate_hz: 250                        # Hz [10, 2000], vehicle/state publication rate (the control rate)
status_period_s: 1.0                # s [0.01, 60], component/status period
log_period_s: 1.0                   # s [0, 3600], at most one rejection warning per period
filter:
  gyro_noise_density: 3.0e-4        # rad/s/sqrt(Hz) [1e-7, 1], gyro white noise
  accel_noise_density: 3.0e-3       # m/s^2/sqrt(Hz) [1e-6, 10], accelerometer white noise
  gyro_bias_walk: 2.0e-4            # rad/s/sqrt(s) [1e-9, 1], gyro bias random walk
  accel_bias_walk: 2.0e-3           # m/s^2/sqrt(s) [1e-8, 10], accelerometer bias random walk
  mocap_position_std: 0.001         # m [1e-6, 1], motion-capture position noise per axis
  mocap_attitude_std_deg: 0.2       # deg [1e-4, 30], motion-capture attitude noise per axis
  init_velocity_std: 0.5            # m/s [1e-4, 100], initial velocity uncertainty
  init_gyro_bias_std: 0.01          # rad/s [1e-7, 1], initial gyro bias uncertainty
  init_accel_bias_std: 0.1          # m/s^2 [1e-6, 10], initial accelerometer bias uncertainty
  cable_length: 0.6                 # m [0.05, 10], cable length, attachment point to payload
  swing_angle_std_deg: 0.2          # deg [1e-3, 20], noise of a measured swing angle (W)
  swing_accel_noise_density: 0.5    # rad/s^2/sqrt(Hz) [1e-4, 1000], unmodelled swing acceleration
  init_swing_rate_std: 1.0          # rad/s [1e-4, 100], initial swing-rate uncertainty
  use_swing_rate: false             # bool, also fuse the swing rates of payload/swing
  swing_rate_std: 0.1               # rad/s [1e-4, 100], noise of a measured swing rate (if fused)
  pose_gate_chi2: 30.0              # - [1, 1e6], Mahalanobis gate of a pose (6 DoF; 22.5 is p = 0.999)
  swing_gate_chi2: 25.0             # - [1, 1e6], Mahalanobis gate of a swing measurement (2 or 4 DoF)
  reset_after_rejections: 10        # - [1, 1000], consecutive gated measurements re-initialise that filter at their own rate (sooner, from the third, at half the validity timeout)
  history_s: 0.3                    # s [0.01, 2], how far back a late measurement is still fused
  pose_timeout_s: 1.0               # s [0.005, 5], longest dead-reckoning on the IMU: no fused pose for this long, pose_valid false whatever the covariance (1.0: two or three chained 0.25 s mocap bursts are flown through; a real loss of mocap ends valid 1 s after the last pose)
  max_position_std: 0.02            # m [1e-4, 10], pose_valid false while the position 1-sigma (largest axis) exceeds this; the first pose after that resets position and attitude instead of being gated
  imu_timeout_s: 0.1                # s [0.001, 5], no IMU sample for this long: pose_valid and swing_valid false (0.1 = max_imu_gap_s: the 50-60 ms stalls of a loaded IMU source are integrated through, docs/estimator.md)
  swing_timeout_s: 0.1              # s [0.005, 5], no fused swing for this long: swing_valid false
  max_imu_gap_s: 0.1                # s [0.001, 5], a longer IMU gap re-initialises the navigation filter
  require_swing: true               # bool, valid needs swing_valid as well as pose_valid
  max_gyro: 35.0                    # rad/s [0.1, 1000], plausible |gyro| per axis
  max_accel: 160.0                  # m/s^2 [1, 10000], plausible |accel| per axis
  max_position: 100.0               # m [0.1, 1e5], plausible |p_WB| per axis
  max_swing_deg: 85.0               # deg [1, 89], plausible |alpha| per axis
  max_swing_rate: 20.0              # rad/s [0.1, 1000], plausible |alpha'| per axis
