#include "antiswing/tools/estimated_state_source.hpp"

#include <cmath>
#include <stdexcept>

#include "antiswing/math/rotation.hpp"

namespace antiswing::tools {
namespace {

std::int64_t ns(double t) { return static_cast<std::int64_t>(std::llround(t * 1e9)); }

estimator::EstimatorParams adapted(estimator::EstimatorParams p, const sim::SensorConfig& s) {
  if (!s.swing.enabled) p.require_swing = false;
  return p;
}

}  // namespace

EstimatedStateSource::EstimatedStateSource(const estimator::EstimatorParams& params, const sim::SensorConfig& sensors)
    : params_(adapted(params, sensors)), sensors_(sensors), core_(params_) {
  if (!sensors.mocap.enabled || !sensors.imu.enabled)
    throw std::invalid_argument("estimated state needs the scenario's mocap and IMU enabled (or use --state truth)");
}

void EstimatedStateSource::reset() {
  core_ = estimator::Estimator(params_);
  now_ns_ = 0;
  truth_ = State8{};
}

Vector2d EstimatedStateSource::counts_to_beta(const std::array<int, 2>& counts) const {
  const double full = std::ldexp(1.0, sensors_.swing.adc_bits) - 1.0;
  const double span = sensors_.swing.span_deg * math::kDegToRad;
  return Vector2d((2.0 * counts[0] / full - 1.0) * span, (2.0 * counts[1] / full - 1.0) * span);
}

void EstimatedStateSource::observe(const sim::Simulation& sim) {
  now_ns_ = ns(sim.time());
  truth_ = sim.truth();
  if (const auto& m = sim.imu()) core_.add_imu({ns(m->t_sample), m->gyro_B, m->accel_B});
  if (const auto& m = sim.mocap()) {
    if (m->tracking_valid) {
      core_.add_pose({ns(m->t_sample), m->p_WB, m->q_WB});
    } else {
      core_.note_pose_dropout();
    }
  }
  if (const auto& s = sim.swing()) core_.add_swing_body(ns(s->t_sample), counts_to_beta(s->counts));
}

std::optional<State8> EstimatedStateSource::state() const {
  const auto e = core_.estimate(now_ns_);
  if (!e || !e->valid) return std::nullopt;
  State8 x = e->x;
  if (!sensors_.swing.enabled) {
    x.q.tail<2>() = truth_.q.tail<2>();
    x.qd.tail<2>() = truth_.qd.tail<2>();
  }
  return x;
}

}  // namespace antiswing::tools
