#pragma once
/// The controller process's adapter (antiswing-controller, docs/controller_node.md): wires
/// vehicle/state, setpoint, safety/status and actuators/motors to a controller core
/// (antiswing::control, components/controller/core) and publishes control/wrench,
/// control/status and the component/status heartbeat. No clock: the loop time t_ns comes in
/// as the argument of step(); the control dt comes from the states' timestamp_sample.
///
/// Per step(t_ns):
///   1. safety/status, setpoint, actuators/motors are polled; a non-finite set-point is
///      rejected (counted) and the previous one kept; until one arrives the configured hover
///      set-point is tracked.
///   2. A vehicle/state whose timestamp_sample is newer than the last accepted one is used
///      once: dt = clamp((ts - ts_prev) * 1e-9, 0, max_dt_s) s (first state: dt = 1/rate_hz,
///      clamped too). A repeated timestamp_sample is ignored (not re-used, not counted); an
///      older one, valid = false, or any NaN/inf in q, qd is rejected: nothing is published
///      for it, rejected_inputs counts it, a warning is logged at most every log_period_s.
///   3. Mode from safety/status (NOMINAL before the first one):
///      NOMINAL, WARNING: track the set-point.
///      FAILSAFE: x, y, psi latched from the first accepted state in FAILSAFE; z set-point
///        z_sp = max(z_land, z0 - v_d (ts - ts0)), z0 the latched z (never above z0, so a
///        vehicle below z_land is not lifted); held at z_land when reached.
///      KILL: every tick publishes u1 = 0, tau_B = 0 (timestamp_sample = t_ns, controller_id
///        "kill"), whatever the state; the core is reset on entry so nothing wound up during
///        the kill is reused. The mixer obeys safety/status as well.
///   4. Stale state: no accepted state for state_timeout_s (t_ns based, after the first one,
///      or since the node started): no new wrench (there is nothing to close the loop on; the
///      safety monitor sees vehicle/state stale and decides FAILSAFE/KILL), health DEGRADED,
///      each stale episode counted once in rejected_inputs and stale_episodes. The first fresh
///      state ends the episode; its dt is clamped to max_dt_s.
///   5. Heartbeat at status_period_s with rejected_inputs, health DEGRADED while stale or
///      within state_timeout_s after a rejection, OK otherwise.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "antiswing/bus/bus.hpp"
#include "antiswing/config/schema.hpp"
#include "antiswing/control/controller.hpp"
#include "antiswing/control/factory.hpp"
#include "antiswing/runtime/heartbeat.hpp"
#include "antiswing/runtime/loop.hpp"

namespace antiswing::controller_node {

/// The controller settings the node accepts (config/controller/<name>.yaml of the core).
const std::vector<std::string>& controller_names();

/// config/controller_node.yaml.
struct ControllerNodeConfig {
  std::string controller = "anti_swing";  ///< setting name, one of controller_names()
  /// Gains file (ControllerConfig). Relative: to the node config file's directory, then to the
  /// repository root the runtime uses (see resolve_controller_file()).
  std::string controller_file = "config/controller/anti_swing.yaml";
  double rate_hz = control::kProductRateHz;  ///< loop rate, Hz
  double state_timeout_s = 0.1;           ///< no accepted vehicle/state for this long = stale, s
  double max_dt_s = 0.02;                 ///< upper clamp of the control dt, s
  double failsafe_descent_rate = 0.3;     ///< FAILSAFE set-point ramp in z, m/s
  double failsafe_landing_height = 0.1;   ///< FAILSAFE ramp ends at this z (world, up), m
  std::array<double, 3> hover_p_WB{0.0, 0.0, 1.0};  ///< set-point until one arrives, m (W)
  double hover_psi = 0.0;                 ///< yaw set-point until one arrives, rad
  bool use_motor_saturation = true;       ///< anti-windup from actuators/motors.saturated
  double status_period_s = 1.0;           ///< component/status period, s
  double log_period_s = 1.0;              ///< at most one rejection warning per period, s
};
void visit_config(config::Visitor& v, ControllerNodeConfig& c);

/// The law of a setting name (one of controller_names(); decided at load, from one table).
/// @throws std::invalid_argument for a name not in controller_names().
control::ControllerType law_of(const std::string& controller);

/// Where the gains file is: absolute as is; relative: <dir of node_config_file>/file if it
/// exists, else <repo_root>/file. Throws config::ConfigError (key 'controller_file', the
/// candidates tried) if neither exists. `node_config_file` may be empty (defaults in use).
std::string resolve_controller_file(const std::string& file, const std::string& node_config_file,
                                    const std::string& repo_root);

/// Loads and checks the gains file: its `type` must be the law of cfg.controller.
/// Throws config::ConfigError.
control::ControllerConfig load_gains(const ControllerNodeConfig& cfg, const std::string& resolved_file);

/// Flight mode the node is in (from safety/status).
enum class Mode : std::uint8_t { kTrack = 0, kFailsafe = 1, kKill = 2 };

/// Counters of the node.
struct ControllerNodeStats {
  std::uint64_t states_received = 0;   ///< vehicle/state samples taken
  std::uint64_t states_accepted = 0;   ///< states given to the core
  std::uint64_t duplicates = 0;        ///< repeated timestamp_sample, ignored
  std::uint64_t rejected_states = 0;   ///< invalid, non-finite or out-of-order states
  std::uint64_t rejected_setpoints = 0;  ///< non-finite set-points
  std::uint64_t core_rejections = 0;   ///< updates the core refused
  std::uint64_t stale_episodes = 0;    ///< times the state went stale
  std::uint64_t wrenches = 0;          ///< control/wrench samples published
  std::uint64_t dt_clamped = 0;        ///< dt limited to max_dt_s
  /// What rejected_inputs of control/status and component/status reports.
  [[nodiscard]] std::uint64_t rejected_inputs() const {
    return rejected_states + rejected_setpoints + core_rejections + stale_episodes;
  }
};

class ControllerNode {
 public:
  /// Creates the controller cfg.controller from `gains` and the node's publishers/subscribers.
  /// @throws std::invalid_argument on invalid gains (from the core).
  ControllerNode(bus::Bus& bus, const ControllerNodeConfig& cfg, const control::ControllerConfig& gains);
  /// Same with a given core (tests substitute a recording controller). `controller` != nullptr.
  ControllerNode(bus::Bus& bus, const ControllerNodeConfig& cfg, std::unique_ptr<control::Controller> controller);

