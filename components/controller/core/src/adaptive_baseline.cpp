#include "antiswing/control/adaptive_baseline.hpp"

#include <algorithm>
#include <cmath>

#include "antiswing/math/rotation.hpp"

namespace antiswing::control {

void visit_config(config::Visitor& v, AdaptiveBaselineParams& c) {
  using config::field;
  field(v, "kp", c.kp, {.unit = "N/m", .min = 0.0, .max = 1e4, .description = "Kp of the composite error, per axis"});
  field(v, "kd", c.kd, {.unit = "N s/m", .min = 0.0, .max = 1e4, .description = "Kd of the composite error, per axis"});
  field(v, "lambda_s", c.lambda_s,
        {.unit = "-", .min = -2.0, .max = 2.0, .description = "weight of the payload offset in the composite error"});
  field(v, "cable_length", c.cable_length,
        {.unit = "m", .min = 0.01, .max = 10.0, .description = "nominal cable length"});
  field(v, "theta_hat0", c.theta_hat0,
        {.unit = "N", .min = 0.0, .max = 500.0, .description = "initial gravity estimate"});
  field(v, "k_theta", c.k_theta, {.unit = "N/m", .min = 0.0, .max = 1e4, .description = "adaptation gain"});
  field(v, "c_theta", c.c_theta,
        {.unit = "1/s", .min = 0.0, .max = 1e3, .description = "error weight in the adaptation"});
  field(v, "theta_min", c.theta_min, {.unit = "N", .min = 0.0, .max = 500.0, .description = "projection lower bound"});
  field(v, "theta_max", c.theta_max, {.unit = "N", .min = 0.0, .max = 500.0, .description = "projection upper bound"});
  field(v, "cascade", c.cascade, "F_W -> u1, roll/pitch set-points");
  field(v, "attitude", c.attitude, "inner attitude PD");
}

AdaptiveBaselineController::AdaptiveBaselineController(const AdaptiveBaselineParams& p) : p_(p) { reset(); }

void AdaptiveBaselineController::reset() {
  theta_hat_ = std::clamp(p_.theta_hat0, p_.theta_min, p_.theta_max);
  const auto rejected = status_.rejected_inputs;
  status_ = ControllerStatus{};
  status_.rejected_inputs = rejected;
  status_.gravity_estimate = theta_hat_;
}

std::optional<Wrench> AdaptiveBaselineController::update(const State8& x, const Setpoint& sp, double dt,
                                                         const SaturationFeedback& sat) {
  if (!inputs_finite(x, sp, dt)) {
    ++status_.rejected_inputs;
    return std::nullopt;
  }
  const double ax = x.q(idx::kAlphaX), ay = x.q(idx::kAlphaY);
  const double axd = x.qd(idx::kAlphaX), ayd = x.qd(idx::kAlphaY);
  const double L = p_.cable_length * p_.lambda_s;
  const Vector3d s(std::sin(ax) * std::cos(ay), std::sin(ay), 0.0);
  const Vector3d sd(std::cos(ax) * std::cos(ay) * axd - std::sin(ax) * std::sin(ay) * ayd, std::cos(ay) * ayd, 0.0);
  const Vector3d eta = x.q.head<3>() - sp.p_WB + L * s;
  const Vector3d etad = x.qd.head<3>() + L * sd;
  Vector3d F;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    F(i) = -p_.kp[k] * eta(i) - p_.kd[k] * etad(i);
  }
  F.z() += theta_hat_;
  const double phi = x.q(idx::kPhi), theta = x.q(idx::kTheta), psi = x.q(idx::kPsi);
  const CascadeOutput c = force_to_attitude(F, psi, math::R_WB(phi, theta, psi), p_.cascade);
  Wrench w;
  w.u1 = c.u1;
  w.tau_B = attitude_pd(x, Vector3d(c.phi_d, c.theta_d, sp.psi), p_.attitude);

  const double th_dot = -p_.k_theta * (etad.z() + p_.c_theta * eta.z());
  const bool freeze = sat.any() && ((th_dot > 0.0 && sat.thrust) || (th_dot > 0.0 && sat.roll_pitch));
  if (!freeze) theta_hat_ = std::clamp(theta_hat_ + th_dot * dt, p_.theta_min, p_.theta_max);

  ++status_.steps;
  status_.adaptation_frozen = freeze;
  status_.attitude_desired = Vector3d(c.phi_d, c.theta_d, sp.psi);
  status_.gravity_estimate = theta_hat_;
  return w;
}

}  // namespace antiswing::control
