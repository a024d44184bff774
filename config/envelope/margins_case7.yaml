# For `antiswing margins` (docs/eval.md, "Linear margins"): evaluation case 7 of eval.yaml as one
# point, from its line in cases.txt (`7: pushes rate 250 Hz, payload 0.31 kg, L 0.31 m, M_q 1.21 kg, T_m 27 ms, lat imu/swing/mocap/cmd 4/9/24/9.8 ms`); the inertia is
# not in that line and stays nominal; command_latency is the whole command path (extra periods
# included). Not flown.
name: margins_case7
description: "eval.yaml case 7 as one point"
evaluation: false
vehicle: config/vehicle/q450.yaml
first_seed: 800000
cases: 1
ranges:
  payload_mass: [0.31, 0.31]
  cable_length: [0.31, 0.31]
  vehicle_mass_scale: [0.80667, 0.80667]     # M_q 1.21 kg / 1.5 kg
  inertia_scale: [1.0, 1.0]
  rotor_time_constant: [0.027, 0.027]
  imu_latency: [0.004, 0.004]
  swing_latency: [0.009, 0.009]
  mocap_latency: [0.005, 0.005]    # not used by margins
  command_latency: [0.0098, 0.0098]
  extra_periods: [0, 0]
  rates_hz: [250]
