#include "antiswing/safety/rules_engine.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace antiswing::safety {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }
double to_s(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

template <class C>
bool all_finite(const C& c) {
  return std::all_of(c.begin(), c.end(), [](double v) { return std::isfinite(v); });
}

/// Distance of p outside the box (negative inside: minus the distance to the nearest face).
double outside_distance(const std::array<double, 3>& p, const std::array<double, 3>& lo,
                        const std::array<double, 3>& hi) {
  double d = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < 3; ++i) d = std::max({d, lo[i] - p[i], p[i] - hi[i]});
  return d;
}

/// Stream topics: a sample is new only if its timestamp_sample advanced.
bool is_stream(WatchedTopic t) {
  return t != WatchedTopic::kSetpoint && t != WatchedTopic::kComponentStatus && t != WatchedTopic::kMixerStatus;
}

}  // namespace

const char* rule_name(SafetyRule r) {
  switch (r) {
    case SafetyRule::kGeofence: return "geofence";
    case SafetyRule::kTilt: return "tilt";
    case SafetyRule::kPositionError: return "position_error";
    case SafetyRule::kSwingAngle: return "swing_angle";
    case SafetyRule::kSwingRate: return "swing_rate";
    case SafetyRule::kStaleData: return "stale_data";
    case SafetyRule::kLiveness: return "liveness";
    case SafetyRule::kEstimator: return "estimator";
    case SafetyRule::kNonFinite: return "non_finite";
    case SafetyRule::kSaturation: return "saturation";
  }
  return "?";
}

const char* topic_name(WatchedTopic t) {
  switch (t) {
    case WatchedTopic::kMocapPose: return "mocap/pose";
    case WatchedTopic::kImu: return "sensors/imu";
    case WatchedTopic::kSwing: return "payload/swing";
    case WatchedTopic::kVehicleState: return "vehicle/state";
    case WatchedTopic::kSetpoint: return "setpoint";
    case WatchedTopic::kControlWrench: return "control/wrench";
    case WatchedTopic::kMotors: return "actuators/motors";
    case WatchedTopic::kAllocation: return "actuators/allocation";
    case WatchedTopic::kComponentStatus: return "component/status";
    case WatchedTopic::kMixerStatus: return "actuators/status";
  }
  return "?";
}

RulesEngine::RulesEngine(const SafetyConfig& cfg) : cfg_(cfg) {
  try {
    check(cfg_, "<safety config>");
  } catch (const config::ConfigError& e) {
    throw std::invalid_argument(e.what());
  }
  const std::array<const RuleCommon*, kRuleCount> commons{
      &cfg_.geofence.common,   &cfg_.tilt.common,       &cfg_.position_error.common, &cfg_.swing_angle.common,
      &cfg_.swing_rate.common, &cfg_.stale_data.common, &cfg_.liveness.common,       &cfg_.estimator.common,
      &cfg_.non_finite.common, &cfg_.saturation.common};
  for (std::size_t i = 0; i < kRuleCount; ++i) {
    rules_[i].common = commons[i];
    rules_[i].severity = severity_from_name(commons[i]->severity);
  }
  heartbeats_.resize(cfg_.liveness.components.size());
}

bool RulesEngine::armed() const { return mixer_ && (mixer_->state == 1 || mixer_->state == 2); }

bool RulesEngine::reject_non_finite(std::int64_t t_ns, WatchedTopic t, bool finite) {
  if (!start_ns_) start_ns_ = t_ns;
  if (finite) return false;
  auto& tr = topics_[static_cast<std::size_t>(t)];
  ++tr.non_finite;
  ++non_finite_total_;
  pending_non_finite_ |= 1u << static_cast<unsigned>(t);
  return true;
}

bool RulesEngine::fresh(std::int64_t t_ns, WatchedTopic t, std::uint64_t ts) {
  auto& tr = topics_[static_cast<std::size_t>(t)];
  if (is_stream(t) && tr.last_rx_ns && ts <= tr.last_ts) return false;  // repeated or older sample
  tr.last_rx_ns = t_ns;
  tr.last_ts = ts;
  tr.deadline_miss_ns.reset();
  return true;
}

void RulesEngine::on_state(std::int64_t t_ns, const StateSample& s) {
  if (reject_non_finite(t_ns, WatchedTopic::kVehicleState, all_finite(s.q) && all_finite(s.qd))) return;
  if (!fresh(t_ns, WatchedTopic::kVehicleState, s.timestamp_sample)) return;
  vehicle_ = s;
  if (estimator_failure(s) == nullptr) estimator_ok_seen_ = true;
}

