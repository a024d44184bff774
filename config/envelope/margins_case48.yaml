# For `antiswing margins` (docs/eval.md, "Linear margins"): evaluation case 48 of eval.yaml as one
# point, from its line in cases.txt (`48: unclasp rate 120 Hz, payload 0.18 kg, L 1.16 m, M_q 1.22 kg, T_m 41 ms, lat imu/swing/mocap/cmd 13/6/19/23.0 ms`); the inertia is
# not in that line and stays nominal; command_latency is the whole command path (extra periods
# included). Not flown.
name: margins_case48
description: "eval.yaml case 48 as one point"
evaluation: false
vehicle: config/vehicle/q450.yaml
first_seed: 800000
cases: 1
ranges:
  payload_mass: [0.18, 0.18]
  cable_length: [1.16, 1.16]
  vehicle_mass_scale: [0.81333, 0.81333]     # M_q 1.22 kg / 1.5 kg
  inertia_scale: [1.0, 1.0]
  rotor_time_constant: [0.041, 0.041]
  imu_latency: [0.013, 0.013]
  swing_latency: [0.006, 0.006]
  mocap_latency: [0.005, 0.005]    # not used by margins
  command_latency: [0.023, 0.023]
  extra_periods: [0, 0]
  rates_hz: [120]
