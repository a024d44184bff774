#pragma once
/// Thresholds and severities of the safety rules (config/safety_monitor.yaml, docs/safety.md).
/// Every rule has an enable flag, a severity (the state it asks for while active), a trigger
/// time (the violation must persist this long before the rule becomes active), a clear time
/// (the condition must stay below its clear threshold this long before the rule is released:
/// the rule's dwell) and whether it applies only while the mixer is armed.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "antiswing/config/schema.hpp"

namespace antiswing::safety {

/// Decision states, ordered by severity (same values as antiswing::msg::SAFETY_*).
enum class SafetyState : std::uint8_t { kNominal = 0, kWarning = 1, kFailsafe = 2, kKill = 3 };

/// "NOMINAL", "WARNING", "FAILSAFE", "KILL".
const char* state_name(SafetyState s);
/// The state a severity key names ("warning", "failsafe", "kill"). Throws std::invalid_argument.
SafetyState severity_from_name(const std::string& name);

/// What every rule has.
struct RuleCommon {
  bool enabled = true;
  std::string severity = "failsafe";  ///< "warning" | "failsafe" | "kill": the state the rule asks for
  double trigger_time_s = 0.0;        ///< the violation must persist this long, s
  double clear_time_s = 0.5;          ///< below the clear threshold this long to release, s
  bool armed_only = false;            ///< evaluated only while the mixer reports ARMED or FAILSAFE
};

/// Geofence box in W: violated when p_WB leaves [min_W, max_W] on any axis; cleared when
/// inside by clear_margin_m on every axis.
struct GeofenceRule {
  RuleCommon common{};
  std::array<double, 3> min_W{-3.0, -3.0, -0.5};  ///< m
  std::array<double, 3> max_W{3.0, 3.0, 3.0};     ///< m
  double clear_margin_m = 0.2;                    ///< m
};

/// Tilt of Z_B from the vertical, acos(cos(phi) cos(theta)) (Z-Y-X Euler, thesis eq. 2.2).
struct TiltRule {
  RuleCommon common{.severity = "kill", .trigger_time_s = 0.1};
  double limit_deg = 60.0;  ///< deg
  double clear_deg = 45.0;  ///< deg
};

/// |p_WB - setpoint.p_WB| (only once a set-point was received).
struct PositionErrorRule {
  RuleCommon common{.severity = "warning", .trigger_time_s = 0.5, .clear_time_s = 1.0, .armed_only = true};
  double limit_m = 1.0;  ///< m
  double clear_m = 0.7;  ///< m
};

/// Payload swing angle sqrt(alpha_x^2 + alpha_y^2): the human-safety rule. 70 deg: above the
/// ~62 deg that the largest push of the envelope (twice the thesis's impulse) gives a free
/// pendulum, below the 90 deg where the cable goes slack and the payload can reach the rotor
/// plane. The thesis's own push swings the payload ~30 deg: a limit there lands on every push
/// the product is meant to absorb (docs/safety.md).
struct SwingAngleRule {
  RuleCommon common{.severity = "failsafe", .trigger_time_s = 0.05, .clear_time_s = 1.0};
  double limit_deg = 70.0;  ///< deg
  double clear_deg = 50.0;  ///< deg
};

/// Payload swing rate sqrt(alpha_x_rate^2 + alpha_y_rate^2): a warning by default. The rate
/// alone cannot tell a hazard from a push on a short cable (2.5 m/s on 0.3 m is ~480 deg/s)
/// or from an unclasp (the sensor's stick springs back to its centre: ~900 deg/s measured);
/// the energy that matters shows in the swing angle, which lands.
struct SwingRateRule {
  RuleCommon common{.severity = "warning", .trigger_time_s = 0.05, .clear_time_s = 1.0};
  double limit_deg_s = 400.0;  ///< deg/s
  double clear_deg_s = 300.0;  ///< deg/s
};

/// Per topic: no new sample (timestamp_sample advanced, finite) received for timeout_s, or
/// the newest one's timestamp_sample older than timeout_s, or a DDS deadline missed with no
/// sample since. 0 = the topic is not watched for staleness.
struct StaleDataRule {
  RuleCommon common{.severity = "failsafe", .clear_time_s = 0.5};
  double mocap_pose_s = 0.3;        ///< s, the stream (untracked frames refresh it too); occlusions are the estimator's
  double imu_s = 0.0;               ///< s
  double swing_s = 0.1;             ///< s
  double vehicle_state_s = 0.1;     ///< s
  double control_wrench_s = 0.1;    ///< s
  double motors_s = 0.0;            ///< s
  double allocation_s = 0.0;        ///< s
  bool check_sample_age = true;     ///< also compare timestamp_sample with the monitor clock (one host)
  bool use_deadline_missed = true;  ///< a DDS requested-deadline-missed with no sample since is stale
};

/// One component whose component/status heartbeat is required.
struct WatchedComponent {
  std::string name = "controller";  ///< ComponentStatus.name
  double timeout_s = 3.0;           ///< no heartbeat for this long: missing, s
};
void visit_config(config::Visitor& v, WatchedComponent& c);

/// Heartbeat missing, HEALTH_ERROR or HEALTH_STOPPING; or a topic whose DDS writers were all
/// lost (liveliness alive_count back to 0 after it was > 0).
struct LivenessRule {
  RuleCommon common{.severity = "failsafe", .clear_time_s = 1.0};
  std::vector<WatchedComponent> components{
      {"controller", 3.0}, {"mixer", 3.0}, {"estimator", 3.0}, {"mocap_bridge", 3.0}, {"swing_sensor", 3.0}};
  bool use_dds_liveliness = true;  ///< a topic with no alive writer (after it had one) violates
};

/// vehicle/state says it may not be used.
struct EstimatorRule {
  RuleCommon common{.severity = "failsafe", .clear_time_s = 0.5};
  bool require_pose_valid = true;   ///< pose_valid = false violates too
  bool require_swing_valid = true;  ///< swing_valid = false violates too
};

/// A sample with NaN/inf in a watched field (it is counted and ignored).
struct NonFiniteRule {
  RuleCommon common{.severity = "failsafe", .clear_time_s = 1.0};
};

/// actuators/allocation saturated continuously for longer than limit_s.
struct SaturationRule {
  RuleCommon common{.severity = "warning", .clear_time_s = 0.5, .armed_only = true};
  double limit_s = 1.0;  ///< s
};

/// Everything the rules engine needs.
struct SafetyConfig {
  double min_dwell_s = 1.0;  ///< a state is kept at least this long before a less severe one, s
  double startup_grace_s =
      8.0;                 ///< topics and heartbeats never seen count as missing only after this, s (docs/safety.md)
  bool latch_kill = true;  ///< KILL is kept until the monitor restarts
  GeofenceRule geofence{};
  TiltRule tilt{};
  PositionErrorRule position_error{};
  SwingAngleRule swing_angle{};
  SwingRateRule swing_rate{};
  StaleDataRule stale_data{};
  LivenessRule liveness{};
  EstimatorRule estimator{};
  NonFiniteRule non_finite{};
  SaturationRule saturation{};
};
/// Adds the keys of SafetyConfig (at the level of the caller's visitor).
void visit_config(config::Visitor& v, SafetyConfig& c);

/// Checks what ranges cannot (clear below limit, min < max, unique component names).
/// Throws config::ConfigError "<origin>: key '<k>': value '<v>': expected <what>".
void check(const SafetyConfig& c, const std::string& origin);

}  // namespace antiswing::safety
