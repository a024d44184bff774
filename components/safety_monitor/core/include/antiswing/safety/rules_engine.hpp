#pragma once
/// The safety monitor's rules engine (docs/safety.md): samples and time in, decision out.
/// No DDS type, no clock: the node converts messages into the sample structs below and calls
/// update(t_ns) once per loop tick. Times: t_ns is the monitor's clock (ns, CLOCK_MONOTONIC in
/// the process, any monotonic base in tests); timestamp_sample the publisher's stamp (ns).
///
/// Rules (SafetyRule, bit i of the masks = 1 << i, same as msg::SAFETY_RULE_*):
///   geofence        p_WB outside [min_W, max_W]; value: distance outside the box (m)
///   tilt            acos(cos(phi) cos(theta)) of vehicle/state, and of mocap/pose (rad)
///   position_error  |p_WB - setpoint.p_WB| (m), once a set-point was received
///   swing_angle     sqrt(alpha_x^2 + alpha_y^2) of payload/swing and vehicle/state (rad)
///   swing_rate      sqrt(alpha_x_rate^2 + alpha_y_rate^2), same sources (rad/s)
///   stale_data      per watched topic: age of the newest new sample (receipt and, optionally,
///                   timestamp_sample) above its timeout, or a DDS deadline missed with no
///                   sample since; never-seen topics after startup_grace_s (s)
///   liveness        a required component's heartbeat missing, HEALTH_ERROR or
///                   HEALTH_STOPPING; a topic whose DDS writers were all lost
///   estimator       vehicle/state valid (pose_valid, swing_valid) false
///   non_finite      a sample with NaN/inf in a watched field arrived (counted, ignored)
///   saturation      actuators/allocation saturated without interruption longer than limit_s (s)
///
/// Each rule: violated when its value exceeds the limit for trigger_time_s (continuously);
/// released when the value stays at or below the clear threshold for clear_time_s. The state
/// is the most severe severity among active rules; a more severe state is entered at once, a
/// less severe one only after min_dwell_s in the current state (KILL is kept when latch_kill).
/// Start-up: while a required heartbeat or watched stream has never been seen and its grace
/// (startup_grace_s + its timeout) has not run out, the state is at least WARNING ("starting:
/// waiting for ..."), so that nothing arms before the monitor has discovered the graph.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "antiswing/safety/config.hpp"

