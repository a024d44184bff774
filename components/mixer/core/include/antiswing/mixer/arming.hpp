#pragma once
/// The mixer's arming state machine and its failsafe descent profile (docs/mixer.md).
/// Pure: commands, safety decisions, wrench arrivals and time come in as arguments
/// (t_ns, the node's clock); transitions and refusals come out as events.
///
/// States (values = MIXER_* of idl/mixer_status.idl):
///   DISARMED  rotors stopped.            ARM (allowed, below) -> ARMED
///   ARMED     mixing control/wrench.      DISARM -> DISARMED; command timeout, silent
///                                         monitor, safety FAILSAFE -> FAILSAFE
///   FAILSAFE  own descent profile.        DISARM or descent complete -> DISARMED
///   KILLED    rotors stopped, final.      RESET (safety not KILL) -> DISARMED
/// From every state but KILLED: KILL command or safety KILL -> KILLED.
/// ARM is allowed only in DISARMED, with a safety/status newer than monitor_timeout_s whose
/// state is NOMINAL (or WARNING if arm_on_warning), and a control/wrench newer than
/// command_timeout_s. Without require_monitor the safety condition is only "not FAILSAFE or
/// KILL if one was received". Every refused command is an event with its reason.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace antiswing::mixer {

/// Values = MIXER_* (idl/mixer_status.idl).
enum class ArmingState : std::uint8_t { kDisarmed = 0, kArmed = 1, kFailsafe = 2, kKilled = 3 };
/// Values = ARM_* (idl/arming_command.idl).
enum class ArmingRequest : std::uint8_t { kArm = 0, kDisarm = 1, kKill = 2, kReset = 3 };
/// Values = SAFETY_* (idl/safety_status.idl).
enum class SafetyLevel : std::uint8_t { kNominal = 0, kWarning = 1, kFailsafe = 2, kKill = 3 };

const char* to_string(ArmingState s);
const char* to_string(SafetyLevel s);

struct ArmingParams {
  double command_timeout_s = 0.1;  ///< ARMED without a fresh wrench this long -> FAILSAFE, s
  double monitor_timeout_s = 0.5;  ///< ARMED without safety/status this long -> FAILSAFE, s
  bool require_monitor = true;     ///< arming needs a fresh safety/status; silence is FAILSAFE
  bool arm_on_warning = false;     ///< WARNING allows arming (NOMINAL always does)
};

/// A transition (refused = false) or a refused command (refused = true, from == to).
struct ArmingEvent {
  std::int64_t t_ns = 0;  ///< ns
  ArmingState from = ArmingState::kDisarmed;
  ArmingState to = ArmingState::kDisarmed;
  bool refused = false;
  std::string reason;
};

class ArmingStateMachine {
 public:
  /// @throws std::invalid_argument unless both timeouts are finite and > 0.
  explicit ArmingStateMachine(const ArmingParams& params);

  /// An operator command of kind `kind` (ARM_*; another value is refused) at t_ns.
  /// @return the transition or refusal it caused.
  const ArmingEvent& command(std::uint8_t kind, std::int64_t t_ns);
  /// A safety/status with state `level` (SAFETY_*; an unknown value counts as FAILSAFE).
  void safety(std::uint8_t level, std::int64_t t_ns);
  /// A valid control/wrench arrived at t_ns.
  void wrench(std::int64_t t_ns);
  /// Checks the command and monitor timeouts at t_ns.
  void update(std::int64_t t_ns);
  /// The failsafe descent profile has ended (rotors stop): FAILSAFE -> DISARMED.
  void descent_complete(std::int64_t t_ns);

  [[nodiscard]] ArmingState state() const { return state_; }
  [[nodiscard]] ArmingState previous_state() const { return previous_; }
  /// ns, when the current state was entered.
  [[nodiscard]] std::int64_t entered_ns() const { return entered_ns_; }
  [[nodiscard]] std::uint64_t transitions() const { return transitions_; }
  [[nodiscard]] std::uint64_t refusals() const { return refusals_; }
  [[nodiscard]] const std::string& last_reason() const { return last_.reason; }
  /// The newest safety level (kNominal until one arrives; see has_safety()).
  [[nodiscard]] SafetyLevel safety_level() const { return safety_; }
  [[nodiscard]] bool has_safety() const { return safety_ns_.has_value(); }
  /// A valid wrench arrived within command_timeout_s before t_ns.
  [[nodiscard]] bool wrench_fresh(std::int64_t t_ns) const;
  /// Rotors may turn (ARMED or FAILSAFE).
  [[nodiscard]] bool rotors_enabled() const {
    return state_ == ArmingState::kArmed || state_ == ArmingState::kFailsafe;
  }
  /// Events since the last call (oldest first).
  std::vector<ArmingEvent> take_events();

 private:
  void transition(ArmingState to, std::int64_t t_ns, std::string reason);
  void refuse(std::int64_t t_ns, std::string reason);
  /// Why ARM is not allowed now, or std::nullopt if it is.
  [[nodiscard]] std::optional<std::string> arm_blocker(std::int64_t t_ns) const;

  ArmingParams params_;
  std::int64_t command_timeout_ns_;  // ns
  std::int64_t monitor_timeout_ns_;  // ns
  ArmingState state_ = ArmingState::kDisarmed;
  ArmingState previous_ = ArmingState::kDisarmed;
  std::int64_t entered_ns_ = 0;  // ns
  SafetyLevel safety_ = SafetyLevel::kNominal;
  std::optional<std::int64_t> safety_ns_;  // ns, newest safety/status
  std::optional<std::int64_t> wrench_ns_;  // ns, newest valid wrench
  std::uint64_t transitions_ = 0;
  std::uint64_t refusals_ = 0;
  ArmingEvent last_;
  std::vector<ArmingEvent> events_;
};

/// The mixer's own FAILSAFE collective thrust (open loop; no state feedback):
///   u1(t) = f T_h                                   0 <= t < t_hold
///   u1(t) = f T_h (1 - (t - t_hold) / t_ramp)       t_hold <= t < t_hold + t_ramp
///   then the rotors stop (std::nullopt).
/// t = time since FAILSAFE was entered (s), T_h the hover thrust (N), f = thrust_fraction.
/// With f < 1 the vehicle sinks at about (1 - f) g during the hold (0.49 m/s^2 for f = 0.95:
/// about 1 m in 2 s from hover), then the ramp brings it down.
struct DescentProfile {
  double hover_thrust_n = 16.7;   ///< T_h, N ((M_q + m_L) g of the vehicle file)
  double thrust_fraction = 0.95;  ///< f, 1
  double hold_s = 2.0;            ///< t_hold, s
  double ramp_s = 1.0;            ///< t_ramp, s
  /// Collective thrust t_s seconds after entry, N; std::nullopt once the profile ended.
  [[nodiscard]] std::optional<double> thrust(double t_s) const;
  [[nodiscard]] double duration_s() const { return hold_s + ramp_s; }
};

}  // namespace antiswing::mixer