void RulesEngine::on_swing(std::int64_t t_ns, const SwingSample& s) {
  const std::array<double, 4> v{s.alpha_x, s.alpha_y, s.alpha_x_rate, s.alpha_y_rate};
  if (reject_non_finite(t_ns, WatchedTopic::kSwing, all_finite(v))) return;
  if (fresh(t_ns, WatchedTopic::kSwing, s.timestamp_sample)) swing_ = s;
}

void RulesEngine::on_pose(std::int64_t t_ns, const PoseSample& s) {
  const bool ok = all_finite(s.p_WB) && all_finite(s.q_WB) && std::isfinite(s.mean_marker_error);
  if (reject_non_finite(t_ns, WatchedTopic::kMocapPose, ok)) return;
  if (fresh(t_ns, WatchedTopic::kMocapPose, s.timestamp_sample)) pose_ = s;
}

void RulesEngine::on_setpoint(std::int64_t t_ns, const SetpointSample& s) {
  if (reject_non_finite(t_ns, WatchedTopic::kSetpoint, all_finite(s.p_WB) && std::isfinite(s.psi))) return;
  if (fresh(t_ns, WatchedTopic::kSetpoint, s.timestamp_sample)) setpoint_ = s;
}

void RulesEngine::on_allocation(std::int64_t t_ns, const AllocationSample& s) {
  if (reject_non_finite(t_ns, WatchedTopic::kAllocation, all_finite(s.unallocated))) return;
  if (!fresh(t_ns, WatchedTopic::kAllocation, s.timestamp_sample)) return;
  allocation_ = s;
  if (!s.saturated) {
    saturated_since_ns_.reset();
  } else if (!saturated_since_ns_) {
    saturated_since_ns_ = t_ns;
  }
}

void RulesEngine::on_heartbeat(std::int64_t t_ns, const HeartbeatSample& s) {
  if (reject_non_finite(t_ns, WatchedTopic::kComponentStatus, all_finite(s.numbers))) return;
  fresh(t_ns, WatchedTopic::kComponentStatus, s.timestamp_sample);
  for (std::size_t i = 0; i < heartbeats_.size(); ++i) {
    if (cfg_.liveness.components[i].name == s.name) {
      heartbeats_[i].last_rx_ns = t_ns;
      heartbeats_[i].health = s.health;
    }
  }
}

void RulesEngine::on_mixer(std::int64_t t_ns, const MixerSample& s) {
  reject_non_finite(t_ns, WatchedTopic::kMixerStatus, true);
  fresh(t_ns, WatchedTopic::kMixerStatus, s.timestamp_sample);
  mixer_ = s;
}

void RulesEngine::on_generic(std::int64_t t_ns, WatchedTopic topic, const GenericSample& s) {
  if (reject_non_finite(t_ns, topic, all_finite(s.values))) return;
  fresh(t_ns, topic, s.timestamp_sample);
}

void RulesEngine::on_reader_status(std::int64_t t_ns, WatchedTopic topic, const ReaderStatus& st) {
  if (!start_ns_) start_ns_ = t_ns;
  auto& tr = topics_[static_cast<std::size_t>(topic)];
  if (st.deadline_missed_total > tr.deadline_total && !tr.deadline_miss_ns) tr.deadline_miss_ns = t_ns;
  tr.deadline_total = st.deadline_missed_total;
  tr.alive_writers = st.alive_writers;
  if (st.alive_writers > 0) tr.ever_alive = true;
}

// ---- rule conditions ---------------------------------------------------------------

RulesEngine::Eval RulesEngine::eval_geofence() const {
  const auto& r = cfg_.geofence;
  Eval e;
  std::optional<double> d;
  const char* src = "";
  if (vehicle_) {
    d = outside_distance({vehicle_->q[0], vehicle_->q[1], vehicle_->q[2]}, r.min_W, r.max_W);
    src = "vehicle/state";
  }
  if (pose_ && pose_->tracking_valid) {
    const double dp = outside_distance(pose_->p_WB, r.min_W, r.max_W);
    if (!d || dp > *d) {
      d = dp;
      src = "mocap/pose";
    }
  }
  if (!d) return e;
  e.value = *d;
  e.limit = 0.0;
  e.over = *d > 0.0;
  e.clear = *d <= -r.clear_margin_m;
  e.detail = fmt::format("geofence: {} {:.2f} m outside", src, *d);
  return e;
}