  /// One loop tick at time t_ns (ns, the node's clock); `loop` feeds the heartbeat.
  void step(std::int64_t t_ns, const runtime::LoopStats& loop = {});
  /// Publishes the last heartbeat (HEALTH_STOPPING) and flushes it.
  void stop(std::int64_t t_ns, const runtime::LoopStats& loop = {});

  [[nodiscard]] Mode mode() const { return mode_; }
  [[nodiscard]] bool stale() const { return stale_; }
  [[nodiscard]] runtime::Health health() const;
  [[nodiscard]] const ControllerNodeStats& stats() const { return stats_; }
  /// The set-point given to the core at the last accepted state.
  [[nodiscard]] const Setpoint& last_core_setpoint() const { return core_sp_; }
  /// The dt given to the core at the last accepted state, s.
  [[nodiscard]] double last_dt() const { return last_dt_; }
  [[nodiscard]] const control::Controller& controller() const { return *controller_; }

 private:
  void poll_inputs(std::int64_t t_ns);
  void handle_state(std::int64_t t_ns, const msg::VehicleState& s);
  void reject(std::int64_t t_ns, const char* what, std::uint64_t timestamp_sample);
  Setpoint setpoint_for(const State8& x, std::uint64_t ts);
  void publish_kill(std::int64_t t_ns);
  void publish_status(std::int64_t t_ns, std::uint64_t timestamp_sample);
  void set_mode(Mode m);

  ControllerNodeConfig cfg_;
  std::unique_ptr<control::Controller> controller_;
  bus::Subscriber<msg::VehicleState> state_sub_;
  bus::Subscriber<msg::Setpoint> setpoint_sub_;
  bus::Subscriber<msg::SafetyStatus> safety_sub_;
  bus::Subscriber<msg::MotorCommand> motors_sub_;
  bus::Publisher<msg::ControlWrench> wrench_pub_;
  bus::Publisher<msg::ControllerStatus> status_pub_;
  runtime::Heartbeat heartbeat_;

  Mode mode_ = Mode::kTrack;
  Setpoint setpoint_;                      // tracked set-point (hover default, then the topic)
  Setpoint core_sp_;                       // what the core got last
  bool failsafe_latched_ = false;
  Setpoint failsafe_hold_;                 // x, y, psi and z0 latched at FAILSAFE entry
  std::uint64_t failsafe_ts0_ = 0;         // ns, timestamp_sample of the latching state
  control::SaturationFeedback sat_;
  std::int64_t sat_t_ns_ = 0;              // ns, when the saturation report arrived
  bool have_state_ = false;
  std::uint64_t last_ts_ = 0;              // ns, timestamp_sample of the last accepted state
  std::int64_t last_accept_t_ns_ = 0;      // ns, node time of the last accepted state
  std::optional<std::int64_t> start_t_ns_; // ns, first step
  bool stale_ = false;
  std::optional<std::int64_t> last_reject_t_ns_;
  std::optional<std::int64_t> last_log_t_ns_;
  std::uint64_t suppressed_logs_ = 0;
  double last_dt_ = 0.0;                   // s
  std::int64_t now_ns_ = 0;                // ns, time of the current / last step
  ControllerNodeStats stats_;
};

}  // namespace antiswing::controller_node
