# Evaluation envelope (issue 11): Monte Carlo over the plant, the delays, the rates and the
# disturbance sequences; controllers configured from their nominal files only.
# Seeds 0..199; the tuning envelope (tune.yaml) uses 500000.. : no draw is shared.
name: eval
description: "payload 0-0.5 kg, cable 0.3-1.2 m, mass/inertia +-20 %, rotor lag 15-50 ms, latency imu/swing <= 15 ms, mocap <= 30 ms, command path + 1-2 control periods, dropout bursts, 120-1000 Hz; hover without payload 60 s, clasp, unclasp at any phase, 1-3 pushes up to 0.5 N s (and at most 2.5 m/s x payload mass), gusts, wind <= 5 m/s"
evaluation: true
vehicle: config/vehicle/q450.yaml
first_seed: 0
cases: 200
sim_rate_hz: 1000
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
