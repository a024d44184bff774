# anti_swing: gains from the envelope search (CMA-ES with IPOP restarts, components/tools/antiswing/src/cmaes.cpp, tune.cpp).
# command: antiswing tune --controller anti_swing --envelope config/envelope/tune.yaml --search cmaes --cases 20 --from config/controller/tune_init/anti_swing.yaml --budget 100 --rng-seed 1 --sigma0 0.07 --out config/controller/anti_swing.yaml
# tuning envelope 'tune' (evaluation: false), cases with seeds 500000..500019 (disjoint from the evaluation envelope); controllers at the drawn rates; budget 100 evaluations, 9 generations, 0 restarts; mean case cost initial 12.7807 -> best 10.4393
# case cost (envelope.cpp case_cost): ||rms pos||/0.05 m + ||rms att||/5 deg + ||rms swing||/2.5 deg + min(settling, 8 s)/1 s + 4 if settling > 3 s (not settled: 8 s; no payload: 0) + max tilt/30 deg + altitude loss/0.1 m + effort/50 rad/s; diverged 200..300
# Searched on the code before the controller node's rest until arming (rest_until_armed, 2026-12-15): the same command on today's code gives config/controller/checks/rt_<name>.yaml instead; docs/results.md, "The searches re-run", says why these are still the shipped gains.
# Vertical and yaw gains (lambda[2], gamma_a[2]; attitude kp[2], kd[2]) set from the linear margins on 2026-12-22, not searched: `antiswing margins` (docs/eval.md) showed the searched z row (kp 87 N/m) and yaw (60/15) growing at corners of the evaluation envelope's own ranges (120 Hz, 50 ms rotors, 15 ms IMU, 26.7 ms command); now z kp 40 N/m, kd 15.5 N s/m (critically damped), yaw 20/8: every corner decays, also with two control periods of hops. docs/results.md, 'Linear margins'.
# Swing schedule (swing_schedule, eq. 2.6''', 2026-12-22): upsilon_u and gamma_u read at the online cable-length estimate, one pair per cable from the linear margins (`antiswing margins` at that cable: the slowest lateral mode at the nominal delays of config/envelope/margins_nominal.yaml as fast as it goes while every corner of eval.yaml's ranges still decays); the fixed upsilon_u, gamma_u above are no longer read. docs/controller.md, docs/results.md 'Swing schedule'.
# Lateral rows on the schedule and the robust cap (2026-12-22 noon): swing_schedule also carries lambda and gamma_a of the x, y rows, each cable's four lateral gains from the linear margins as before (a compass search at that cable: at 0.3, 0.6, 0.9, 1.2 m from two starts, the faster kept; at 0.45, 0.75, 1.05 m from the gains interpolated between its neighbours, added by a third rule: tune_check 88/141 -> 89/141 settled, 0/200); rho_max 9.65 -> 0.1 by a rule fixed before the evaluation cases were flown (among 9.65, 0.5, 0.1 on tune_check: no divergence, then most settled). docs/results.md 'Lateral rows on the schedule'.
# Rows for the settling (2026-12-22 afternoon): the lateral rows of swing_schedule (lambda, gamma_a, gamma_u, upsilon_u per cable) are now the output of `antiswing schedule-search --controller checks/as_margin_table --kp-min 1.9` (docs/eval.md "Schedule search": the swing's linear settling after a push peaking at 40 deg, mean over 24 plants of tune.yaml + 0.5 x the worst nominal plant, every eval.yaml corner at 120 Hz decaying, kp >= 1.9 N/m), shipped by a rule fixed before it was flown (tune_check: 0/200, settled 89/141 -> 95/141). docs/results.md "Rows for the settling (schedule search)".
type: anti_swing
rate_hz: 250
anti_swing:
  upsilon_a: [2.556051244, 2.556051244, 2.07384917, 2.886056723, 2.886056723, 2]
  gamma_a: [3.351406397, 3.351406397, 10.70931106, 31.27035744, 31.27035744, 12.63603402]
  upsilon_u: [0.008707449428, 0.008707449428]
  gamma_u: [-0.01132958132, -0.01132958132]
  lambda: [1.693610947, 1.693610947, 5.163977795, 0.7857722224, 0.7857722224, 5.905137647]
  b_hat: [1.5, 1.5, 1.5, 0.02, 0.02, 0.04]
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
    upsilon_u: [0.02914, 0.03081, 0.04025, 0.03707, 0.02791, 0.02213, 0.003941]
    gamma_u: [-0.06301, -0.0515, -0.04671, -0.02809, -0.008648, 0.008323, 0.04012]
    lambda: [1.965, 1.888, 1.654, 1.6, 1.5, 1.397, 0.8499]
    gamma_a: [1.663, 1.725, 1.983, 2.076, 2.165, 2.331, 3.847]
    estimate:
      nominal: 0.6
      min: 0.2
      max: 2
  attitude:
    kp: [50.26360579, 50.26360579, 20]
    kd: [11.76809232, 11.76809232, 8]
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