namespace antiswing::safety {

/// Rules, in bit order.
enum class SafetyRule : std::uint8_t {
  kGeofence = 0,
  kTilt = 1,
  kPositionError = 2,
  kSwingAngle = 3,
  kSwingRate = 4,
  kStaleData = 5,
  kLiveness = 6,
  kEstimator = 7,
  kNonFinite = 8,
  kSaturation = 9,
};
inline constexpr std::size_t kRuleCount = 10;
inline constexpr std::uint8_t kNoRule = 255;
/// Bit of `r` in the masks.
constexpr std::uint32_t rule_bit(SafetyRule r) { return 1u << static_cast<unsigned>(r); }
/// "geofence", "tilt", ... (the config section names).
const char* rule_name(SafetyRule r);

/// Topics the monitor watches.
enum class WatchedTopic : std::uint8_t {
  kMocapPose = 0,
  kImu,
  kSwing,
  kVehicleState,
  kSetpoint,
  kControlWrench,
  kMotors,
  kAllocation,
  kComponentStatus,
  kMixerStatus,
};
inline constexpr std::size_t kTopicCount = 10;
/// The DDS topic name ("vehicle/state", ...).
const char* topic_name(WatchedTopic t);

// ---- samples (what the node converts each message into) -------------------------------

/// vehicle/state.
struct StateSample {
  std::uint64_t timestamp_sample = 0;  ///< ns
  std::array<double, 8> q{};           ///< [x y z phi theta psi alpha_x alpha_y], m and rad
  std::array<double, 8> qd{};          ///< time derivative of q
  bool pose_valid = true;
  bool swing_valid = true;
  bool valid = true;
};
/// payload/swing.
struct SwingSample {
  std::uint64_t timestamp_sample = 0;  ///< ns
  double alpha_x = 0.0;                ///< rad
  double alpha_y = 0.0;                ///< rad
  double alpha_x_rate = 0.0;           ///< rad/s
  double alpha_y_rate = 0.0;           ///< rad/s
  bool valid = true;
};
/// mocap/pose.
struct PoseSample {
  std::uint64_t timestamp_sample = 0;      ///< ns
  std::array<double, 3> p_WB{};            ///< m, W
  std::array<double, 4> q_WB{1, 0, 0, 0};  ///< unit quaternion [w x y z]
  double mean_marker_error = 0.0;          ///< m
  bool tracking_valid = true;
};
/// setpoint.
struct SetpointSample {
  std::uint64_t timestamp_sample = 0;  ///< ns
  std::array<double, 3> p_WB{};        ///< m, W
  double psi = 0.0;                    ///< rad
};
/// actuators/allocation.
struct AllocationSample {
  std::uint64_t timestamp_sample = 0;   ///< ns
  std::array<double, 4> unallocated{};  ///< [N*m N*m N*m N]
  bool saturated = false;
};
/// component/status.
struct HeartbeatSample {
  std::uint64_t timestamp_sample = 0;  ///< ns
  std::string name;                    ///< component name
  std::uint8_t health = 0;             ///< msg::HEALTH_* (0 OK, 1 DEGRADED, 2 ERROR, 3 STOPPING)
  std::array<double, 4> numbers{};     ///< rate_hz, period_mean_s, period_max_s, period_jitter_s
};
/// actuators/status.
struct MixerSample {
  std::uint64_t timestamp_sample = 0;  ///< ns
  std::uint8_t state = 0;              ///< msg::MIXER_* (0 DISARMED, 1 ARMED, 2 FAILSAFE, 3 KILLED)
};
/// Any other watched topic (sensors/imu, control/wrench, actuators/motors): only staleness
/// and finiteness are checked.
struct GenericSample {
  std::uint64_t timestamp_sample = 0;  ///< ns
  std::vector<double> values;          ///< every floating-point field
};

/// DDS statuses of one reader (Cyclone status API), cumulative as DDS reports them.
struct ReaderStatus {
  std::uint32_t deadline_missed_total = 0;  ///< requested_deadline_missed total_count
  std::uint32_t alive_writers = 0;          ///< liveliness_changed alive_count
};

/// What one rule reports.
struct RuleStatus {
  bool active = false;            ///< the rule asks for its severity now
  double value = 0.0;             ///< latest measured value (unit of the rule; 1/0 for flags)
  double limit = 0.0;             ///< its limit, same unit
  std::string detail;             ///< what was violated, e.g. "vehicle/state 0.31 s > 0.10 s"
  std::uint64_t activations = 0;  ///< times the rule became active
};

/// The decision of one update().
struct Decision {
  SafetyState state = SafetyState::kNominal;
  SafetyState previous = SafetyState::kNominal;  ///< state before the last transition
  bool transitioned = false;                     ///< state changed in this update
  std::uint32_t violated = 0;                    ///< mask of active rules
  std::uint32_t cause = 0;                       ///< mask of active rules of severity == state
  std::uint8_t worst_rule = kNoRule;             ///< the rule that decided the state
  double worst_value = 0.0;
  double worst_limit = 0.0;
  std::uint32_t transitions = 0;         ///< since start
  std::uint64_t non_finite_samples = 0;  ///< since start
  std::string reason;                    ///< "" when nominal
};

class RulesEngine {
 public:
  /// Throws std::invalid_argument if `cfg` is inconsistent (see check()).
  explicit RulesEngine(const SafetyConfig& cfg);

  // Samples received at monitor time t_ns. A sample with a non-finite watched field is
  // counted, activates non_finite and is otherwise ignored.
  void on_state(std::int64_t t_ns, const StateSample& s);
  void on_swing(std::int64_t t_ns, const SwingSample& s);
  void on_pose(std::int64_t t_ns, const PoseSample& s);
  void on_setpoint(std::int64_t t_ns, const SetpointSample& s);
  void on_allocation(std::int64_t t_ns, const AllocationSample& s);
  void on_heartbeat(std::int64_t t_ns, const HeartbeatSample& s);
  void on_mixer(std::int64_t t_ns, const MixerSample& s);
  /// `topic` is kImu, kControlWrench or kMotors (others: their typed call).
  void on_generic(std::int64_t t_ns, WatchedTopic topic, const GenericSample& s);
  /// DDS statuses of `topic`'s reader as of t_ns.
  void on_reader_status(std::int64_t t_ns, WatchedTopic topic, const ReaderStatus& st);

  /// Evaluates every rule at t_ns (>= every earlier t_ns) and the state machine.
  Decision update(std::int64_t t_ns);

  [[nodiscard]] const RuleStatus& rule(SafetyRule r) const { return rules_[static_cast<std::size_t>(r)].status; }
  [[nodiscard]] SafetyState state() const { return state_; }
  /// Samples with NaN/inf counted per topic.
  [[nodiscard]] std::uint64_t non_finite(WatchedTopic t) const {
    return topics_[static_cast<std::size_t>(t)].non_finite;
  }
  /// True while the mixer reports ARMED or FAILSAFE.
  [[nodiscard]] bool armed() const;

