# anti_swing: gains from the automated search (components/tools/antiswing/src/tune.cpp).
# command: antiswing tune --controller anti_swing --scenario config/scenarios/tune_push.yaml --from config/controller/tune_init/anti_swing.yaml --budget 800 --seeds 3 --rng-seed 1 --also-rate 200 --out config/controller/anti_swing.yaml
# tuning seeds 10001..10003 (never evaluation seeds) at controller rate 250 Hz and 200 Hz; budget 800 evaluations; cost (mean over seeds and rates) initial 6.7654 -> best 5.1473; 148 accepted steps
# cost = ||RMS pos||/0.05 m + ||RMS att||/5 deg + ||RMS swing||/5 deg + residual swing/2 deg (+100..200 if diverged)
type: anti_swing
rate_hz: 250
anti_swing:
  upsilon_a: [2.801317707, 2.801317707, 3.305653845, 0.7606122394, 0.7606122394, 2]
  gamma_a: [3.474948127, 3.474948127, 51.96585324, 29.82358451, 29.82358451, 3.125293052]
  upsilon_u: [0.0006829615905, 0.0006829615905]
  gamma_u: [0.08970737067, 0.08970737067]
  lambda: [7.692319609, 7.692319609, 1.16357329, 29.67973814, 29.67973814, 21.07940036]
  b_hat: [1.5, 1.5, 1.5, 0.02, 0.02, 0.04]
  b_hat_reading: nominal_inertia
  E: 0.3
  beta: 40.06744232
  gamma_1: 1
  nu: 0.001
  eps: 0.2869746945
  kappa_hat0: [0.02714481838, 0.02714481838, 0.02714481838]
  gamma0: 0.1
  use_gamma: true
  swing_scale: 57.29577951
  swing_sign: -1
  gravity_ff_mass: 1.7
  kappa_max: 1000
  freeze_on_saturation: true
  cascade:
    max_tilt_deg: 35
    thrust_projection: body_z
    u1_max: 37
  unused:
    eta: [2, 3, 1]
    zeta: [1, 2, 1]
    gamma_0: 2
    gamma_2: 2
adaptive_baseline:
  kp: [3, 3, 8]
  kd: [3, 3, 5]
  lambda_s: 0
  cable_length: 0.6
  theta_hat0: 15
  k_theta: 4
  c_theta: 1
  theta_min: 0
  theta_max: 40
  cascade:
    max_tilt_deg: 35
    thrust_projection: body_z
    u1_max: 40
  attitude:
    kp: [200, 200, 60]
    kd: [28, 28, 15]
    inertia: [0.0125, 0.0125, 0.023]
pid:
  pos_p: [1, 1, 1.5]
  vel_p: [2, 2, 4]
  vel_i: [0.4, 0.4, 2]
  vel_d: [0, 0, 0]
  vel_max: 2
  vel_i_limit: 3
  d_filter: 0.02
  att_p: [8, 8, 4]
  rate_max: 4
  rate_p: [25, 25, 12]
  rate_i: [2, 2, 1]
  rate_i_limit: 5
  mass: 1.7
  inertia: [0.0125, 0.0125, 0.023]
  swing_rate_gain: 0
  swing_sign: 1
  cascade:
    max_tilt_deg: 35
    thrust_projection: body_z
    u1_max: 40
