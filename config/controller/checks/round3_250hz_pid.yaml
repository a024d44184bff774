# pid: gains from the automated search (components/tools/antiswing/src/tune.cpp).
# command: antiswing tune --controller pid --scenario config/scenarios/tune_push.yaml --from config/controller/tune_init/pid.yaml --budget 800 --seeds 3 --rng-seed 1 --also-rate 200 --out config/controller/pid.yaml
# tuning seeds 10001..10003 (never evaluation seeds) at controller rate 250 Hz and 200 Hz; budget 800 evaluations; cost (mean over seeds and rates) initial 8.0646 -> best 6.1290; 93 accepted steps
# cost = ||RMS pos||/0.05 m + ||RMS att||/5 deg + ||RMS swing||/5 deg + residual swing/2 deg (+100..200 if diverged)
type: pid
rate_hz: 250
anti_swing:
  upsilon_a: [1, 1, 3, 2, 2, 2]
  gamma_a: [1, 1, 2, 4, 4, 4]
  upsilon_u: [0.02, 0.02]
  gamma_u: [0.05, 0.05]
  lambda: [1, 1, 1.2, 0.5, 0.5, 0.2]
  b_hat: [1.5, 1.5, 1.5, 0.02, 0.02, 0.04]
  b_hat_reading: inverse
  E: 0.3
  beta: 3
  gamma_1: 1
  nu: 0.001
  eps: 0.1
  kappa_hat0: [0.01, 0.01, 0.01]
  gamma0: 0.1
  use_gamma: true
  swing_scale: 1
  swing_sign: 1
  gravity_ff_mass: 0
  kappa_max: 1000
  freeze_on_saturation: true
  cascade:
    max_tilt_deg: 35
    thrust_projection: body_z
    u1_max: 40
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
  pos_p: [1.559269977, 1.559269977, 1.70469184]
  vel_p: [2.605320643, 2.605320643, 8.232711024]
  vel_i: [2.152240721, 2.152240721, 2.491798701]
  vel_d: [0, 0, 0]
  vel_max: 2
  vel_i_limit: 3
  d_filter: 0.02
  att_p: [7.910205469, 7.910205469, 4]
  rate_max: 4
  rate_p: [6.376140573, 6.376140573, 12]
  rate_i: [2, 2, 1]
  rate_i_limit: 5
  mass: 1.7
  inertia: [0.0125, 0.0125, 0.0244]
  swing_rate_gain: 0
  swing_sign: 1
  cascade:
    max_tilt_deg: 35
    thrust_projection: body_z
    u1_max: 37