 private:
  struct TopicTrack {
    std::optional<std::int64_t> last_rx_ns;        // monitor time of the newest new sample
    std::uint64_t last_ts = 0;                     // its timestamp_sample
    std::uint32_t deadline_total = 0;              // last seen deadline_missed_total
    std::optional<std::int64_t> deadline_miss_ns;  // when a miss was first seen since the last sample
    std::uint32_t alive_writers = 0;
    bool ever_alive = false;
    std::uint64_t non_finite = 0;
  };
  struct HeartbeatTrack {
    std::optional<std::int64_t> last_rx_ns;
    std::uint8_t health = 0;
  };
  /// One evaluation of a rule's condition.
  struct Eval {
    bool over = false;  // value beyond the limit (violation)
    bool clear = true;  // value at or below the clear threshold
    double value = 0.0;
    double limit = 0.0;
    std::string detail;
  };
  struct RuleTrack {
    const RuleCommon* common = nullptr;
    SafetyState severity = SafetyState::kFailsafe;
    std::optional<std::int64_t> over_since;
    std::optional<std::int64_t> clear_since;
    RuleStatus status;
  };

  bool fresh(std::int64_t t_ns, WatchedTopic t, std::uint64_t ts);
  bool reject_non_finite(std::int64_t t_ns, WatchedTopic t, bool finite);
  Eval eval(SafetyRule r, std::int64_t t_ns) const;
  Eval eval_geofence() const;
  Eval eval_tilt() const;
  Eval eval_position_error() const;
  Eval eval_swing(bool rate) const;
  /// The stale_data rule's topics with their timeouts (s; 0: not watched).
  [[nodiscard]] std::array<std::pair<WatchedTopic, double>, 7> stale_watch() const;
  /// True while an item with this timeout (s) that was never seen is not missing yet: within
  /// startup_grace_s + timeout_s of the first update.
  [[nodiscard]] bool in_startup_grace(std::int64_t t_ns, double timeout_s) const;
  /// "starting: waiting for ..." while a required heartbeat or watched topic has never been
  /// seen within its startup grace (empty once all were seen); sets waiting_rules_.
  std::string waiting_for(std::int64_t t_ns);
  Eval eval_stale(std::int64_t t_ns) const;
  Eval eval_liveness(std::int64_t t_ns) const;
  /// The first of the flags the estimator rule requires (valid, pose_valid, swing_valid) that
  /// `s` does not set, as the reason's text ("valid = false"); nullptr if it sets them all.
  [[nodiscard]] const char* estimator_failure(const StateSample& s) const;
  /// True while no vehicle/state with every required flag was seen and the start-up grace is
  /// not over: the estimator is still converging, a start-up wait rather than a failure.
  [[nodiscard]] bool estimator_starting(std::int64_t t_ns) const;
  Eval eval_estimator(std::int64_t t_ns) const;
  Eval eval_non_finite() const;
  Eval eval_saturation(std::int64_t t_ns) const;
  void advance(RuleTrack& r, const Eval& e, std::int64_t t_ns);

  SafetyConfig cfg_;
  std::array<RuleTrack, kRuleCount> rules_{};
  std::array<TopicTrack, kTopicCount> topics_{};
  std::vector<HeartbeatTrack> heartbeats_;  // per cfg_.liveness.components
  std::optional<std::int64_t> start_ns_;
  std::optional<StateSample> vehicle_;
  bool estimator_ok_seen_ = false;  ///< a vehicle/state with every required flag set was seen
  std::optional<SwingSample> swing_;
  std::optional<PoseSample> pose_;
  std::optional<SetpointSample> setpoint_;
  std::optional<AllocationSample> allocation_;
  std::optional<std::int64_t> saturated_since_ns_;
  std::optional<MixerSample> mixer_;
  SafetyState state_ = SafetyState::kNominal;
  SafetyState previous_ = SafetyState::kNominal;
  std::int64_t entered_ns_ = 0;  // when the current state was entered
  std::uint32_t transitions_ = 0;
  std::uint64_t non_finite_total_ = 0;
  std::uint32_t pending_non_finite_ = 0;  // topics with a NaN/inf sample since the last update (bit per WatchedTopic)
  std::string held_reason_;               // reason of the last decision that had a cause
  std::uint32_t waiting_rules_ = 0;       // rules with a never-seen item inside its startup grace
};

}  // namespace antiswing::safety
