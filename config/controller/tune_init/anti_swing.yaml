# Start point of `antiswing tune --controller anti_swing` (a first guess, not a result).
# The product reading of the thesis law (docs/controller.md):
#  - attitude_loop inner_pd (2.8''): the translational rows of (2.6)-(2.20), with the swing
#    terms, the robust term and the adaptation, are the outer loop; the cascade's roll/pitch
#    set-points are tracked by the inner attitude PD (attitude_pd.hpp, the baselines' inner
#    loop). The attitude rows of (2.6)-(2.8) with b_hat = 0.02 > J cannot be both faster than
#    the swing and robust to the envelope's delays (docs/results.md section 0, block `bandwidth`);
#    the last search of those rows ended with a slow pole at -0.76 1/s, which cannot damp.
#  - b_hat_reading nominal_inertia: tau = diag(b_hat) Upsilon_a^-1 (...), b_hat = nominal
#    mass/inertia of 3.0.2;
#  - swing angles in degrees in r (swing_scale 57.2958) with swing_sign -1: with this plant's
#    alpha convention (payload at +x for alpha_x > 0) the vehicle must follow the swing
#    velocity to damp it. Checked with the inner loop on hover_push_wind (2 seeds): swing_sign
#    -1 settles in 2.3 s (alpha RMS 2.9 deg), +1 diverges.
#  - gravity term from the NOMINAL mass (M_q + m_L) = 1.7 kg (config, not the plant's), adapted
#    by (2.8') (mass_adapt_gain, projected onto [1, 3] kg);
#  - sigma-modification of kappa_hat (2.20a'), kappa_max 5 (projection), rho_max (2.19'):
#    the robust-adaptive departures of docs/controller.md (issue 11).
#  - Gamma_u of either sign (2.6'): the printed Gamma_u = 2.5 Upsilon_u > 0 adds a swing
#    "stiffness" whose phase LAGS the swing velocity, on top of the inner loop's lag; a
#    negative Gamma_u leads it. Start Upsilon_u 0.01, Gamma_u -0.02: from a hand grid on
#    hover_push_wind (the thesis scenario, in neither envelope; 2 seeds, Upsilon_u 0.005-0.2,
#    Gamma_u -0.3..0.038): settling 13.9 s with Gamma_u +0.003, 5.5 s with -0.04, unstable at
#    -0.08. The search spans Gamma_u over [-0.1, 0.1] (tune.cpp).
# Translational and adaptive gains: the previous search's result (thesis_rows); inner
# attitude PD: the adaptive baseline's searched roll/pitch PD (kp 40.6 1/s^2, kd 8.5 1/s,
# ~6.4 rad/s, zeta 0.67), the attitude bandwidth the envelope's delays allow. The attitude
# rows of the law below are unused with inner_pd (kept so that the file also reads as the
# printed structure).
type: anti_swing
rate_hz: 250
anti_swing:
  upsilon_a: [4.112083094, 4.112083094, 2.674873075, 2.886056723, 2.886056723, 2]
  gamma_a: [2.323807341, 2.323807341, 6.317947896, 31.27035744, 31.27035744, 12.63603402]
  upsilon_u: [0.01, 0.01]
  gamma_u: [-0.02, -0.02]
  lambda: [2.74957232, 2.74957232, 4.329383792, 0.7857722224, 0.7857722224, 5.905137647]
  b_hat: [1.5, 1.5, 1.5, 0.02, 0.02, 0.04]
  b_hat_reading: nominal_inertia
  E: 0.3
  beta: 25.51056429
  gamma_1: 1
  nu: 0.001
  eps: 0.03274130349
  kappa_hat0: [0.008713944093, 0.008713944093, 0.008713944093]
  gamma0: 0.1
  use_gamma: true
  swing_scale: 57.29577951
  swing_sign: -1
  gravity_ff_mass: 1.7
  kappa_max: 5
  rho_max: 4.252043006
  freeze_on_saturation: true
  sigma: 0.1411926535
  r_dead_zone: 0
  mass_adapt_gain: 0.06075855808
  mass_leak: 0
  mass_min: 1
  mass_max: 3
  robust_adaptive: true
  attitude_loop: inner_pd
  attitude:
    kp: [40.58, 40.58, 60]
    kd: [8.48, 8.48, 15]
    inertia: [0.0125, 0.0125, 0.023]
  cascade:
    max_tilt_deg: 35
    thrust_projection: body_z
    u1_max: 37
  unused:
    eta: [2, 3, 1]
    zeta: [1, 2, 1]
    gamma_0: 2
    gamma_2: 2
