#include "antiswing/control/flight_rules.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace antiswing::control {
namespace {

std::uint64_t to_ns_u(double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); }

bool within(double v, double lim) { return std::isfinite(v) && std::abs(v) <= lim; }

}  // namespace

const char* to_string(FlightMode m) {
  switch (m) {
    case FlightMode::kTrack: return "TRACK";
    case FlightMode::kFailsafe: return "FAILSAFE";
    case FlightMode::kKill: return "KILL";
  }
  return "?";
}

const char* to_string(StateVerdict v) {
  switch (v) {
    case StateVerdict::kAccepted: return "accepted";
    case StateVerdict::kDuplicate: return "repeated timestamp_sample";
    case StateVerdict::kTooSoon: return "closer than min_dt_s to the last accepted state";
    case StateVerdict::kNonFinite: return "vehicle/state with NaN/inf";
    case StateVerdict::kInvalid: return "vehicle/state with valid = false";
    case StateVerdict::kImplausible: return "implausible vehicle/state (outside the plausibility gate)";
    case StateVerdict::kFuture: return "vehicle/state stamped in the future (beyond max_future_s)";
    case StateVerdict::kTooOld: return "vehicle/state stamped too long ago (beyond max_age_s)";
    case StateVerdict::kOutOfOrder: return "vehicle/state older than the last accepted one";
  }
  return "?";
}

bool is_rejection(StateVerdict v) {
  return v != StateVerdict::kAccepted && v != StateVerdict::kDuplicate && v != StateVerdict::kTooSoon;
}

void visit_config(config::Visitor& v, StateLimits& l) {
  using config::field;
  field(v, "position_m", l.position_m,
        {.unit = "m", .min = 0.1, .max = 1e4, .description = "largest plausible abs(x), abs(y), abs(z)"});
  field(v, "tilt_rad", l.tilt_rad,
        {.unit = "rad", .min = 0.05, .max = 3.1416, .description = "largest plausible abs(phi), abs(theta)"});
  field(
      v, "yaw_rad", l.yaw_rad,
      {.unit = "rad", .min = 3.1416, .max = 1e4, .description = "largest plausible abs(psi) (unwrapped yaw allowed)"});
  field(v, "swing_rad", l.swing_rad,
        {.unit = "rad", .min = 0.05, .max = 3.1416, .description = "largest plausible abs(alpha_x), abs(alpha_y)"});
  field(v, "velocity_mps", l.velocity_mps,
        {.unit = "m/s", .min = 0.1, .max = 1e3, .description = "largest plausible abs(xd), abs(yd), abs(zd)"});
  field(
      v, "rate_radps", l.rate_radps,
      {.unit = "rad/s", .min = 0.1, .max = 1e3, .description = "largest plausible angular rate (attitude and swing)"});
}

bool plausible(const State8& x, const StateLimits& l) {
  for (int i = 0; i < 3; ++i) {
    if (!within(x.q(i), l.position_m) || !within(x.qd(i), l.velocity_mps)) return false;
  }
  if (!within(x.q(idx::kPhi), l.tilt_rad) || !within(x.q(idx::kPhi + 1), l.tilt_rad)) return false;
  if (!within(x.q(idx::kPsi), l.yaw_rad)) return false;
  if (!within(x.q(idx::kAlphaX), l.swing_rad) || !within(x.q(idx::kAlphaY), l.swing_rad)) return false;
  for (int i = 3; i < 8; ++i) {
    if (!within(x.qd(i), l.rate_radps)) return false;
  }
  return true;
}

bool plausible(const Wrench& w, const OutputLimits& l) {
  return within(w.u1, l.thrust_n) && within(w.tau_B.x(), l.torque_nm) && within(w.tau_B.y(), l.torque_nm) &&
         within(w.tau_B.z(), l.torque_nm);
}

bool finite(const ControllerStatus& s) {
  return std::isfinite(s.rho) && std::isfinite(s.gamma) && std::isfinite(s.r_norm) && std::isfinite(s.xi_norm) &&
         std::all_of(s.kappa_hat.begin(), s.kappa_hat.end(), [](double k) { return std::isfinite(k); }) &&
         std::isfinite(s.gravity_estimate) && std::isfinite(s.cable_length) && s.attitude_desired.allFinite();
}

