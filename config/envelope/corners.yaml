# The DELAY CORNER of the evaluation envelope (docs/results.md, "The delay corner"): the ranges
# of eval.yaml, and every case set to their slow, late, light end (corner_every: 1) after its
# class and disturbances were drawn. A vertex check: no random draw of eval.yaml was seen to
# reach it (seed 48, one anti_swing diverges in, has 13/6/19/23 ms). Seeds 900000.., disjoint from eval.yaml
# (0..199) and tune.yaml (500000..).
name: corners
description: "the delay corner of eval.yaml: every case at the lowest rate (120 Hz), the largest latencies (imu/swing 15 ms, mocap 30 ms, command 10 ms + 2 periods), the slowest rotors (50 ms) and the lightest vehicle and inertia (-20 %); classes and disturbances drawn as in eval.yaml"
evaluation: true
vehicle: config/vehicle/q450.yaml
first_seed: 900000
cases: 8
sim_rate_hz: 1000
corner_every: 1                  # every case is the corner (EnvelopeConfig::corner_every)
ranges:
  payload_mass: [0.05, 0.5]        # kg; "none" is the hover_empty and clasp (before it) classes
  cable_length: [0.3, 1.2]         # m
  vehicle_mass_scale: [0.8, 1.2]
  inertia_scale: [0.8, 1.2]
  rotor_time_constant: [0.015, 0.05]  # s
  imu_latency: [0.001, 0.015]      # s
  swing_latency: [0.002, 0.015]    # s
  mocap_latency: [0.005, 0.03]     # s
  command_latency: [0.0, 0.01]     # s, plus extra_periods control periods
  extra_periods: [1, 2]
  mocap_dropout: [0.0, 0.05]
  mocap_burst_probability: [0.0, 0.01]
  mocap_burst_frames: 30           # a burst of up to 30 frames (0.25 s at 120 Hz); bursts can chain (seed 42: 0.47 s)
  wind_speed: [0.0, 5.0]           # m/s
  turbulence: [0.0, 0.5]           # m/s
  push_impulse: [0.05, 0.5]        # N s (thesis: 0.25 N s)
  push_duration: [0.1, 0.3]        # s
  push_max_dv: 2.5                 # m/s: impulse <= 2.5 m/s x sqrt(L / 0.6 m) x payload mass (twice the thesis's 0.25 N s / 0.2 kg on 0.6 m)
  push_reference_cable: 0.6        # m: the cap scales with sqrt(cable / this): the same swing amplitude (~62 deg free) on every cable
  gust_peak: [1.0, 5.0]            # m/s
  gust_duration: [0.5, 2.0]        # s
  rates_hz: [120, 200, 250, 500, 1000]
classes:
  hover_empty: 1
  clasp: 1
  unclasp: 1
  pushes: 2
  gust: 1
  hover_empty_duration: 60
  settle_window: 20               # s flown after the last disturbance: a swing that is not damped grows over 10-20 s (seed 7); 8 s hid it
