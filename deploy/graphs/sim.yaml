# The simulated flight: antiswing-simulator stands in for the vehicle and the motion-capture
# room (NatNet over loopback UDP, IMU and raw pot samples on DDS, rotor commands from DDS).
# docs/graph.md explains every key; `antiswing launch deploy/graphs/sim.yaml --dry-run`
# prints the plan.
name: sim
description: simulator + the six components of the flight stack, all on loopback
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
    config: config/mixer.yaml
    after: [safety_monitor]
    restart: {policy: stop_graph}
    realtime: {scheduler: fifo, priority: 60, lock_memory: true}
  - name: simulator
    kind: simulator
    binary: antiswing-simulator
    config: config/simulator.yaml
    after: [mixer]
    restart: {policy: stop_graph}
  - name: mocap_bridge
    kind: mocap_bridge
    binary: antiswing-mocap-bridge
    config: config/mocap_bridge.yaml
    after: [simulator]
  - name: swing_sensor
    kind: swing_sensor
    binary: antiswing-swing-sensor
    config: config/swing_sensor_sim.yaml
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
