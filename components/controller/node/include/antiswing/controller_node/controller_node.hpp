#pragma once
/// The controller process's adapter (antiswing-controller, docs/controller_node.md): wires
/// vehicle/state, setpoint, safety/status and actuators/allocation to a controller core
/// (antiswing::control, components/controller/core) through the flight rules
/// (control::FlightRules, the same folder) and publishes control/wrench, control/status and
/// the component/status heartbeat. No clock: the loop time t_ns comes in as the argument of
/// step(); the control dt comes from the states' timestamp_sample.
///
/// Per step(t_ns):
///   1. safety/status -> FlightRules mode (TRACK, FAILSAFE, KILL; the core is reset on
///      entering KILL); setpoint (non-finite: rejected, counted, the previous one kept);
///      actuators/allocation -> the per-axis saturation feedback of the core (anti-windup).
///   2. The newest vehicle/state goes through FlightRules::on_state (duplicate, non-finite,
///      invalid, implausible, stamp far from t_ns, out of order, too soon, else accepted with
///      dt in [min_dt_s, max_dt_s]); a rejected one is counted, logged at most every
///      log_period_s, and never reaches the core.
///   3. An accepted state steps the core (not in KILL) with the rules' set-point. The output
///      is checked: a non-finite or absurd wrench, or a non-finite status, is not published,
///      counted in rejected_outputs, and the core is reset.
///   4. KILL: a zero wrench every tick (controller_id "kill").
///   5. Stale (FlightRules::update): no wrench, health DEGRADED, one count per episode.
///   6. Heartbeat.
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
#include "antiswing/control/flight_rules.hpp"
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
  double rate_hz = control::kProductRateHz;         ///< loop rate, Hz
  double state_timeout_s = 0.1;                     ///< no accepted vehicle/state for this long = stale, s
  double min_dt_s = 0.0005;                         ///< states closer than this to the last accepted are skipped, s
  double max_dt_s = 0.02;                           ///< upper clamp of the control dt, s
  double max_future_s = 0.05;                       ///< timestamp_sample further ahead of the node clock: rejected, s
  double max_age_s = 0.5;                           ///< timestamp_sample further behind the node clock: rejected, s
  double failsafe_descent_rate = 0.3;               ///< FAILSAFE set-point ramp in z, m/s
  double failsafe_landing_height = 0.1;             ///< FAILSAFE ramp ends at this z (world, up), m
  std::array<double, 3> hover_p_WB{0.0, 0.0, 1.0};  ///< set-point until one arrives, m (W)
  double hover_psi = 0.0;                           ///< yaw set-point until one arrives, rad
  bool use_allocation_status = true;                ///< anti-windup from actuators/allocation (per axis)
  /// The core is reset before every update unless actuators/status says ARMED: its integrators
  /// and adaptive gains start from their initial values at arming instead of having integrated
  /// the errors of a vehicle on the ground (or of the mixer's own failsafe descent).
  bool rest_until_armed = true;
  control::StateLimits plausibility;  ///< the gate on vehicle/state
  double max_thrust_n = 200.0;        ///< |u1| of the law's output above this: not published, N
  double max_torque_nm = 20.0;        ///< |tau_i| of the law's output above this: not published, N m
  double status_period_s = 1.0;       ///< component/status period, s
  double log_period_s = 1.0;          ///< at most one rejection warning per period, s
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

/// What both runners construct a ControllerNode from (the process main and the lockstep
/// runner, components/launch/lockstep): the node config, the resolved gains file, its gains.
struct ControllerSetup {
  ControllerNodeConfig cfg;
  std::string gains_file;  ///< resolved path
  control::ControllerConfig gains;
};
/// Loads `config_file` (empty: the defaults) and the gains file it names (resolve_controller_file
/// against `repo_root`), checked as the process checks them. Throws config::ConfigError.
ControllerSetup load_controller_setup(const std::string& config_file, const std::string& repo_root);

/// Flight mode the node is in (from safety/status, control::FlightRules).
using Mode = control::FlightMode;

/// The flight-rule parameters of a node config.
control::FlightRulesParams flight_rules_params(const ControllerNodeConfig& cfg);

/// Counters of the node.
struct ControllerNodeStats {
  std::uint64_t states_received = 0;     ///< vehicle/state samples taken
  std::uint64_t states_accepted = 0;     ///< states given to the core
  std::uint64_t duplicates = 0;          ///< repeated timestamp_sample, ignored
  std::uint64_t rejected_states = 0;     ///< non-finite, invalid, implausible, badly stamped or out-of-order
  std::uint64_t implausible_states = 0;  ///< of which outside the plausibility gate
  std::uint64_t stamp_rejections = 0;    ///< of which stamped too far from the node clock
  std::uint64_t too_soon = 0;            ///< closer than min_dt_s to the last accepted, skipped
  std::uint64_t rejected_outputs = 0;    ///< wrenches or statuses not published (non-finite or absurd)
  std::uint64_t rejected_setpoints = 0;  ///< non-finite set-points
  std::uint64_t core_rejections = 0;     ///< updates the core refused
  std::uint64_t stale_episodes = 0;      ///< times the state went stale
  std::uint64_t wrenches = 0;            ///< control/wrench samples published
  std::uint64_t dt_clamped = 0;          ///< dt limited to max_dt_s
  std::uint64_t rested_updates = 0;      ///< updates from a reset core (rest_until_armed, mixer not ARMED)
  /// What rejected_inputs of control/status and component/status reports.
  [[nodiscard]] std::uint64_t rejected_inputs() const {
    return rejected_states + rejected_setpoints + core_rejections + stale_episodes + rejected_outputs;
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

  [[nodiscard]] Mode mode() const { return rules_.mode(); }
  [[nodiscard]] bool stale() const { return rules_.stale(); }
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
  void publish_kill(std::int64_t t_ns);
  void publish_status(std::int64_t t_ns, std::uint64_t timestamp_sample);

  ControllerNodeConfig cfg_;
  std::unique_ptr<control::Controller> controller_;
  control::FlightRules rules_;
  bus::Subscriber<msg::VehicleState> state_sub_;
  bus::Subscriber<msg::Setpoint> setpoint_sub_;
  bus::Subscriber<msg::SafetyStatus> safety_sub_;
  bus::Subscriber<msg::AllocationStatus> allocation_sub_;
  bus::Subscriber<msg::MixerStatus> mixer_sub_;
  bus::Publisher<msg::ControlWrench> wrench_pub_;
  bus::Publisher<msg::ControllerStatus> status_pub_;
  runtime::Heartbeat heartbeat_;

  Setpoint setpoint_;  // tracked set-point (hover default, then the topic)
  Setpoint core_sp_;   // what the core got last
  control::SaturationFeedback sat_;
  bool mixer_armed_ = false;   // the last actuators/status said ARMED
  std::int64_t sat_t_ns_ = 0;  // ns, when the allocation status arrived
  std::optional<std::int64_t> last_reject_t_ns_;
  std::optional<std::int64_t> last_log_t_ns_;
  std::uint64_t suppressed_logs_ = 0;
  double last_dt_ = 0.0;     // s
  std::int64_t now_ns_ = 0;  // ns, time of the current / last step
  ControllerNodeStats stats_;
};

}  // namespace antiswing::controller_node
