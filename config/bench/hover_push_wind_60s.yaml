# deploy/bench.sh: config/scenarios/hover_push_wind.yaml held for 60 s (the loop-steadiness flights at
# 500 Hz and 1 kHz); same vehicle, wind and push.
# Thesis 3.0.3: hover at x = y = 0, z = 1 m; the payload is pushed by a stick at
# t ~ 2 s; a fan adds wind. Evaluation scenario (Table 3.1 is reproduced on it).
name: hover_push_wind_60s
description: "hover_push_wind for 60 s (deploy/bench.sh: loop steadiness over 60 s)"
evaluation: false
vehicle: config/vehicle/q450.yaml
duration: 60.0            # s
sim_rate_hz: 1000.0       # Hz
seed: 1
payload_attached: true
initial:
  p_WB: [0.0, 0.0, 1.0]   # m
setpoint:
  p_WB: [0.0, 0.0, 1.0]   # m
  psi_deg: 0.0
events:
  # Fan: 3 m/s along +Y_W, about 0.3 N of drag on vehicle + payload (docs/model.md),
  # with 0.3 m/s turbulence (0.5 s correlation time).
  - {kind: wind, t: 0.0, wind: [0.0, 3.0, 0.0], turbulence_std: 0.3, turbulence_time: 0.5}
  # Stick push on the payload: 0.2 s, 1.25 N in the X-Y plane at 40 deg from +X_W
  # (impulse 0.25 N s): peak swing 27.4 deg under the plain PD hold of the tests
  # (Simulation.HoverPushWindPushGivesThesisSizedSwing; docs/model.md).
  - {kind: push, t: 2.0, duration: 0.2, force: [0.96, 0.80, 0.0]}
