#pragma once
/// The controller's flight rules (docs/controller_node.md): what the node does with each
/// vehicle/state sample and each safety decision, before and after the control law. Pure:
/// the node's clock t_ns and the samples come in as arguments, decisions come out.
///
/// Per vehicle/state (stamp ts = timestamp_sample, node time t):
///   duplicate     ts == the last accepted stamp: ignored (not new, not counted)
///   non-finite    NaN/inf in q or qd                          -> rejected
///   invalid       valid = false                               -> rejected
///   implausible   outside the plausibility gate (StateLimits) -> rejected
///   future        ts > t + max_future_s                       -> rejected
///   too old       ts < t - max_age_s                          -> rejected
///   out of order  ts < the last accepted stamp                -> rejected
///   too soon      ts - last accepted < min_dt_s               -> skipped (not counted; the
///                 next sample's dt runs from the last accepted one)
///   else accepted: dt = (ts - last accepted) s, at most max_dt_s (first: 1/rate_hz, same bound).
/// A rejected sample changes nothing (no stamp, no dt, no adaptation): an absurd stamp cannot
/// block later samples, an absurd value cannot reach the law.
///
/// Modes (from safety/status; TRACK before the first one):
///   TRACK     (NOMINAL, WARNING) the tracked set-point.
///   FAILSAFE  (FAILSAFE, any unknown value) x, y, psi of the first accepted state latched,
///             z_sp = min(z0, max(z_land, z0 - v_d (ts - ts0))).
///   KILL      the core is reset on entry and not stepped; the node publishes a zero wrench
///             every tick.
/// Stale: no accepted state for state_timeout_s (since the last accepted one, or since the
/// first update()): one episode, ended by the next accepted state.
/// Outputs: a wrench or status with a non-finite or absurd value (OutputLimits) is not
/// published; the node resets the core.
#include <cstdint>
#include <optional>

#include "antiswing/config/schema.hpp"
#include "antiswing/control/controller.hpp"
#include "antiswing/math/types.hpp"

namespace antiswing::control {

/// Values = CONTROLLER_* (idl/controller_status.idl).
enum class FlightMode : std::uint8_t { kTrack = 0, kFailsafe = 1, kKill = 2 };
const char* to_string(FlightMode m);

/// The plausibility gate on vehicle/state: |value| <= limit for each group.
struct StateLimits {
  double position_m = 100.0;   ///< |x|, |y|, |z|, m
  double tilt_rad = 1.5;       ///< |phi|, |theta|, rad
  double yaw_rad = 100.0;      ///< |psi|, rad (an estimator may unwrap yaw)
  double swing_rad = 1.6;      ///< |alpha_x|, |alpha_y|, rad
  double velocity_mps = 30.0;  ///< |xd|, |yd|, |zd|, m/s
  double rate_radps = 50.0;    ///< |phid|, |thetad|, |psid|, |alphad|, rad/s
};
void visit_config(config::Visitor& v, StateLimits& l);
/// True if every entry of x is finite and within `l`.
bool plausible(const State8& x, const StateLimits& l);

/// What the law may output before the node refuses to publish it.
struct OutputLimits {
  double thrust_n = 200.0;  ///< |u1|, N
  double torque_nm = 20.0;  ///< |tau_i|, N m
};
/// True if w is finite and within `l`.
bool plausible(const Wrench& w, const OutputLimits& l);
/// True if every number of the status is finite.
bool finite(const ControllerStatus& s);

struct FlightRulesParams {
  double rate_hz = 250.0;                ///< dt of the first state = 1/rate_hz, Hz
  double state_timeout_s = 0.1;          ///< stale after this long without an accepted state, s
  double min_dt_s = 0.0005;              ///< states closer than this to the last accepted are skipped, s
  double max_dt_s = 0.02;                ///< upper bound of dt, s
  double max_future_s = 0.05;            ///< ts more than this ahead of the node clock: rejected, s
  double max_age_s = 0.5;                ///< ts more than this behind the node clock: rejected, s
  double failsafe_descent_rate = 0.3;    ///< m/s
  double failsafe_landing_height = 0.1;  ///< m (world z, up)
  StateLimits limits;
  OutputLimits outputs;
};

/// The fate of one vehicle/state.
enum class StateVerdict : std::uint8_t {
  kAccepted,
  kDuplicate,
  kTooSoon,
  kNonFinite,
  kInvalid,
  kImplausible,
  kFuture,
  kTooOld,
  kOutOfOrder
};
const char* to_string(StateVerdict v);
/// True for the verdicts that count as a rejected input.
bool is_rejection(StateVerdict v);

/// What to do with an accepted state.
struct StateDecision {
  StateVerdict verdict = StateVerdict::kAccepted;
  double dt = 0.0;                ///< s, for the core (accepted only)
  bool dt_clamped = false;        ///< dt was limited to max_dt_s
  bool step_core = false;         ///< accepted and not in KILL
  bool fresh_again = false;       ///< this state ended a stale episode
  bool failsafe_latched = false;  ///< this state latched the FAILSAFE hold
  Setpoint setpoint;              ///< for the core (step_core only)
};

class FlightRules {
 public:
  /// @throws std::invalid_argument unless 0 < min_dt_s < max_dt_s and the other bounds are > 0.
  explicit FlightRules(const FlightRulesParams& params);

  /// A safety/status state (SAFETY_*). Returns true if the core must be reset now (KILL entered).
  bool safety(std::uint8_t level);
  /// One vehicle/state at node time t_ns; `tracked` is the set-point of TRACK.
  StateDecision on_state(std::int64_t t_ns, std::uint64_t ts, const State8& x, bool valid, const Setpoint& tracked);
  /// Checks staleness at t_ns. Returns true if a stale episode began now.
  bool update(std::int64_t t_ns);

  [[nodiscard]] FlightMode mode() const { return mode_; }
  [[nodiscard]] bool stale() const { return stale_; }
  [[nodiscard]] bool has_state() const { return have_state_; }
  /// ns, stamp of the last accepted state (0 before one).
  [[nodiscard]] std::uint64_t last_stamp() const { return last_ts_; }
  /// ns, node time since the last accepted state (or the first update()) at `t_ns`.
  [[nodiscard]] std::int64_t silence_ns(std::int64_t t_ns) const;
  [[nodiscard]] const FlightRulesParams& params() const { return params_; }
  /// The FAILSAFE hold (x, y, psi, z0) once latched.
  [[nodiscard]] const std::optional<Setpoint>& failsafe_hold() const { return hold_; }

 private:
  Setpoint failsafe_setpoint(const State8& x, std::uint64_t ts, bool& latched_now);

  FlightRulesParams params_;
  FlightMode mode_ = FlightMode::kTrack;
  std::optional<Setpoint> hold_;  // FAILSAFE latch
  std::uint64_t hold_ts_ = 0;     // ns, stamp of the latching state
  bool have_state_ = false;
  std::uint64_t last_ts_ = 0;          // ns
  std::int64_t last_accept_t_ns_ = 0;  // ns, node time
  std::optional<std::int64_t> start_t_ns_;
  bool stale_ = false;
};

}  // namespace antiswing::control