RulesEngine::Eval RulesEngine::eval_tilt() const {
  const auto& r = cfg_.tilt;
  Eval e;
  std::optional<double> tilt;
  const char* src = "";
  if (vehicle_) {
    tilt = std::acos(std::clamp(std::cos(vehicle_->q[3]) * std::cos(vehicle_->q[4]), -1.0, 1.0));
    src = "vehicle/state";
  }
  if (pose_ && pose_->tracking_valid) {
    const auto& q = pose_->q_WB;
    const double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    if (n2 > 0.0) {
      // (R_WB e3) . e3 for a unit quaternion [w x y z]: 1 - 2 (x^2 + y^2).
      const double tp = std::acos(std::clamp(1.0 - 2.0 * (q[1] * q[1] + q[2] * q[2]) / n2, -1.0, 1.0));
      if (!tilt || tp > *tilt) {
        tilt = tp;
        src = "mocap/pose";
      }
    }
  }
  if (!tilt) return e;
  e.value = *tilt;
  e.limit = r.limit_deg * kDeg;
  e.over = *tilt > e.limit;
  e.clear = *tilt <= r.clear_deg * kDeg;
  e.detail = fmt::format("tilt: {} {:.1f} > {:.1f} deg", src, *tilt / kDeg, r.limit_deg);
  return e;
}

RulesEngine::Eval RulesEngine::eval_position_error() const {
  const auto& r = cfg_.position_error;
  Eval e;
  if (!setpoint_ || (!vehicle_ && !pose_)) return e;
  const std::array<double, 3> p =
      vehicle_ ? std::array<double, 3>{vehicle_->q[0], vehicle_->q[1], vehicle_->q[2]} : pose_->p_WB;
  const double dx = p[0] - setpoint_->p_WB[0];
  const double dy = p[1] - setpoint_->p_WB[1];
  const double dz = p[2] - setpoint_->p_WB[2];
  e.value = std::sqrt(dx * dx + dy * dy + dz * dz);
  e.limit = r.limit_m;
  e.over = e.value > r.limit_m;
  e.clear = e.value <= r.clear_m;
  e.detail = fmt::format("position_error: {:.2f} > {:.2f} m", e.value, r.limit_m);
  return e;
}

RulesEngine::Eval RulesEngine::eval_swing(bool rate) const {
  Eval e;
  std::optional<double> v;
  const char* src = "";
  if (swing_ && swing_->valid) {
    v = rate ? std::hypot(swing_->alpha_x_rate, swing_->alpha_y_rate) : std::hypot(swing_->alpha_x, swing_->alpha_y);
    src = "payload/swing";
  }
  if (vehicle_ && vehicle_->swing_valid) {
    const double vs = rate ? std::hypot(vehicle_->qd[6], vehicle_->qd[7]) : std::hypot(vehicle_->q[6], vehicle_->q[7]);
    if (!v || vs > *v) {
      v = vs;
      src = "vehicle/state";
    }
  }
  if (!v) return e;
  e.value = *v;
  if (rate) {
    e.limit = cfg_.swing_rate.limit_deg_s * kDeg;
    e.clear = *v <= cfg_.swing_rate.clear_deg_s * kDeg;
    e.detail = fmt::format("swing_rate: {} {:.0f} > {:.0f} deg/s", src, *v / kDeg, cfg_.swing_rate.limit_deg_s);
  } else {
    e.limit = cfg_.swing_angle.limit_deg * kDeg;
    e.clear = *v <= cfg_.swing_angle.clear_deg * kDeg;
    e.detail = fmt::format("swing_angle: {} {:.1f} > {:.1f} deg", src, *v / kDeg, cfg_.swing_angle.limit_deg);
  }
  e.over = *v > e.limit;
  return e;
}

std::array<std::pair<WatchedTopic, double>, 7> RulesEngine::stale_watch() const {
  const auto& r = cfg_.stale_data;
  return {{{WatchedTopic::kMocapPose, r.mocap_pose_s},
           {WatchedTopic::kImu, r.imu_s},
           {WatchedTopic::kSwing, r.swing_s},
           {WatchedTopic::kVehicleState, r.vehicle_state_s},
           {WatchedTopic::kControlWrench, r.control_wrench_s},
           {WatchedTopic::kMotors, r.motors_s},
           {WatchedTopic::kAllocation, r.allocation_s}}};
}

