# checks/rt_adaptive_baseline: the adaptive_baseline search re-run, with the documented command (its 'command:' line below, --out config/controller/adaptive_baseline.yaml), on the code after the controller's rest until arming (2026-12-15); not shipped: docs/results.md, "The searches re-run".
# adaptive_baseline: gains from the envelope search (CMA-ES with IPOP restarts, components/tools/antiswing/src/cmaes.cpp, tune.cpp).
# command: antiswing tune --controller adaptive_baseline --envelope config/envelope/tune.yaml --search cmaes --cases 20 --from config/controller/tune_init/adaptive_baseline.yaml --budget 100 --rng-seed 1 --sigma0 0.07 --out config/controller/adaptive_baseline.yaml
# tuning envelope 'tune' (evaluation: false), cases with seeds 500000..500019 (disjoint from the evaluation envelope); controllers at the drawn rates; budget 100 evaluations, 10 generations, 0 restarts; mean case cost initial 146.5020 -> best 15.2760
# case cost (envelope.cpp case_cost): ||rms pos||/0.05 m + ||rms att||/5 deg + ||rms swing||/2.5 deg + min(settling, 8 s)/1 s + 4 if settling > 3 s (not settled: 8 s; no payload: 0) + max tilt/30 deg + altitude loss/0.1 m + effort/50 rad/s; diverged 200..300
type: adaptive_baseline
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
  rho_max: 0
  freeze_on_saturation: true
  sigma: 0
  r_dead_zone: 0
  mass_adapt_gain: 0
  mass_leak: 0
  mass_min: 0
  mass_max: 5
  robust_adaptive: true
  attitude_loop: thesis_rows
  attitude:
    kp: [200, 200, 60]
    kd: [28, 28, 15]
    inertia: [0.0125, 0.0125, 0.023]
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
  kp: [3.604831205, 3.604831205, 7.610583677]
  kd: [3.917336993, 3.917336993, 8.991710047]
  lambda_s: -0.1980413038
  cable_length: 0.6
  theta_hat0: 15
  k_theta: 2.343979184
  c_theta: 1
  theta_min: 0
  theta_max: 37
  cascade:
    max_tilt_deg: 35
    thrust_projection: body_z
    u1_max: 37
  attitude:
    kp: [51.20889199, 51.20889199, 60]
    kd: [8.549708204, 8.549708204, 15]
    inertia: [0.0125, 0.0125, 0.0244]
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
