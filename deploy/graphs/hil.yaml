# Hardware in the loop, emulated: the components of vehicle.yaml with their hardware paths
# pointed at what antiswing-simulator emulates (config/hil/*.yaml): NatNet served on loopback,
# the pot as an input_event stream into a FIFO, rotor PWM into a sysfs-shaped directory that
# the simulator reads back. The simulator publishes sensors/imu itself (it emulates no IIO
# device), so the IMU reader of vehicle.yaml is not started here.
# Configs: config/hil/*.yaml; the FIFO and the PWM directory are on tmpfs (/dev/shm/antiswing-hil).
# Flown end to end by LaunchFlight.HilGraphFliesHoverPushWindWithAntiSwingLikeTheComposedGraph
# (docs/tools.md, "The hil flight").
# docs/graph.md explains every key; `antiswing launch deploy/graphs/sim.yaml --dry-run`
# prints the plan.
name: hil
description: the vehicle graph against the simulator in hardware-emulation mode (NatNet server on loopback, evdev into a FIFO, PWM read back from a sysfs-shaped directory)
components:
  - name: safety_monitor
    kind: safety_monitor
    binary: antiswing-safety-monitor
    config: config/safety_monitor.yaml
    vendor: cyclone
    restart: {policy: stop_graph}
  - name: mixer
    kind: mixer
    binary: antiswing-mixer
    config: config/hil/mixer.yaml
    after: [safety_monitor]
    restart: {policy: stop_graph}
    realtime: {scheduler: fifo, priority: 60, lock_memory: true}
  - name: simulator
    kind: simulator
    binary: antiswing-simulator
    config: config/hil/simulator.yaml
    after: [mixer]
    restart: {policy: stop_graph}
  - name: mocap_bridge
    kind: mocap_bridge
    binary: antiswing-mocap-bridge
    config: config/hil/mocap_bridge.yaml
    after: [simulator]
  - name: swing_sensor
    kind: swing_sensor
    binary: antiswing-swing-sensor
    config: config/hil/swing_sensor.yaml
    after: [simulator]
  - name: estimator
    kind: estimator
    binary: antiswing-estimator
    config: config/estimator.yaml
    after: [mocap_bridge, swing_sensor]
    realtime: {scheduler: fifo, priority: 55, lock_memory: true}
  - name: controller
    kind: controller
    binary: antiswing-controller
    config: config/controller_node.yaml
    after: [estimator]
    realtime: {scheduler: fifo, priority: 58, lock_memory: true}