RulesEngine::Eval RulesEngine::eval_stale(std::int64_t t_ns) const {
  const auto& r = cfg_.stale_data;
  const auto watched = stale_watch();
  Eval e;
  double worst_ratio = 0.0;
  int stale = 0;
  for (const auto& [topic, timeout] : watched) {
    if (timeout <= 0.0) continue;
    const auto& tr = topics_[static_cast<std::size_t>(topic)];
    const std::int64_t timeout_ns = to_ns(timeout);
    std::int64_t age_ns = 0;
    std::string why;
    if (!tr.last_rx_ns) {
      if (in_startup_grace(t_ns, timeout)) continue;
      age_ns = t_ns - *start_ns_;
      why = "never received";
    } else {
      age_ns = t_ns - *tr.last_rx_ns;
      why = "no new sample";
      if (r.check_sample_age) {
        const std::int64_t sample_age = t_ns - static_cast<std::int64_t>(tr.last_ts);
        if (sample_age > age_ns) {
          age_ns = sample_age;
          why = "sample too old";
        }
      }
      if (age_ns <= timeout_ns && r.use_deadline_missed && tr.deadline_miss_ns) {
        age_ns = timeout_ns + std::max<std::int64_t>(t_ns - *tr.deadline_miss_ns, 1);
        why = "DDS deadline missed";
      }
    }
    if (age_ns <= timeout_ns) continue;
    const double age = to_s(age_ns);
    ++stale;
    const double ratio = age / timeout;
    if (ratio > worst_ratio) {
      worst_ratio = ratio;
      e.value = age;
      e.limit = timeout;
      e.detail = fmt::format("stale_data: {} {} {:.3f} > {:.3f} s", topic_name(topic), why, age, timeout);
    }
  }
  e.over = stale > 0;
  e.clear = !e.over;
  if (stale > 1) e.detail += fmt::format(" (+{} topics)", stale - 1);
  return e;
}

RulesEngine::Eval RulesEngine::eval_liveness(std::int64_t t_ns) const {
  const auto& r = cfg_.liveness;
  Eval e;
  int failing = 0;
  std::string first;
  for (std::size_t i = 0; i < heartbeats_.size(); ++i) {
    const auto& c = r.components[i];
    const auto& h = heartbeats_[i];
    std::string why;
    if (!h.last_rx_ns) {
      if (!in_startup_grace(t_ns, c.timeout_s)) why = "no heartbeat";
    } else if (h.health == 3) {
      why = "STOPPING";
    } else if (h.health == 2) {
      why = "HEALTH_ERROR";
    } else if (t_ns - *h.last_rx_ns > to_ns(c.timeout_s)) {
      why = fmt::format("no heartbeat for {:.1f} s", to_s(t_ns - *h.last_rx_ns));
    }
    if (why.empty()) continue;
    if (failing++ == 0) first = c.name + " " + why;
  }
  if (r.use_dds_liveliness) {
    for (const auto& [topic, timeout] : stale_watch()) {
      const auto& tr = topics_[static_cast<std::size_t>(topic)];
      if (timeout <= 0.0 || !tr.ever_alive || tr.alive_writers > 0) continue;
      if (failing++ == 0) first = fmt::format("{} writer lost (DDS liveliness)", topic_name(topic));
    }
  }
  e.value = failing;
  e.limit = 0.0;
  e.over = failing > 0;
  e.clear = !e.over;
  e.detail = "liveness: " + first + (failing > 1 ? fmt::format(" (+{})", failing - 1) : "");
  return e;
}

const char* RulesEngine::estimator_failure(const StateSample& s) const {
  const auto& r = cfg_.estimator;
  if (!s.valid) return "valid = false";
  if (r.require_pose_valid && !s.pose_valid) return "pose_valid = false";
  if (r.require_swing_valid && !s.swing_valid) return "swing_valid = false";
  return nullptr;
}

bool RulesEngine::estimator_starting(std::int64_t t_ns) const {
  return !estimator_ok_seen_ && in_startup_grace(t_ns, 0.0);
}

