# For `antiswing margins` (docs/eval.md, "Linear margins"): the nominal vehicle with the payload
# and cable ranges of eval.yaml and one set of moderate delays (5 ms IMU and pot, 5 ms plus one
# control period on the command path, 30 ms rotors) at three rates. Not flown: it has no cases
# of its own worth reporting (evaluation: false).
name: margins_nominal
description: "nominal vehicle, payload 0.05-0.5 kg, cable 0.3-1.2 m, 5 ms delays, 120/250/1000 Hz"
evaluation: false
vehicle: config/vehicle/q450.yaml
first_seed: 800000
cases: 1
ranges:
  payload_mass: [0.05, 0.5]        # kg
  cable_length: [0.3, 1.2]         # m
  vehicle_mass_scale: [1.0, 1.0]
  inertia_scale: [1.0, 1.0]
  rotor_time_constant: [0.03, 0.03]  # s
  imu_latency: [0.005, 0.005]      # s
  swing_latency: [0.005, 0.005]    # s
  mocap_latency: [0.005, 0.005]    # s (not used by margins: the state refers to the newest IMU sample)
  command_latency: [0.005, 0.005]  # s, plus extra_periods control periods
  extra_periods: [1, 1]
  rates_hz: [120, 250, 1000]
