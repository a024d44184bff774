#pragma once
/// The lockstep runner (docs/graph.md, "Lockstep"): every component of a graph file composed
/// in one process, on the in-memory bus (bus::MemoryBus), stepped on a manual clock in
/// simulated time. The same node classes as the processes, constructed from the same config
/// files by the same functions the process mains call (load_*_setup / load_*_config); the
/// hardware ports get their in-memory twins: the simulator's NatNet server and the mocap
/// bridge exchange the same NatNet bytes through a udp::MemoryNetwork, the pot's evdev
/// stream is an evdev::MemoryEventStream fed by the simulator, the mixer's PWM output is a
/// pwm::MemoryPwm the simulator can read back.
///
///   GraphSetup setup = load_graph_setup(root, "deploy/graphs/sim.yaml");  // files -> configs
///   setup.simulator->scenario.seed = 7;                                    // in-memory overrides
///   LockstepGraph g(setup, {.setpoint = setup.simulator->scenario.target()});
///   while (!g.simulator()->simulation().done()) g.step();
///
/// Scheduling: each node at its config's rate_hz, tick k at t_start + round(k * 1e9 / rate_hz)
/// ns; at one instant the nodes due are stepped in start order (launch::start_order), then the
/// operator. Delivery: MemoryBus (a sample is visible at the subscriber's next tick, plus the
/// graph file's `latencies`). No thread, no clock, no randomness but the seeded simulator:
/// the same setup gives the same flight, bit for bit.
///
/// The operator plays the user: it publishes the set-point (if given) at its rate and sends
/// ARM on command/arming once safety/status says NOMINAL, retrying until the mixer reports
/// ARMED, once per run.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "antiswing/bus/memory_bus.hpp"
#include "antiswing/controller_node/controller_node.hpp"
#include "antiswing/estimator_node/estimator_node.hpp"
#include "antiswing/launch/graph.hpp"
#include "antiswing/mixer_node/mixer_node.hpp"
#include "antiswing/mocap_bridge_node/mocap_bridge_node.hpp"
#include "antiswing/safety_monitor/safety_monitor_node.hpp"
#include "antiswing/swing_node/swing_sensor_node.hpp"
#include "simulator_node.hpp"

namespace antiswing::lockstep {

/// Every component of a graph, loaded and checked from its config file as its process loads
/// it. One component per kind at most; kinds without an in-memory twin (imu: IIO,
/// heartbeat) are refused at load.
struct GraphSetup {
  launch::GraphSpec graph;
  std::string file;                ///< the graph file, for messages
  std::vector<std::size_t> order;  ///< step order: launch::start_order
  std::optional<sim::SimulatorSetup> simulator;
  std::optional<mocap_bridge_node::MocapBridgeConfig> mocap_bridge;
  std::optional<swing_node::SwingSensorNodeConfig> swing_sensor;
  std::optional<estimator_node::EstimatorNodeConfig> estimator;
  std::optional<controller_node::ControllerSetup> controller;
  std::optional<mixer_node::MixerSetup> mixer;
  std::optional<safety_monitor::SafetyMonitorConfig> safety_monitor;
};

/// Loads and checks `graph_file` (relative to `root`) and every component's config file
/// (relative to `root`, as the launcher passes them). Throws config::ConfigError (one line)
/// on a bad file, std::invalid_argument for a kind the lockstep runner cannot compose.
GraphSetup load_graph_setup(const std::filesystem::path& root, const std::string& graph_file);

/// The operator of a lockstep run.
struct OperatorOptions {
  bool arm = true;                   ///< send ARM once the monitor says NOMINAL
  std::optional<Setpoint> setpoint;  ///< published on `setpoint` every tick (nullopt: none)
  double rate_hz = 20.0;             ///< operator tick rate, Hz
  double arm_retry_s = 0.5;          ///< ARM repeated this often until the mixer is ARMED, s
};

class LockstepGraph {
 public:
  /// Constructs every node of `setup` on a fresh MemoryBus; the first tick is at t_start_ns.
  /// @throws std::invalid_argument (from a node) on an inconsistent config.
  explicit LockstepGraph(const GraphSetup& setup, const OperatorOptions& op = {}, std::int64_t t_start_ns = kStartNs);
  ~LockstepGraph();
  LockstepGraph(const LockstepGraph&) = delete;
  LockstepGraph& operator=(const LockstepGraph&) = delete;

