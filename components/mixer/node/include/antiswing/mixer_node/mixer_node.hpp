#pragma once
/// The mixer process's adapter (antiswing-mixer, docs/mixer.md): control/wrench, safety/status
/// and command/arming in; actuators/motors, actuators/allocation, actuators/status and the
/// component/status heartbeat out; optionally the ESC pulses on a PWM port. Around the cores
/// of components/mixer/core: Mixer (allocation), ArmingStateMachine, DescentProfile.
/// No clock, thread or device of its own: time is the argument of step(), the PWM port is
/// handed in (sysfs in the process, MemoryPwm in tests).
///
/// Per step(t_ns):
///   1. safety/status and command/arming samples go to the arming state machine, oldest
///      first; every transition and refusal is logged and published on actuators/status.
///   2. control/wrench: a sample with NaN/inf or |u1| > max_thrust_n or |tau_i| > max_torque_nm
///      is rejected (counted, never mixed, does not count as fresh); a valid one is the
///      wrench to mix and refreshes the command timeout.
///   3. Timeouts (command, monitor) are checked.
///   4. Output by state: ARMED mixes the last valid wrench; FAILSAFE mixes the descent profile's
///      u1 with the torques of a fresh wrench (zero without one) and disarms when the profile
///      ends; DISARMED and KILLED stop the rotors (armed = false, omega = 0, PWM disarmed pulse).
///      actuators/motors every tick; actuators/allocation for every mix.
///   5. actuators/status every status_period_s too; heartbeat.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "antiswing/bus/bus.hpp"
#include "antiswing/config/schema.hpp"
#include "antiswing/mixer/arming.hpp"
#include "antiswing/mixer/mixer.hpp"
#include "antiswing/pwm/esc_curve.hpp"
#include "antiswing/pwm/pwm_port.hpp"
#include "antiswing/pwm/sysfs_pwm.hpp"
#include "antiswing/runtime/heartbeat.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/vehicle/vehicle_params.hpp"

namespace antiswing::mixer_node {

/// config/mixer.yaml.
struct MixerNodeConfig {
  /// Vehicle file (rotor geometry, limits, masses, ESC curve). Relative: to this config file's
  /// directory, then to the repository root.
  std::string vehicle_file = "config/vehicle/q450.yaml";
  double rate_hz = 250.0;                  ///< loop rate, Hz
  double command_timeout_s = 0.1;          ///< ARMED without a valid control/wrench this long -> FAILSAFE, s
  double monitor_timeout_s = 0.5;          ///< ARMED without safety/status this long -> FAILSAFE, s
  bool require_safety_monitor = true;      ///< arming needs a fresh safety/status; its silence is FAILSAFE
  bool arm_on_warning = false;             ///< safety WARNING allows arming
  double failsafe_thrust_fraction = 0.95;  ///< FAILSAFE hold thrust / hover thrust, 1
  double failsafe_hold_s = 2.0;            ///< FAILSAFE: time at the hold thrust, s
  double failsafe_ramp_s = 1.0;            ///< FAILSAFE: linear ramp to zero, then stop, s
  double max_thrust_n = 100.0;             ///< |u1| above this: implausible wrench, rejected, N
  double max_torque_nm = 10.0;             ///< |tau_i| above this: implausible wrench, rejected, N m
  std::string output = "dds";              ///< dds | pwm | both
  double pwm_period_us = 2500.0;           ///< PWM period (400 Hz), us
  pwm::SysfsPwmConfig pwm;                 ///< where the ESC channels are
  double status_period_s = 1.0;            ///< actuators/status and component/status period, s
  double log_period_s = 1.0;               ///< at most one rejected-wrench warning per period, s
};
void visit_config(config::Visitor& v, MixerNodeConfig& c);

/// What the mixer needs of the vehicle file.
struct MixerVehicle {
  mixer::MixerParams mixer;      ///< geometry and rotor limits
  double hover_thrust_n = 16.7;  ///< (M_q + m_L) g, N
  pwm::EscCurve esc;             ///< thrust-to-pulse curve
};

/// Where the vehicle file is (absolute as is; relative: next to `node_config_file`, then
/// under `repo_root`). Throws config::ConfigError (key 'vehicle_file').
std::string resolve_vehicle_file(const std::string& file, const std::string& node_config_file,
                                 const std::string& repo_root);
/// Loads the vehicle file (vehicle::VehicleParams schema, components/common/vehicle) and checks it. Throws config::ConfigError.
MixerVehicle load_vehicle(const std::string& resolved_file);
/// What the mixer takes of checked vehicle parameters (load_vehicle after the check).
MixerVehicle mixer_vehicle(const vehicle::VehicleParams& p);
/// Cross-key checks (pwm channels, pwm_period_us above the longest pulse). Throws
/// config::ConfigError naming `origin`.
void check_config(const MixerNodeConfig& cfg, const MixerVehicle& vehicle, const std::string& origin);

/// What both runners construct a MixerNode from (the process main and the lockstep runner).
struct MixerSetup {
  MixerNodeConfig cfg;
  std::string vehicle_file;  ///< resolved path
  MixerVehicle vehicle;
};
/// Loads `config_file` (empty: the defaults) and the vehicle file it names (resolved against
/// `repo_root`), with check_config. Throws config::ConfigError.
MixerSetup load_mixer_setup(const std::string& config_file, const std::string& repo_root);

/// Counters of the node.
struct MixerNodeStats {
  std::uint64_t wrenches = 0;           ///< control/wrench samples taken
  std::uint64_t rejected_wrenches = 0;  ///< non-finite or implausible
  std::uint64_t commands = 0;           ///< command/arming samples taken
  std::uint64_t safety_samples = 0;     ///< safety/status samples taken
  std::uint64_t motor_commands = 0;     ///< actuators/motors published
  std::uint64_t pwm_errors = 0;         ///< PWM writes that failed
};

class MixerNode {
 public:
  /// `pwm` may be nullptr (output "dds"); else it is started at once (period, disarmed pulse).
  /// @throws std::invalid_argument on a bad config (from the cores), pwm::PwmError from start().
  MixerNode(bus::Bus& bus, const MixerNodeConfig& cfg, const MixerVehicle& vehicle, pwm::PwmOutput* pwm);