RulesEngine::Eval RulesEngine::eval_estimator(std::int64_t t_ns) const {
  Eval e;
  // An estimator that has not converged yet is a start-up wait (waiting_for), not a failure.
  if (!vehicle_ || estimator_starting(t_ns)) return e;
  const char* why = estimator_failure(*vehicle_);
  e.over = why != nullptr;
  e.clear = !e.over;
  e.value = e.over ? 1.0 : 0.0;
  if (why) e.detail = fmt::format("estimator: vehicle/state {}", why);
  return e;
}

RulesEngine::Eval RulesEngine::eval_non_finite() const {
  Eval e;
  int topics = 0;
  for (std::size_t i = 0; i < kTopicCount; ++i) {
    if ((pending_non_finite_ & (1u << i)) == 0) continue;
    if (topics++ == 0) e.detail = fmt::format("non_finite: NaN/inf on {}", topic_name(static_cast<WatchedTopic>(i)));
  }
  if (topics > 1) e.detail += fmt::format(" (+{} topics)", topics - 1);
  e.over = topics > 0;
  e.clear = !e.over;
  e.value = topics;
  return e;
}

RulesEngine::Eval RulesEngine::eval_saturation(std::int64_t t_ns) const {
  Eval e;
  e.limit = cfg_.saturation.limit_s;
  if (!saturated_since_ns_) return e;
  e.value = to_s(t_ns - *saturated_since_ns_);
  e.over = e.value > cfg_.saturation.limit_s;
  e.clear = false;  // saturated: in the band until the allocation is free again
  e.detail = fmt::format("saturation: {:.1f} > {:.1f} s", e.value, cfg_.saturation.limit_s);
  return e;
}

bool RulesEngine::in_startup_grace(std::int64_t t_ns, double timeout_s) const {
  return t_ns - *start_ns_ <= to_ns(cfg_.startup_grace_s) + to_ns(timeout_s);
}

std::string RulesEngine::waiting_for(std::int64_t t_ns) {
  waiting_rules_ = 0;
  std::string names;
  int n = 0;
  const auto add = [&](SafetyRule rule, const std::string& what) {
    waiting_rules_ |= rule_bit(rule);
    if (n++ < 3) names += (names.empty() ? "" : ", ") + what;
  };
  const auto evaluated = [this](SafetyRule rule) {
    const RuleCommon& c = *rules_[static_cast<std::size_t>(rule)].common;
    return c.enabled && !(c.armed_only && !armed());
  };
  if (evaluated(SafetyRule::kLiveness)) {
    for (std::size_t i = 0; i < heartbeats_.size(); ++i) {
      const auto& c = cfg_.liveness.components[i];
      if (!heartbeats_[i].last_rx_ns && in_startup_grace(t_ns, c.timeout_s)) {
        add(SafetyRule::kLiveness, c.name + " heartbeat");
      }
    }
  }
  if (evaluated(SafetyRule::kStaleData)) {
    for (const auto& [topic, timeout] : stale_watch()) {
      if (timeout <= 0.0 || topics_[static_cast<std::size_t>(topic)].last_rx_ns) continue;
      if (in_startup_grace(t_ns, timeout)) add(SafetyRule::kStaleData, topic_name(topic));
    }
  }
  if (evaluated(SafetyRule::kEstimator) && vehicle_ && estimator_starting(t_ns)) {
    add(SafetyRule::kEstimator, "a valid vehicle/state");
  }
  if (n == 0) return {};
  return fmt::format("starting: waiting for {}{}", names, n > 3 ? fmt::format(" (+{})", n - 3) : "");
}

RulesEngine::Eval RulesEngine::eval(SafetyRule r, std::int64_t t_ns) const {
  switch (r) {
    case SafetyRule::kGeofence: return eval_geofence();
    case SafetyRule::kTilt: return eval_tilt();
    case SafetyRule::kPositionError: return eval_position_error();
    case SafetyRule::kSwingAngle: return eval_swing(false);
    case SafetyRule::kSwingRate: return eval_swing(true);
    case SafetyRule::kStaleData: return eval_stale(t_ns);
    case SafetyRule::kLiveness: return eval_liveness(t_ns);
    case SafetyRule::kEstimator: return eval_estimator(t_ns);
    case SafetyRule::kNonFinite: return eval_non_finite();
    case SafetyRule::kSaturation: return eval_saturation(t_ns);
  }
  return {};
}

