# antiswing-simulator in hardware-emulation mode (deploy/graphs/hil.yaml; docs/simulator.md):
# it speaks the vehicle's hardware interfaces so that the vehicle graph's components run their
# hardware paths unchanged: NatNet served on loopback (config/hil/mocap_bridge.yaml), the cable
# pot as input_event frames into a FIFO (config/hil/swing_sensor.yaml), rotor commands read back
# from the sysfs-shaped PWM directory the mixer writes (config/hil/mixer.yaml). It still publishes
# sensors/imu on DDS (no IIO device is emulated). The FIFO and the PWM directory are on a memory
# filesystem (/dev/shm, tmpfs, as sysfs and a device node are): on a disk filesystem each write of a
# PWM file goes through the journal (it stalled the mixer's 250 Hz loop for up to 0.66 s), and each
# FIFO write updates the inode's times (up to 3 ms); docs/tools.md, "The hil flight".
# The mixer, started first, creates /dev/shm/antiswing-hil/.
scenario: config/scenarios/hover_push_wind.yaml  # relative to base_dir
base_dir: "."                 # run from the repository root (the launcher does)
rate_hz: 250.0                # Hz, node loop; the plant steps at the scenario's sim_rate_hz (1 kHz)
seed: 0                       # 0: the scenario's seed
max_steps_per_tick: 40        # RK4 steps per tick at most
motor_timeout_s: 0.1          # s
publish_mocap_pose: false     # the mocap bridge publishes mocap/pose from the NatNet stream
natnet:
  enabled: true
  host: 127.0.0.1             # loopback only
  port: 1511                  # NatNet data port
  command_port: 1510          # NatNet command port
  version: "3.1"              # bitstream
  transport: unicast          # to connected clients
  multicast_group: 239.255.42.99
  up_axis: y                  # Motive's default Y-up streaming
  rigid_body_id: 1
  rigid_body_name: quad
status_period_s: 1.0          # s
swing_fifo:
  path: /dev/shm/antiswing-hil/swing_pot  # the pot as input_event records (config/hil/swing_sensor.yaml device_path)
rotor_pwm:
  enabled: true               # rotor commands from PWM, not actuators/motors
  pwm:
    root: /dev/shm/antiswing-hil/pwm  # the mixer's pwm.root (config/hil/mixer.yaml)
    chip: 0
    channels: [0, 1, 2, 3]
    create_dirs: false        # the mixer creates it
