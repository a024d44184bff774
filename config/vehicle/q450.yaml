# Q450 "x" quadrotor with Turnigy SK3-2826 motors and a cable-suspended payload
# (thesis section 3.0.1). Schema: antiswing::sim::VehicleParams (docs/model.md).
# Every value: unit, then where it comes from. "estimate" = derived in docs/model.md.

mass_vehicle: 1.5          # kg. Thesis 3.0.1: "weighing ~1.5 kg" (frame, motors, battery, Pi 4).
inertia: [0.0125, 0.0125, 0.0244]
                           # kg m^2, diag(J_xx, J_yy, J_zz). Estimate: four 0.10 kg motor+ESC+arm
                           # point masses at 0.225 m on the 45-deg diagonals (0.0101 about X/Y,
                           # 0.0203 about Z) plus a 1.1 kg central box 0.15 x 0.15 x 0.06 m
                           # (0.0024 / 0.0024 / 0.0041). Not measured; the thesis gives none.
arm_length: 0.225          # m. Q450: 450 mm motor-to-motor diagonal / 2.
thrust_coeff: 1.16e-5      # N/(rad/s)^2, C_T. Estimate: 10x4.5 propeller, hover of 1.7 kg at
                           # ~600 rad/s (5700 rpm) per rotor, typical of SK3-2826-980kV on 3S.
moment_coeff: 0.016        # m, C_M = yaw torque / thrust. Typical 10-inch propeller
                           # (C_Q/C_T * D / (2 pi) ~ 0.016 m); not given in the thesis.
rotor_angle_deg: [45.0, 135.0, 225.0, 315.0]
                           # deg from +X_B counter-clockwise (Z up): rotor 1 front-left, then CCW.
                           # Q450 "x" frame (thesis Fig. 1.2); see math/rotor_geometry.hpp.
rotor_spin: [-1, 1, -1, 1] # -, reaction-torque sign about +Z_B, thesis eq. 1.1 pattern.
rotor_time_constant: 0.03  # s. Estimate for a ~60 g, 10-inch propeller on an SK3-2826 with a
                           # SimonK/BLHeli ESC (typical 20-50 ms); not given in the thesis.
omega_min: 100.0           # rad/s, ESC idle (~950 rpm). Estimate.
omega_max: 900.0           # rad/s (~8600 rpm). Estimate: 980 kV x 11.1 V = 10900 rpm unloaded,
                           # ~80 % under a 10x4.5 load; max thrust 4 x 9.4 N, thrust/weight 2.3.
mass_payload: 0.2          # kg, m_L. Thesis 3.0.1: "a payload (~0.2 kg)".
cable_length: 0.6          # m, L. NOT given in the thesis; chosen (photo-scale guess, Fig. 1.5).
                           # Swing frequency sqrt(g (M_q+m_L)/(M_q L)) = 4.3 rad/s (1.46 s period).
drag_lin_vehicle: 0.0      # N s/m, linear (rotor) drag. Not modelled by default.
drag_quad_vehicle: 0.03    # N s^2/m^2, 0.5 rho C_d A with rho 1.2 kg/m^3, C_d 1.0, A 0.05 m^2
                           # (frame + battery seen from the side). Estimate.
drag_quad_payload: 0.006   # N s^2/m^2, 0.5 rho C_d A with C_d 1.0, A 0.01 m^2 (10 cm box). Estimate.
esc:                       # ESC thrust-to-pulse curve (PX4 THR_MDL_FAC style, docs/mixer.md):
                           # thrust / max thrust = a u^2 + (1 - a) u, u = (pulse - min) / (max - min).
  pwm_min_us: 1000.0       # us, zero thrust (armed). Standard RC/ESC range 1000-2000 us.
  pwm_max_us: 2000.0       # us, full thrust (omega_max).
  pwm_disarmed_us: 900.0   # us, stopped rotor (disarmed, killed), below the armed minimum.
  thrust_model_factor: 0.3 # 1, a. Estimate, between linear (0) and quadratic (1); NOT measured:
                           # identify it on a thrust stand before flight (docs/mixer.md).