  /// The default first tick, ns: 1 s, so that no stamp of the run is 0.
  static constexpr std::int64_t kStartNs = 1'000'000'000;

  /// Steps every node due at the next instant (in order) and returns that instant, ns.
  std::int64_t step();
  /// Steps until the next instant would be after t_ns.
  void run_until(std::int64_t t_ns);
  /// The instant of the last step, ns (t_start before the first).
  [[nodiscard]] std::int64_t now() const { return now_ns_; }

  /// Takes a component out of the schedule from now on: the fault of a process that died
  /// (kill -9). Throws std::invalid_argument for an unknown name.
  void stop_component(const std::string& name);

  [[nodiscard]] bus::MemoryBus& bus() { return *bus_; }
  /// The nodes (nullptr when the graph has none of that kind).
  [[nodiscard]] sim::SimulatorNode* simulator() { return simulator_.get(); }
  [[nodiscard]] mocap_bridge_node::MocapBridgeNode* mocap_bridge() { return mocap_bridge_.get(); }
  [[nodiscard]] swing_node::SwingSensorNode* swing_sensor() { return swing_sensor_.get(); }
  [[nodiscard]] estimator_node::EstimatorNode* estimator() { return estimator_.get(); }
  [[nodiscard]] controller_node::ControllerNode* controller() { return controller_.get(); }
  [[nodiscard]] mixer_node::MixerNode* mixer() { return mixer_.get(); }
  [[nodiscard]] safety_monitor::SafetyMonitorNode* safety_monitor() { return safety_monitor_.get(); }

  /// When the mixer first reported ARMED, ns (nullopt: not yet).
  [[nodiscard]] std::optional<std::int64_t> armed_at() const { return armed_at_ns_; }
  /// The last safety/status state the operator saw (msg::SAFETY_*; nullopt: none yet).
  [[nodiscard]] std::optional<std::uint8_t> safety_state() const { return safety_state_; }
  /// The last actuators/status state the operator saw (msg::MIXER_*; nullopt: none yet).
  [[nodiscard]] std::optional<std::uint8_t> mixer_state() const { return mixer_state_; }
  /// Why the mixer left ARMED for FAILSAFE or KILLED after arming, the first time: the mixer's
  /// transition reason and the monitor's reason of that moment ("" while it has not happened).
  [[nodiscard]] const std::string& failsafe_reason() const { return failsafe_reason_; }

 private:
  struct Entry;
  struct Ports;
  void add_entry(const std::string& name, double rate_hz,
                 std::function<void(std::int64_t, const runtime::LoopStats&)> f);
  void operator_step(std::int64_t t_ns);

  std::unique_ptr<bus::MemoryBus> bus_;
  std::unique_ptr<Ports> ports_;
  std::unique_ptr<sim::SimulatorNode> simulator_;
  std::unique_ptr<mocap_bridge_node::MocapBridgeNode> mocap_bridge_;
  std::unique_ptr<swing_node::SwingSensorNode> swing_sensor_;
  std::unique_ptr<estimator_node::EstimatorNode> estimator_;
  std::unique_ptr<controller_node::ControllerNode> controller_;
  std::unique_ptr<mixer_node::MixerNode> mixer_;
  std::unique_ptr<safety_monitor::SafetyMonitorNode> safety_monitor_;
  std::vector<Entry> entries_;
  OperatorOptions op_;
  std::int64_t t_start_ns_;
  std::int64_t now_ns_;
  // operator
  std::unique_ptr<bus::Subscriber<msg::SafetyStatus>> safety_sub_;
  std::unique_ptr<bus::Subscriber<msg::MixerStatus>> mixer_sub_;
  std::unique_ptr<bus::Publisher<msg::ArmingCommand>> arming_pub_;
  std::unique_ptr<bus::Publisher<msg::Setpoint>> setpoint_pub_;
  std::optional<std::uint8_t> safety_state_, mixer_state_;
  std::string failsafe_reason_;
  std::string safety_alarm_;  ///< reason of the last safety/status at FAILSAFE or KILL the operator saw
  std::optional<std::int64_t> armed_at_ns_, last_arm_ns_;
  std::uint32_t command_id_ = 0;
};

}  // namespace antiswing::lockstep
