# antiswing-mixer on the vehicle (deploy/graphs/vehicle.yaml; docs/mixer.md): the same mixer as
# config/mixer.yaml, its rotor commands to the ESCs through the kernel's sysfs PWM interface
# instead of actuators/motors. Check chip and channels against the board (ls /sys/class/pwm).
vehicle_file: config/vehicle/q450.yaml # relative to this file's directory, then to the repository root
rate_hz: 250                         # Hz, loop rate
command_timeout_s: 0.1               # s, ARMED without a valid control/wrench this long: FAILSAFE
monitor_timeout_s: 0.5               # s, ARMED without safety/status this long: FAILSAFE
require_safety_monitor: true         # arming needs a fresh safety/status
arm_on_warning: false                # safety WARNING does not allow arming
failsafe_thrust_fraction: 0.95       # 1, FAILSAFE hold thrust / hover thrust
failsafe_hold_s: 2.0                 # s, FAILSAFE time at the hold thrust
failsafe_ramp_s: 1.0                 # s, FAILSAFE linear ramp to zero, then the rotors stop
max_thrust_n: 100.0                  # N, |u1| above this: rejected
max_torque_nm: 10.0                  # N m, |tau_i| above this: rejected
output: pwm                          # the ESCs; actuators/motors is not published
pwm_period_us: 2500.0                # us, 400 Hz
pwm:
  root: /sys/class/pwm               # the kernel's PWM class directory
  chip: 0                            # pwmchip0
  channels: [0, 1, 2, 3]             # pwmM of rotors 1..4 (thesis eq. 1.1 numbering)
  create_dirs: false                 # never on the vehicle: export must create pwmM
status_period_s: 1.0                 # s
log_period_s: 1.0                    # s
