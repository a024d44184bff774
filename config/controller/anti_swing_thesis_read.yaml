# anti_swing_thesis_read: the gains of thesis 3.0.2 VERBATIM with every product reading of
# docs/controller.md (b_hat as nominal inertia, swing in degrees with sign -1, gravity term
# from the nominal mass 1.7 kg adapted by (2.20e)) and the robust-adaptive modifications of
# issue 11 (sigma 0.5, kappa_max 5; the same values as the start point of the anti_swing
# search). Never tuned: with anti_swing_thesis and anti_swing it tells re-reading from re-tuning.
type: anti_swing
rate_hz: 250.0
anti_swing:
  upsilon_a: [1, 1, 3, 2, 2, 2]             # Upsilon_a = diag{1, 1, 3, 2, 2, 2}
  gamma_a: [1, 1, 2, 4, 4, 4]               # Gamma_a = diag{1, 1, 2, 4, 4, 4}
  upsilon_u: [0.02, 0.02]                   # Upsilon_u = [[0.02 0 0 0 0 0], [0 0.02 0 0 0 0]]^T
  gamma_u: [0.05, 0.05]                     # Gamma_u = 2.5 Upsilon_u
  lambda: [1.0, 1.0, 1.2, 0.5, 0.5, 0.2]    # Lambda = diag{1.0, 1.0, 1.2, 0.5, 0.5, 0.2}
  b_hat: [1.5, 1.5, 1.5, 0.02, 0.02, 0.04]  # b_hat = diag{1.5, 1.5, 1.5, 0.02, 0.02, 0.04}
  b_hat_reading: nominal_inertia            # product reading: tau = diag(b_hat) Upsilon_a^-1 v
  E: 0.3
  beta: 3.0
  gamma_1: 1.0
  nu: 0.001
  eps: 0.1                                  # epsilon of Remark 3
  kappa_hat0: [0.01, 0.01, 0.01]            # kappa_hat_i(0)
  gamma0: 0.1                               # gamma(0)
  use_gamma: true
  swing_scale: 57.29577951308232            # product reading: alpha in deg in r
  swing_sign: -1.0                          # product reading: damps with this plant's alpha
  gravity_ff_mass: 1.7                      # NOMINAL (M_q + m_L), adapted by (2.20e)
  kappa_max: 5.0                            # projection (2.20a')
  freeze_on_saturation: true
  sigma: 0.5                                # sigma-modification (2.20a')
  mass_adapt_gain: 0.05                     # (2.20e)
  mass_min: 1.0
  mass_max: 3.0
  cascade: {max_tilt_deg: 35.0, thrust_projection: body_z, u1_max: 37.0}
  # Listed in 3.0.2 but used by no equation of chapter 2 (not read by the law):
  unused: {eta: [2, 3, 1], zeta: [1, 2, 1], gamma_0: 2.0, gamma_2: 2.0}
