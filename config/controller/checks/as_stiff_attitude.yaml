# checks/as_stiff_attitude: a candidate that did not ship (2026-12-25; docs/results.md "The wind floor, and a stiffer inner loop").
# anti_swing with the inner attitude PD's roll/pitch kp 50.26 -> 56.4, kd 11.77 -> 10.7 and b_hat x,y 1.5 -> 0.5 with
# upsilon_a x,y 2.556 -> 0.852 (b_hat / upsilon_a, the map v -> tau, unchanged, so each lateral row keeps its kp and swing
# gains and only kd's b_hat Lambda part drops: the sliding surface's kd^2 >= 4 b_hat kp), then the lateral rows of
# `antiswing schedule-search --controller checks/as_stiff_attitude --kp-min 1.9` from anti_swing's rows.
# The attitude and b_hat values came from a linear probe outside the project (four lateral gains and the two attitude
# gains free at 0.3, 0.6, 0.9, 1.2 m, the schedule search's cost). Rule fixed before it was flown: ships if tune_check
# diverges 0/200, settles more than anti_swing's 95/141, and margins over eval.yaml has no growing corner.
# tune_check: 1/200 diverged [500049: 120 Hz, T_m 49 ms, KILL on tilt at 10.6 s], 102/140 settled: not shipped.
type: anti_swing
rate_hz: 250
anti_swing:
  upsilon_a: [0.852017081, 0.852017081, 2.07384917, 2.886056723, 2.886056723, 2]
  gamma_a: [3.351406397, 3.351406397, 10.70931106, 31.27035744, 31.27035744, 12.63603402]
  upsilon_u: [0.008707449428, 0.008707449428]
  gamma_u: [-0.01132958132, -0.01132958132]
  lambda: [1.693610947, 1.693610947, 5.163977795, 0.7857722224, 0.7857722224, 5.905137647]
  b_hat: [0.5, 0.5, 1.5, 0.02, 0.02, 0.04]
  b_hat_reading: nominal_inertia
  E: 0.3
  beta: 32.79074459
  gamma_1: 1
  nu: 0.001
  eps: 0.0868147886
  kappa_hat0: [0.007600953328, 0.007600953328, 0.007600953328]
  gamma0: 0.1
  use_gamma: true
  swing_scale: 57.29577951
  swing_sign: -1
  gravity_ff_mass: 1.7
  kappa_max: 5
  rho_max: 0.1
  freeze_on_saturation: true
  sigma: 0.3666208798
  r_dead_zone: 0
  mass_adapt_gain: 0.04445518268
  mass_leak: 0
  mass_min: 1
  mass_max: 3
  robust_adaptive: true
  attitude_loop: inner_pd
  swing_schedule:
    cable: [0.3, 0.45, 0.6, 0.75, 0.9, 1.05, 1.2]
    upsilon_u: [0.02892, 0.04023, 0.0758, 0.04405, 0.03303, 0.0354, 0.003019]
    gamma_u: [-0.05735, -0.07056, -0.08316, -0.0515, -0.03734, 0.02314, 0.05304]
    lambda: [1.91, 1.967, 1.341, 1.745, 2.071, 0.7803, 0.7939]
    gamma_a: [1.988, 1.648, 2.468, 2.028, 1.592, 4.217, 4.136]
    estimate:
      nominal: 0.6
      min: 0.2
      max: 2
  attitude:
    kp: [56.4, 56.4, 20]
    kd: [10.7, 10.7, 8]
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
    kp: [40.58, 40.58, 60]
    kd: [8.48, 8.48, 15]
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
lqr:
  mass_vehicle: 1.5
  mass_payload: 0.2
  cable_length: 0.6
  inertia: [0.0125, 0.0125, 0.0244]
  rotor_time_constant: 0.03
  rate_hz: 250
  q_pos_xy: 10
  q_pos_z: 20
  q_att_rp: 1
  q_yaw: 1
  q_swing: 2
  q_vel_xy: 1
  q_vel_z: 2
  q_rate_rp: 0.05
  q_rate_yaw: 0.05
  q_swing_rate: 0.2
  q_int_xy: 2
  q_int_z: 4
  q_wrench: 1e-06
  r_thrust: 0.05
  r_torque_rp: 50
  r_torque_yaw: 50
  max_position_error: 1
  integral_limit: 1
  u1_max: 40
