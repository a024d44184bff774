# The real vehicle: the same components as sim.yaml, with the three hardware-facing ones
# reading hardware (config/hw/*.yaml) and the IMU reader in place of the simulator.
# Not flown yet (no vehicle here); its configs are config/hw/*.yaml.
# docs/graph.md explains every key; `antiswing launch deploy/graphs/sim.yaml --dry-run`
# prints the plan.
name: vehicle
description: "the real vehicle: OptiTrack over NatNet, the cable pot over evdev, the IMU over IIO, ESCs over sysfs PWM"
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
    config: config/hw/mixer.yaml
    after: [safety_monitor]
    restart: {policy: stop_graph}
    realtime: {scheduler: fifo, priority: 60, lock_memory: true}
  - name: imu
    kind: imu
    binary: antiswing-imu
    config: config/hw/imu.yaml
    after: [mixer]
    realtime: {scheduler: fifo, priority: 57, lock_memory: true}
  - name: mocap_bridge
    kind: mocap_bridge
    binary: antiswing-mocap-bridge
    config: config/hw/mocap_bridge.yaml
    after: [mixer]
  - name: swing_sensor
    kind: swing_sensor
    binary: antiswing-swing-sensor
    config: config/hw/swing_sensor.yaml
    after: [mixer]
  - name: estimator
    kind: estimator
    binary: antiswing-estimator
    config: config/estimator.yaml
    after: [mocap_bridge, swing_sensor, imu]
    realtime: {scheduler: fifo, priority: 55, lock_memory: true}
  - name: controller
    kind: controller
    binary: antiswing-controller
    config: config/controller_node.yaml
    after: [estimator]
    realtime: {scheduler: fifo, priority: 58, lock_memory: true}
