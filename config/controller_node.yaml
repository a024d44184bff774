# antiswing-controller (docs/controller_node.md). Units: SI; z is world up.
controller: anti_swing                          # anti_swing | anti_swing_thesis | anti_swing_no_gamma | adaptive_baseline | pid
controller_file: config/controller/anti_swing.yaml  # relative to this file's directory, then to the repository root
rate_hz: 250                                    # Hz, loop rate
state_timeout_s: 0.1                            # s, no accepted vehicle/state for this long: stale
min_dt_s: 0.0005                                # s, states closer than this to the last accepted are skipped
max_dt_s: 0.02                                  # s, upper clamp of the control dt
max_future_s: 0.05                              # s, a state stamped further ahead of the node clock is rejected
max_age_s: 0.5                                  # s, a state stamped further behind the node clock is rejected
failsafe_descent_rate: 0.3                      # m/s, FAILSAFE z set-point ramp
failsafe_landing_height: 0.1                    # m, FAILSAFE ramp ends here
hover_p_WB: [0.0, 0.0, 1.0]                     # m, set-point until one arrives on `setpoint`
hover_psi: 0.0                                  # rad
use_allocation_status: true                     # anti-windup from actuators/allocation (per axis)
rest_until_armed: true                          # the core is reset unless actuators/status is ARMED: no windup on the ground
plausibility:                                   # vehicle/state gate before the law: |value| <= limit
  position_m: 100.0                             # m, |x| |y| |z|
  tilt_rad: 1.5                                 # rad, |phi| |theta| (86 deg)
  yaw_rad: 100.0                                # rad, |psi| (unwrapped yaw allowed)
  swing_rad: 1.6                                # rad, |alpha_x| |alpha_y|
  velocity_mps: 30.0                            # m/s
  rate_radps: 50.0                              # rad/s, attitude and swing rates
max_thrust_n: 200.0                             # N, a computed |u1| above this is not published
max_torque_nm: 20.0                             # N m, a computed |tau_i| above this is not published
status_period_s: 1.0                            # s, component/status period
log_period_s: 1.0                               # s, at most one rejection warning per period
