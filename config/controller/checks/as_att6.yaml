# CHECK VARIANT (docs/results.md, section 0, "The structures compared"): the tuned
# anti_swing of the previous round (checks/as_rows_r4.yaml: attitude_loop thesis_rows) with
#  - the x and y rows set for F_x = -2 x - 8 x' + s_u-signed swing terms of 4 N/rad
#    (Lambda 5.07, Upsilon_a 1, Gamma_a 0.263, Gamma_u 0.00918 with swing_scale 57.3; by
#    F = -(b/Ya)[(Lambda Ya + Ga) e' + Lambda Ga e + s_u (Lambda Yu + Gu) alpha' + s_u Lambda Gu alpha]),
#  - the roll and pitch rows set for a PD of 6 rad/s at damping 1.3 on J = 0.0125 kg m^2
#    (b_hat 0.02 forces damping >= sqrt(b_hat / J) = 1.26 in this law),
#  - swing_sign -1.
# Those searched rows give the attitude a slow pole (-0.76 1/s): robust to the envelope's delays, too
# slow to damp a 4 rad/s swing through the position loop.
type: anti_swing
rate_hz: 250
anti_swing:
  upsilon_a: [1, 1, 2.674873075, 1, 1, 2]
  gamma_a: [0.262966, 0.262966, 6.317947896, 3.75, 3.75, 12.63603402]
  upsilon_u: [0, 0]
  gamma_u: [0.00917924, 0.00917924]
  lambda: [5.07037, 5.07037, 4.329383792, 6, 6, 5.905137647]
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
