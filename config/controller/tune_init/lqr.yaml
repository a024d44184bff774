# Start point of `antiswing tune --controller lqr` (a first guess, not a result): nominal model
# of q450 + 0.2 kg on 0.6 m; Bryson-like weights (1/max error^2) picked by hand.
type: lqr
rate_hz: 250
lqr:
  mass_vehicle: 1.5
  mass_payload: 0.2
  cable_length: 0.6
  inertia: [0.0125, 0.0125, 0.0244]
  rotor_time_constant: 0.03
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
  q_wrench: 1e-6
  r_thrust: 0.05
  r_torque_rp: 50
  r_torque_yaw: 50
  max_position_error: 1
  integral_limit: 1
  u1_max: 37
