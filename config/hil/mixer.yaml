# antiswing-mixer in hardware-in-the-loop emulation (deploy/graphs/hil.yaml): config/hw/mixer.yaml
# with the PWM root a plain directory that antiswing-simulator reads back (config/hil/simulator.yaml,
# rotor_pwm; docs/mixer.md). It is on a memory filesystem (/dev/shm, tmpfs), as sysfs is: on a
# disk filesystem every write goes through its journal and stalled the 250 Hz loop for up to
# 0.66 s (docs/tools.md, "The hil flight").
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
  root: /dev/shm/antiswing-hil/pwm   # sysfs-shaped directory on tmpfs, created (the simulator reads it)
  chip: 0                            # pwmchip0
  channels: [0, 1, 2, 3]             # pwmM of rotors 1..4 (thesis eq. 1.1 numbering)
  create_dirs: true                  # a plain directory stands in for sysfs: make pwmchipN/pwmM
status_period_s: 1.0                 # s
log_period_s: 1.0                    # s
