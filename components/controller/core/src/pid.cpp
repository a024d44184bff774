#include "antiswing/control/pid.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "antiswing/math/rotation.hpp"

namespace antiswing::control {

void visit_config(config::Visitor& v, PidParams& c) {
  using config::field;
  field(v, "pos_p", c.pos_p, {.unit = "1/s", .min = 0.0, .max = 100.0, .description = "position P"});
  field(v, "vel_p", c.vel_p, {.unit = "1/s", .min = 0.0, .max = 100.0, .description = "velocity P"});
  field(v, "vel_i", c.vel_i, {.unit = "1/s^2", .min = 0.0, .max = 100.0, .description = "velocity I"});
  field(v, "vel_d", c.vel_d, {.unit = "-", .min = 0.0, .max = 10.0, .description = "velocity D (on measured v)"});
  field(v, "vel_max", c.vel_max, {.unit = "m/s", .min = 0.1, .max = 20.0, .description = "velocity set-point limit"});
  field(v, "vel_i_limit", c.vel_i_limit,
        {.unit = "m/s^2", .min = 0.0, .max = 20.0, .description = "velocity integral limit"});
  field(v, "d_filter", c.d_filter, {.unit = "s", .min = 0.0, .max = 1.0, .description = "D-term filter time constant"});
  field(v, "att_p", c.att_p, {.unit = "1/s", .min = 0.0, .max = 100.0, .description = "attitude P (Euler angles)"});
  field(v, "rate_max", c.rate_max,
        {.unit = "rad/s", .min = 0.1, .max = 50.0, .description = "Euler-rate set-point limit"});
  field(v, "rate_p", c.rate_p, {.unit = "1/s", .min = 0.0, .max = 1000.0, .description = "rate P"});
  field(v, "rate_i", c.rate_i, {.unit = "1/s^2", .min = 0.0, .max = 1000.0, .description = "rate I"});
  field(v, "rate_i_limit", c.rate_i_limit,
        {.unit = "rad/s^2", .min = 0.0, .max = 100.0, .description = "rate integral limit"});
  field(v, "mass", c.mass, {.unit = "kg", .min = 0.01, .max = 50.0, .description = "nominal M_q + m_L"});
  field(v, "inertia", c.inertia,
        {.unit = "kg m^2", .min = 1e-5, .max = 10.0, .description = "nominal inertia diagonal"});
  field(v, "swing_rate_gain", c.swing_rate_gain,
        {.unit = "m/(s rad)", .min = 0.0, .max = 100.0, .description = "optional swing-rate feedback (0 = none)"});
  field(v, "swing_sign", c.swing_sign,
        {.unit = "-", .description = "sign of the swing-rate feedback", .allowed = config::kSigns});
  field(v, "cascade", c.cascade, "thrust vector -> u1, roll/pitch set-points");
}

PidController::PidController(const PidParams& p) : p_(p) { reset(); }

void PidController::reset() {
  vel_int_.setZero();
  rate_int_.setZero();
  v_prev_.setZero();
  dv_filt_.setZero();
  first_ = true;
  const auto rejected = status_.rejected_inputs;
  status_ = ControllerStatus{};
  status_.rejected_inputs = rejected;
}

std::optional<Wrench> PidController::update(const State8& x, const Setpoint& sp, double dt,
                                            const SaturationFeedback& sat) {
  if (!inputs_finite(x, sp, dt)) {
    ++status_.rejected_inputs;
    return std::nullopt;
  }
  const bool freeze = sat.any();
  const Vector3d p = x.q.head<3>(), v = x.qd.head<3>();
  if (first_) {
    v_prev_ = v;
    first_ = false;
  }
  const double alpha = p_.d_filter > 0.0 ? dt / (p_.d_filter + dt) : 1.0;
  dv_filt_ += alpha * ((v - v_prev_) / dt - dv_filt_);
  v_prev_ = v;

  Vector3d v_sp;
  for (int i = 0; i < 3; ++i) v_sp(i) = p_.pos_p[static_cast<std::size_t>(i)] * (sp.p_WB(i) - p(i));
  if (v_sp.norm() > p_.vel_max) v_sp *= p_.vel_max / v_sp.norm();
  const Vector3d ev = v_sp - v;
  Vector3d a_sp;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!freeze) vel_int_(i) = std::clamp(vel_int_(i) + p_.vel_i[k] * ev(i) * dt, -p_.vel_i_limit, p_.vel_i_limit);
    a_sp(i) = p_.vel_p[k] * ev(i) + vel_int_(i) - p_.vel_d[k] * dv_filt_(i);
  }
  a_sp.x() += p_.swing_rate_gain * p_.swing_sign * x.qd(idx::kAlphaX);
  a_sp.y() += p_.swing_rate_gain * p_.swing_sign * x.qd(idx::kAlphaY);
  const Vector3d F = p_.mass * (a_sp + Vector3d(0.0, 0.0, math::kGravity));
  const double phi = x.q(idx::kPhi), theta = x.q(idx::kTheta), psi = x.q(idx::kPsi);
  const CascadeOutput c = force_to_attitude(F, psi, math::R_WB(phi, theta, psi), p_.cascade);

  const Vector3d eta = x.q.segment<3>(idx::kPhi), etad = x.qd.segment<3>(idx::kPhi);
  Vector3d e_att(c.phi_d - eta(0), c.theta_d - eta(1), math::wrap_pi(sp.psi - eta(2)));
  Vector3d acc;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double rate_sp = std::clamp(p_.att_p[k] * e_att(i), -p_.rate_max, p_.rate_max);
    const double er = rate_sp - etad(i);
    if (!freeze) rate_int_(i) = std::clamp(rate_int_(i) + p_.rate_i[k] * er * dt, -p_.rate_i_limit, p_.rate_i_limit);
    acc(i) = p_.rate_p[k] * er + rate_int_(i);
  }
  const Matrix3d W = math::euler_rate_to_body_rate(phi, theta);
  const Vector3d J(p_.inertia[0], p_.inertia[1], p_.inertia[2]);
  const Vector3d w = W * etad;
  Wrench out;
  out.u1 = c.u1;
  out.tau_B = J.cwiseProduct(W * acc) + w.cross(J.cwiseProduct(w));

  ++status_.steps;
  status_.adaptation_frozen = freeze;
  status_.attitude_desired = Vector3d(c.phi_d, c.theta_d, sp.psi);
  return out;
}

}  // namespace antiswing::control