void RulesEngine::advance(RuleTrack& r, const Eval& e, std::int64_t t_ns) {
  RuleStatus& st = r.status;
  st.value = e.value;
  st.limit = e.limit;
  if (e.over) {
    r.clear_since.reset();
    if (!r.over_since) r.over_since = t_ns;
    st.detail = e.detail;
    if (!st.active && t_ns - *r.over_since >= to_ns(r.common->trigger_time_s)) {
      st.active = true;
      ++st.activations;
    }
    return;
  }
  r.over_since.reset();  // the trigger time counts an uninterrupted violation
  if (!e.clear) {
    r.clear_since.reset();  // in the hysteresis band: neither triggers nor clears
    return;
  }
  if (!r.clear_since) r.clear_since = t_ns;
  if (st.active && t_ns - *r.clear_since >= to_ns(r.common->clear_time_s)) st.active = false;
}

Decision RulesEngine::update(std::int64_t t_ns) {
  if (!start_ns_) start_ns_ = t_ns;
  SafetyState target = SafetyState::kNominal;
  for (std::size_t i = 0; i < kRuleCount; ++i) {
    auto& r = rules_[i];
    if (!r.common->enabled) {
      r.status = {};
      continue;
    }
    const auto rule = static_cast<SafetyRule>(i);
    Eval e = (r.common->armed_only && !armed()) ? Eval{} : eval(rule, t_ns);
    advance(r, e, t_ns);
    if (r.status.active) target = std::max(target, r.severity);
  }
  if (cfg_.saturation.common.armed_only && !armed()) saturated_since_ns_.reset();  // counts from arming
  pending_non_finite_ = 0;  // each bad sample activates non_finite in the update that follows it
  const std::string waiting = waiting_for(t_ns);
  if (!waiting.empty()) target = std::max(target, SafetyState::kWarning);

  Decision d;
  d.transitioned = false;
  const bool latched = cfg_.latch_kill && state_ == SafetyState::kKill;
  if (latched) target = SafetyState::kKill;
  if (target > state_ || (target < state_ && t_ns - entered_ns_ >= to_ns(cfg_.min_dwell_s))) {
    previous_ = state_;
    state_ = target;
    entered_ns_ = t_ns;
    ++transitions_;
    d.transitioned = true;
  }
  d.state = state_;
  d.previous = previous_;
  d.transitions = transitions_;
  d.non_finite_samples = non_finite_total_;

  std::string causes;
  std::string others;
  for (std::size_t i = 0; i < kRuleCount; ++i) {
    const auto& r = rules_[i];
    if (!r.status.active) continue;
    const auto bit = rule_bit(static_cast<SafetyRule>(i));
    d.violated |= bit;
    std::string& list = r.severity == state_ ? causes : others;
    if (r.severity == state_) {
      d.cause |= bit;
      if (d.worst_rule == kNoRule) {
        d.worst_rule = static_cast<std::uint8_t>(i);
        d.worst_value = r.status.value;
        d.worst_limit = r.status.limit;
      }
    }
    list += (list.empty() ? "" : "; ") + r.status.detail;
  }
  if (!waiting.empty()) {
    // Not NOMINAL before every required stream and heartbeat was seen once: nothing may arm on
    // a monitor that has not discovered the graph yet (docs/safety.md, "Start-up").
    if (state_ == SafetyState::kWarning) {
      d.cause |= waiting_rules_;
      if (d.worst_rule == kNoRule) {
        for (const SafetyRule r : {SafetyRule::kLiveness, SafetyRule::kStaleData, SafetyRule::kEstimator}) {
          if ((waiting_rules_ & rule_bit(r)) == 0) continue;
          d.worst_rule = static_cast<std::uint8_t>(r);
          break;
        }
      }
    }
    d.violated |= waiting_rules_;
    // A cause only of a WARNING; above it (FAILSAFE for another rule) it is listed after the causes.
    std::string& list = state_ == SafetyState::kWarning ? causes : others;
    list += (list.empty() ? "" : "; ") + waiting;
  }
  if (state_ == SafetyState::kNominal) {
    d.reason = others;
  } else if (!causes.empty()) {
    d.reason = fmt::format("{}: {}", state_name(state_), causes);
    if (!others.empty()) d.reason += "; " + others;
    held_reason_ = d.reason;
  } else {
    d.reason =
        fmt::format("{} {} ({})", state_name(state_), latched ? "latched" : "held for min_dwell_s", held_reason_);
    if (!others.empty()) d.reason += "; now: " + others;
  }
  return d;
}

}  // namespace antiswing::safety