FlightRules::FlightRules(const FlightRulesParams& p) : params_(p) {
  const bool ok = p.rate_hz > 0.0 && p.state_timeout_s > 0.0 && p.min_dt_s > 0.0 && p.min_dt_s < p.max_dt_s &&
                  std::isfinite(p.max_dt_s) && p.max_future_s >= 0.0 && p.max_age_s > 0.0 &&
                  std::isfinite(p.max_future_s) && std::isfinite(p.max_age_s) && p.failsafe_descent_rate > 0.0 &&
                  std::isfinite(p.failsafe_landing_height);
  if (!ok) throw std::invalid_argument("FlightRules: need 0 < min_dt_s < max_dt_s and positive finite bounds");
}

bool FlightRules::safety(std::uint8_t level) {
  FlightMode m = FlightMode::kFailsafe;  // FAILSAFE and any unknown value: the cautious reading
  if (level == 0 || level == 1) m = FlightMode::kTrack;
  if (level == 3) m = FlightMode::kKill;
  if (m == mode_) return false;
  if (m == FlightMode::kFailsafe) hold_.reset();  // latch at the next accepted state
  mode_ = m;
  return m == FlightMode::kKill;
}

std::int64_t FlightRules::silence_ns(std::int64_t t_ns) const {
  const std::int64_t ref = have_state_ ? last_accept_t_ns_ : start_t_ns_.value_or(t_ns);
  return t_ns - ref;
}

bool FlightRules::update(std::int64_t t_ns) {
  if (!start_t_ns_) start_t_ns_ = t_ns;
  if (!stale_ && silence_ns(t_ns) > static_cast<std::int64_t>(to_ns_u(params_.state_timeout_s))) {
    stale_ = true;
    return true;
  }
  return false;
}

Setpoint FlightRules::failsafe_setpoint(const State8& x, std::uint64_t ts, bool& latched_now) {
  if (!hold_) {
    Setpoint h;
    h.p_WB = x.q.head<3>();
    h.psi = x.q(idx::kPsi);
    hold_ = h;
    hold_ts_ = ts;
    latched_now = true;
  }
  Setpoint sp = *hold_;
  const double z0 = hold_->p_WB.z();
  const double elapsed = static_cast<double>(ts - hold_ts_) * 1e-9;  // s; ts >= hold_ts_ (ordered)
  const double z = std::max(params_.failsafe_landing_height, z0 - params_.failsafe_descent_rate * elapsed);
  sp.p_WB.z() = std::min(z, z0);
  return sp;
}

StateDecision FlightRules::on_state(std::int64_t t_ns, std::uint64_t ts, const State8& x, bool valid,
                                    const Setpoint& tracked) {
  if (!start_t_ns_) start_t_ns_ = t_ns;
  StateDecision d;
  const std::uint64_t t = t_ns > 0 ? static_cast<std::uint64_t>(t_ns) : 0;
  const std::uint64_t fut = to_ns_u(params_.max_future_s), age = to_ns_u(params_.max_age_s);
  if (have_state_ && ts == last_ts_) {
    d.verdict = StateVerdict::kDuplicate;
  } else if (!x.q.allFinite() || !x.qd.allFinite()) {
    d.verdict = StateVerdict::kNonFinite;
  } else if (!valid) {
    d.verdict = StateVerdict::kInvalid;
  } else if (!plausible(x, params_.limits)) {
    d.verdict = StateVerdict::kImplausible;
  } else if (ts > t && ts - t > fut) {  // written so that no sum can overflow (ts up to UINT64_MAX)
    d.verdict = StateVerdict::kFuture;
  } else if (ts < t && t - ts > age) {
    d.verdict = StateVerdict::kTooOld;
  } else if (have_state_ && ts < last_ts_) {
    d.verdict = StateVerdict::kOutOfOrder;
  } else if (have_state_ && static_cast<double>(ts - last_ts_) * 1e-9 < params_.min_dt_s) {
    d.verdict = StateVerdict::kTooSoon;
  }
  if (d.verdict != StateVerdict::kAccepted) return d;

  double dt = have_state_ ? static_cast<double>(ts - last_ts_) * 1e-9 : 1.0 / params_.rate_hz;  // s
  dt = std::max(dt, params_.min_dt_s);  // the first state's 1/rate_hz obeys the same bounds
  if (dt > params_.max_dt_s) {
    dt = params_.max_dt_s;
    d.dt_clamped = true;
  }
  d.dt = dt;
  have_state_ = true;
  last_ts_ = ts;
  last_accept_t_ns_ = t_ns;
  if (stale_) {
    stale_ = false;
    d.fresh_again = true;
  }
  if (mode_ == FlightMode::kKill) return d;  // bookkept, the core rests
  d.step_core = true;
  d.setpoint = mode_ == FlightMode::kFailsafe ? failsafe_setpoint(x, ts, d.failsafe_latched) : tracked;
  return d;
}

}  // namespace antiswing::control
