#include "antiswing/tools/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "antiswing/math/rotation.hpp"

namespace antiswing::tools {

double push_end(const sim::Scenario& scenario) {
  double end = std::numeric_limits<double>::quiet_NaN();
  for (const auto& e : scenario.events)
    if (e.kind == sim::EventKind::kPush && !(e.t + e.duration <= end)) end = e.t + e.duration;
  return end;
}

bool is_disturbance(const sim::TimelineEvent& e) {
  return e.kind == sim::EventKind::kPush || e.kind == sim::EventKind::kBodyPush || e.kind == sim::EventKind::kGust ||
         e.kind == sim::EventKind::kClasp || e.kind == sim::EventKind::kUnclasp;
}

namespace {
double event_end(const sim::TimelineEvent& e) {
  return (e.kind == sim::EventKind::kClasp || e.kind == sim::EventKind::kUnclasp) ? e.t : e.t + e.duration;
}
}  // namespace

double last_disturbance_end(const sim::Scenario& scenario) {
  double end = std::numeric_limits<double>::quiet_NaN();
  for (const auto& e : scenario.events)
    if (is_disturbance(e) && !(event_end(e) <= end)) end = event_end(e);
  return end;
}

double first_disturbance_start(const sim::Scenario& scenario) {
  double start = std::numeric_limits<double>::quiet_NaN();
  for (const auto& e : scenario.events)
    if (is_disturbance(e) && !(e.t >= start)) start = e.t;
  return start;
}

std::string divergence_reason(const State8& x) {
  const double lim = 90.0 * math::kDegToRad;
  if (!x.q.allFinite() || !x.qd.allFinite()) return "non-finite state";
  if (std::abs(x.q(idx::kPhi)) > lim || std::abs(x.q(idx::kTheta)) > lim) return "tilt > 90 deg";
  if (std::abs(x.q(idx::kAlphaX)) > lim || std::abs(x.q(idx::kAlphaY)) > lim) return "swing > 90 deg";
  if (x.q(idx::kZ) < 0.0) return "ground (z < 0)";
  return {};
}

Errors errors(const State8& x, const Setpoint& sp) {
  Errors e;
  e.e_p = x.q.head<3>() - sp.p_WB;
  e.att = Vector3d(x.q(idx::kPhi), x.q(idx::kTheta), math::wrap_pi(x.q(idx::kPsi) - sp.psi));
  e.swing = x.q.tail<2>();
  return e;
}

MetricsAccumulator::MetricsAccumulator(const sim::Scenario& scenario, const Vector4d& omega_hover)
    : omega_hover_(omega_hover),
      t_push_end_(last_disturbance_end(scenario)),
      t_push_start_(std::numeric_limits<double>::quiet_NaN()),
      t_first_end_(std::numeric_limits<double>::quiet_NaN()) {
  for (const auto& e : scenario.events)
    if (is_disturbance(e) && !(e.t >= t_push_start_)) {
      t_push_start_ = e.t;
      t_first_end_ = event_end(e);
    }
}

void MetricsAccumulator::add(double t, const Errors& e, const Vector4d& rotor_speeds) {
  for (int i = 0; i < 3; ++i) {
    s_pos_[static_cast<std::size_t>(i)] += e.e_p(i) * e.e_p(i);
    s_att_[static_cast<std::size_t>(i)] += e.att(i) * e.att(i);
  }
  for (int i = 0; i < 2; ++i) s_sw_[static_cast<std::size_t>(i)] += e.swing(i) * e.swing(i);
  s_eff_ += (rotor_speeds - omega_hover_).squaredNorm() / 4.0;
  ++n_;
  // Swing reference: its mean over the 1 s before the push (the equilibrium in the wind).
  if (t < t_push_start_ && t >= t_push_start_ - 1.0) {
    ref_sum_ += e.swing;
    swing_ref_ = ref_sum_ / static_cast<double>(++n_ref_);
  }
  const double sw_deg = e.swing.norm() * math::kRadToDeg;
  if (t >= t_push_start_) m_.peak_swing_deg = std::max(m_.peak_swing_deg, sw_deg);
  const double dev_deg = (e.swing - swing_ref_).norm() * math::kRadToDeg;
  if (dev_deg > kSettleDeg) last_above_ = t;
  if (t >= t_first_end_) {
    s_res_ += dev_deg * dev_deg;
    ++n_res_;
  }
}

void MetricsAccumulator::diverge(double t, const std::string& reason) {
  m_.diverged = true;
  m_.t_diverged = t;
  m_.divergence_reason = reason;
}

Metrics MetricsAccumulator::finish(double duration, std::uint64_t rejected_states,
                                   std::uint64_t saturated_steps) const {
  Metrics m = m_;
  m.duration = duration;
  m.saturated_steps = saturated_steps;
  const double N = std::max<double>(1.0, static_cast<double>(n_));
  for (std::size_t i = 0; i < 3; ++i) {
    m.rms_pos[i] = std::sqrt(s_pos_[i] / N);
    m.rms_att_deg[i] = std::sqrt(s_att_[i] / N) * math::kRadToDeg;
  }
  for (std::size_t i = 0; i < 2; ++i) m.rms_swing_deg[i] = std::sqrt(s_sw_[i] / N) * math::kRadToDeg;
  m.effort = std::sqrt(s_eff_ / N);
  m.residual_swing_deg = n_res_ ? std::sqrt(s_res_ / static_cast<double>(n_res_)) : 0.0;
  m.rejected_states = rejected_states;
  // Settled: below 2 deg from some time after the push on, and for at least the last 1 s.
  if (!m.diverged && std::isfinite(t_push_end_) && last_above_ < m.duration - 1.0) {
    m.settled = true;
    m.settling_time = std::max(0.0, last_above_ - t_push_end_);
  }
  return m;
}

WindFloor::WindFloor(double payload_mass, double cable_length, double drag_quad)
    : mass_(payload_mass), omega_(0.0), drag_(drag_quad) {
  if (!(payload_mass > 0.0 && cable_length > 0.0 && drag_quad >= 0.0))
    throw std::invalid_argument("WindFloor: payload mass > 0, cable length > 0, drag >= 0");
  omega_ = std::sqrt(math::kGravity / cable_length);
}

Vector2d WindFloor::equilibrium(const Vector3d& wind_W) const {
  // The cable pulls along the payload's offset; at rest it balances gravity and the drag of the
  // air moving past it, so the offset points along F = m g (0, 0, -1) + k |w| w.
  const Vector3d f = Vector3d(0.0, 0.0, -mass_ * math::kGravity) + drag_ * wind_W.norm() * wind_W;
  const Vector3d d = f.normalized();
  return {std::atan2(d.x(), -d.z()), std::asin(std::clamp(d.y(), -1.0, 1.0))};
}

Vector2d WindFloor::step(double dt, const Vector3d& wind_W) {
  const Vector2d eq = equilibrium(wind_W);
  if (!started_) {
    started_ = true;
    y_ = eq;
    yd_.setZero();
    return y_;
  }
  // y'' = w0^2 (eq - y) - 2 w0 y' (critically damped), semi-implicit Euler (w0 dt << 1).
  yd_ += dt * (omega_ * omega_ * (eq - y_) - 2.0 * omega_ * yd_);
  y_ += dt * yd_;
  return y_;
}

}  // namespace antiswing::tools
