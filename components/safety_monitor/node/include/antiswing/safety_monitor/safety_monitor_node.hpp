#pragma once
/// The safety monitor process's logic (antiswing-safety-monitor, docs/safety.md), free of any
/// middleware: it reads what arrived through MonitorPorts (a Cyclone DDS adapter in the
/// process, cyclone_ports.hpp; a test fills the inputs itself), feeds the rules engine
/// (antiswing::safety, components/safety_monitor/core) and publishes the decision.
///
/// Per step(tick_ns):
///   1. ports.read(): every sample of every watched topic since the last step, and each
///      reader's DDS statuses (deadline missed, alive writers).
///   2. Reader statuses, then samples, go to the engine at t; update(t) decides. t is tick_ns,
///      or, with a clock, the clock's time after the read (never earlier than tick_ns): a decision
///      is never stamped before an input it is based on arrived, so a reader of several
///      processes' stamps (the flight report, a recording) sees the monitor's reaction after
///      its cause even when the tick was preempted between its start and the read.
///   3. safety/status is published on every transition (logged: warn for WARNING/NOMINAL,
///      error for FAILSAFE/KILL, with the reason) and at least every publish_period_s.
///   4. The mixer's state (actuators/status) is logged when it changes (context for the log;
///      armed_only rules use it through the engine).
///   5. component/status heartbeat ("safety_monitor") every status_period_s; rejected_inputs =
///      non-finite samples counted.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "antiswing/config/schema.hpp"
#include "antiswing/runtime/clock.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/safety/rules_engine.hpp"

namespace antiswing::safety_monitor {

/// config/safety_monitor.yaml: the loop and publication keys, then every rule's section.
struct SafetyMonitorConfig {
  double rate_hz = 100.0;          ///< loop rate, Hz
  double publish_period_s = 0.02;  ///< safety/status at least this often, s
  double status_period_s = 1.0;    ///< component/status heartbeat period, s
  safety::SafetyConfig rules{};    ///< thresholds and severities
};
void visit_config(config::Visitor& v, SafetyMonitorConfig& c);

/// Loads `config_file` (empty: the defaults) with safety::check: what both runners (the process
/// main and the lockstep runner) construct a SafetyMonitorNode from. Throws config::ConfigError.
SafetyMonitorConfig load_safety_monitor_config(const std::string& config_file);

/// Everything that arrived since the last step (the node clears it before each read).
struct MonitorInputs {
  std::vector<safety::StateSample> states;            ///< vehicle/state
  std::vector<safety::SwingSample> swings;            ///< payload/swing
  std::vector<safety::PoseSample> poses;              ///< mocap/pose
  std::vector<safety::SetpointSample> setpoints;      ///< setpoint
  std::vector<safety::AllocationSample> allocations;  ///< actuators/allocation
  std::vector<safety::HeartbeatSample> heartbeats;    ///< component/status
  std::vector<safety::MixerSample> mixers;            ///< actuators/status
  /// sensors/imu, control/wrench, actuators/motors.
  std::vector<std::pair<safety::WatchedTopic, safety::GenericSample>> generic;
  /// DDS statuses per topic (index: WatchedTopic); nullopt when the port has none.
  std::array<std::optional<safety::ReaderStatus>, safety::kTopicCount> readers{};
  void clear();
};

/// The monitor's own heartbeat (component/status).
struct MonitorHeartbeat {
  std::int64_t t_ns = 0;  ///< ns
  runtime::LoopStats loop{};
  double rate_hz = 0.0;               ///< Hz
  std::uint8_t health = 0;            ///< msg::HEALTH_* (0 OK, 3 STOPPING)
  std::uint64_t rejected_inputs = 0;  ///< non-finite samples counted
};

/// What the node reads from and writes to.
class MonitorPorts {
 public:
  virtual ~MonitorPorts() = default;
  /// Appends every input that arrived since the last call to `in` (already cleared).
  virtual void read(MonitorInputs& in) = 0;
  /// Publishes the decision on safety/status (timestamp_sample = timestamp = t_ns).
  virtual void publish(std::int64_t t_ns, const safety::Decision& d) = 0;
  /// Publishes the monitor's component/status; `last` = it is the final one (flush).
  virtual void heartbeat(const MonitorHeartbeat& hb, bool last) = 0;
};

class SafetyMonitorNode {
 public:
  /// Throws std::invalid_argument on an inconsistent rules config. `clock` (the process's wall
  /// clock; nullptr in lockstep, where time moves only between steps): read after the inputs
  /// to stamp the decision (step, 2.).
  SafetyMonitorNode(MonitorPorts& ports, const SafetyMonitorConfig& cfg, runtime::Clock* clock = nullptr);

  /// One loop tick, due at tick_ns (ns, the node's clock); `loop` feeds the heartbeat.
  void step(std::int64_t tick_ns, const runtime::LoopStats& loop = {});
  /// Publishes the final heartbeat (HEALTH_STOPPING); the mixer then sees the monitor fall silent.
  void stop(std::int64_t t_ns, const runtime::LoopStats& loop = {});

  [[nodiscard]] const safety::RulesEngine& engine() const { return engine_; }
  [[nodiscard]] const safety::Decision& decision() const { return decision_; }
  /// safety/status samples published.
  [[nodiscard]] std::uint64_t published() const { return published_; }

 private:
  void feed(std::int64_t t_ns);
  void publish(std::int64_t t_ns);

  MonitorPorts& ports_;
  SafetyMonitorConfig cfg_;
  runtime::Clock* clock_;
  safety::RulesEngine engine_;
  MonitorInputs inputs_;
  safety::Decision decision_;
  std::uint64_t published_ = 0;
  std::optional<std::int64_t> last_publish_ns_;
  std::optional<std::int64_t> last_heartbeat_ns_;
  std::optional<std::uint8_t> mixer_state_;
};

}  // namespace antiswing::safety_monitor
