# Start point of `antiswing tune --controller anti_swing` (a first guess, not a result).
# The product reading of the thesis law (docs/controller.md):
#  - b_hat_reading nominal_inertia: tau = diag(b_hat) Upsilon_a^-1 (...), b_hat = nominal
#    mass/inertia of 3.0.2;
#  - swing angles in degrees in r (swing_scale 57.2958) with swing_sign -1: with this plant's
#    alpha convention (payload at +x for alpha_x > 0) the thesis's positive Upsilon_u would
#    push the vehicle against the swing velocity, which excites the swing;
#  - gravity term from the NOMINAL mass (M_q + m_L) = 1.7 kg (config, not the plant's), adapted
#    by (2.8') (mass_adapt_gain, projected onto [1, 3] kg);
#  - sigma-modification of kappa_hat (2.20a', sigma 0.5 1/s) and kappa_max 5 (projection):
#    the robust-adaptive departures of docs/controller.md (issue 11).
# beta = 30 instead of the thesis's 3: with beta = 3 the kappa_hat_i grow without bound in
# hover (their only leakage is beta ||chi||, and chi ~ 0 in hover) and every point near the
# start diverges at the first push, so the search has no slope to follow (checked: cost 181
# for 20 evaluations). The search may take beta anywhere in [1.5, 1000].
# Translational and swing gains: thesis values. Roll/pitch rows: Lambda 4, Gamma_a/Upsilon_a 8
# (effective PD, b_hat/J ~ 1.6: Kd/J ~ 19 1/s, Kp/J ~ 51 1/s^2, ~7 rad/s), yaw row Lambda 3,
# Gamma_a/Upsilon_a 4 (Kd/J ~ 12 1/s): faster than the position loop (a cascade needs it) but
# inside the delay margin of the envelope (IMU latency up to 15 ms, one or two control
# periods at 120 Hz, command latency, 15-50 ms rotor lag). The previous start (~17 and ~8 1/s
# for Gamma_a/Upsilon_a, Lambda 17 and 8) and the gains the search found from it (yaw
# Kd/J ~ 79 1/s) put the yaw loop in a limit cycle behind these delays: rotor-speed effort
# ~230 rad/s RMS (docs/results.md section 0).
# rho_max 1 (2.19'): the robust term is bounded (docs/controller.md); the search tunes it.
type: anti_swing
rate_hz: 250.0
anti_swing:
  upsilon_a: [1, 1, 3, 2, 2, 2]
  gamma_a: [1, 1, 2, 16, 16, 8]
  upsilon_u: [0.02, 0.02]
  gamma_u: [0.05, 0.05]
  lambda: [1.0, 1.0, 1.2, 4, 4, 3]
  b_hat: [1.5, 1.5, 1.5, 0.02, 0.02, 0.04]
  b_hat_reading: nominal_inertia
  E: 0.3
  beta: 30.0
  gamma_1: 1.0
  nu: 0.001
  eps: 0.1
  kappa_hat0: [0.01, 0.01, 0.01]
  gamma0: 0.1
  use_gamma: true
  swing_scale: 57.29577951308232
  swing_sign: -1.0
  gravity_ff_mass: 1.7
  kappa_max: 5.0
  rho_max: 1.0
  freeze_on_saturation: true
  sigma: 0.5
  r_dead_zone: 0.0
  mass_adapt_gain: 0.05
  mass_leak: 0.0
  mass_min: 1.0
  mass_max: 3.0
  robust_adaptive: true
  cascade: {max_tilt_deg: 35.0, thrust_projection: body_z, u1_max: 37.0}