  void step(std::int64_t t_ns, const runtime::LoopStats& loop = {});
  /// Stops the rotors (motors disarmed, PWM disarmed pulse), publishes the final heartbeat.
  void stop(std::int64_t t_ns, const runtime::LoopStats& loop = {});

  [[nodiscard]] mixer::ArmingState state() const { return arming_.state(); }
  [[nodiscard]] const mixer::ArmingStateMachine& arming() const { return arming_; }
  [[nodiscard]] const MixerNodeStats& stats() const { return stats_; }
  [[nodiscard]] const mixer::Mixer& mixer() const { return mixer_; }
  /// The ESC pulse (us) for a rotor speed (rad/s) or a stopped rotor (std::nullopt).
  [[nodiscard]] double pulse_us(std::optional<double> omega) const;

 private:
  void handle_wrench(std::int64_t t_ns, const msg::ControlWrench& w);
  void publish_events(std::int64_t t_ns);
  void publish_status(std::int64_t t_ns);
  void output_stopped(std::int64_t t_ns);
  void output_mix(std::int64_t t_ns, const Wrench& w, std::uint64_t timestamp_sample);
  void write_pwm(const std::array<std::optional<double>, 4>& omega);

  MixerNodeConfig cfg_;
  MixerVehicle vehicle_;
  mixer::Mixer mixer_;
  mixer::ArmingStateMachine arming_;
  mixer::DescentProfile descent_;
  pwm::PwmOutput* pwm_;
  bool dds_out_;
  bus::Subscriber<msg::ControlWrench> wrench_sub_;
  bus::Subscriber<msg::SafetyStatus> safety_sub_;
  bus::Subscriber<msg::ArmingCommand> arming_sub_;
  bus::Publisher<msg::MotorCommand> motors_pub_;
  bus::Publisher<msg::AllocationStatus> alloc_pub_;
  bus::Publisher<msg::MixerStatus> status_pub_;
  runtime::Heartbeat heartbeat_;
  std::optional<Wrench> wrench_;  // last valid wrench
  std::uint64_t wrench_ts_ = 0;   // ns, its timestamp_sample
  std::optional<std::int64_t> last_status_ns_;
  std::optional<std::int64_t> last_reject_ns_;
  std::optional<std::int64_t> last_log_ns_;
  std::uint64_t suppressed_logs_ = 0;
  std::int64_t now_ns_ = 0;  // ns, time of the current step
  MixerNodeStats stats_;
};

}  // namespace antiswing::mixer_node
