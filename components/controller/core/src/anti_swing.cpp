#include "antiswing/control/anti_swing.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "antiswing/math/rotation.hpp"

namespace antiswing::control {
namespace {

Vector6d to_vec(const std::array<double, 6>& a) { return Eigen::Map<const Vector6d>(a.data()); }

}  // namespace

void visit_config(config::Visitor& v, UnusedThesisGains& c) {
  using config::field;
  field(v, "eta", c.eta,
        {.unit = "-", .min = -1e6, .max = 1e6, .description = "eta_0..2 of 3.0.2 (used by no equation)"});
  field(v, "zeta", c.zeta,
        {.unit = "-", .min = -1e6, .max = 1e6, .description = "zeta_0..2 of 3.0.2 (used by no equation)"});
  field(v, "gamma_0", c.gamma_0, {.unit = "-", .min = -1e6, .max = 1e6, .description = "gamma_0 of 3.0.2 (unused)"});
  field(v, "gamma_2", c.gamma_2, {.unit = "-", .min = -1e6, .max = 1e6, .description = "gamma_2 of 3.0.2 (unused)"});
}

void visit_config(config::Visitor& v, AntiSwingParams& c) {
  using config::field;
  field(v, "upsilon_a", c.upsilon_a,
        {.unit = "s (pos rows) / s (att rows)", .min = 1e-4, .max = 1e4, .description = "Upsilon_a diagonal, (2.6)"});
  field(v, "gamma_a", c.gamma_a, {.unit = "-", .min = 1e-4, .max = 1e5, .description = "Gamma_a diagonal, (2.6)"});
  field(v, "upsilon_u", c.upsilon_u,
        {.unit = "m s/rad",
         .min = 0.0,
         .max = 1e4,
         .description = "Upsilon_u entries (x, alpha_x), (y, alpha_y), (2.6)"});
  field(
      v, "gamma_u", c.gamma_u,
      {.unit = "m/rad",
       .min = -1e5,
       .max = 1e5,
       .description = "Gamma_u entries (x, alpha_x), (y, alpha_y), (2.6); < 0: phase lead of the swing terms (2.6')"});
  field(v, "lambda", c.lambda, {.unit = "1/s", .min = 1e-4, .max = 1e4, .description = "Lambda diagonal, (2.8)"});
  field(v, "b_hat", c.b_hat,
        {.unit = "see b_hat_reading", .min = 1e-6, .max = 1e4, .description = "b_hat diagonal (3.0.2)"});
  config::choice(v, "b_hat_reading", c.b_hat_reading, kBHatReadingNames,
                 "tau = b_hat^-1 v (inverse, verbatim) or tau = diag(b_hat) Upsilon_a^-1 v (nominal mass/inertia)");
  field(v, "E", c.E, {.unit = "-", .min = 0.0, .max = 0.99, .description = "bound of (2.9)"});
  field(v, "beta", c.beta, {.unit = "-", .min = 0.0, .max = 1e3, .description = "leakage of (2.20a)"});
  field(v, "gamma_1", c.gamma_1, {.unit = "-", .min = 0.0, .max = 1e3, .description = "(2.20b)"});
  field(v, "nu", c.nu, {.unit = "1/s", .min = 0.0, .max = 1e3, .description = "(2.20b)"});
  field(v, "eps", c.eps, {.unit = "-", .min = 1e-9, .max = 1e3, .description = "smoothing of Remark 3"});
  field(v, "kappa_hat0", c.kappa_hat0, {.unit = "-", .min = 0.0, .max = 1e3, .description = "kappa_hat_i(0), (2.20d)"});
  field(v, "gamma0", c.gamma0, {.unit = "-", .min = 0.0, .max = 1e3, .description = "gamma(0), (2.20d)"});
  field(v, "use_gamma", c.use_gamma, "false: gamma held at 0 (the thesis's 'proposed without gamma')");
  field(v, "swing_scale", c.swing_scale,
        {.unit = "1/rad",
         .min = 1e-3,
         .max = 1e3,
         .description = "|s_u|: swing angles in r and S_r multiplied by it (57.2958: degrees)"});
  field(v, "swing_sign", c.swing_sign,
        {.unit = "-", .description = "+1 or -1: sign of alpha in r", .allowed = config::kSigns});
  field(v, "gravity_ff_mass", c.gravity_ff_mass,
        {.unit = "kg",
         .min = 0.0,
         .max = 50.0,
         .description = "NOMINAL (M_q + m_L) of the gravity term on tau_z, m_hat(0) of (2.8'); 0 = none"});
  field(v, "kappa_max", c.kappa_max,
        {.unit = "-", .min = 0.0, .max = 1e9, .description = "safety clamp of kappa_hat_i"});
  field(v, "rho_max", c.rho_max,
        {.unit = "-",
         .min = 0.0,
         .max = 1e9,
         .description = "bound of the robust gain rho (2.19'): ||Delta_tau|| <= rho_max; 0 = none (printed law)"});
  field(v, "freeze_on_saturation", c.freeze_on_saturation, "adaptive gains do not grow while the mixer saturates");
  field(v, "sigma", c.sigma,
        {.unit = "1/s",
         .min = 0.0,
         .max = 1e3,
         .description = "sigma-modification leakage of kappa_hat_i (2.20a'); 0 = printed law"});
  field(v, "r_dead_zone", c.r_dead_zone,
        {.unit = "units of r",
         .min = 0.0,
         .max = 1e3,
         .description = "dead zone on ||r|| in the kappa_hat law (2.20a'); 0 = none"});
  field(v, "mass_adapt_gain", c.mass_adapt_gain,
        {.unit = "kg s/m^2",
         .min = 0.0,
         .max = 1e3,
         .description = "k_m of the adaptive gravity term (2.8'); 0 = fixed feed-forward"});
  field(v, "mass_leak", c.mass_leak,
        {.unit = "1/s", .min = 0.0, .max = 1e3, .description = "leakage of m_hat toward gravity_ff_mass (2.8')"});
  field(v, "mass_min", c.mass_min,
        {.unit = "kg", .min = 0.0, .max = 50.0, .description = "projection: lower bound of m_hat"});
  field(v, "mass_max", c.mass_max,
        {.unit = "kg", .min = 0.0, .max = 50.0, .description = "projection: upper bound of m_hat"});
  field(v, "robust_adaptive", c.robust_adaptive,
        "false: Delta_tau = 0 and no adaptation (the anti_swing_linear ablation)");
  config::choice(v, "attitude_loop", c.attitude_loop, kAttitudeLoopNames,
                 "thesis_rows: attitude torques from the attitude rows of (2.6)-(2.8) (printed law); inner_pd: the "
                 "translational rows are the outer loop over the inner attitude PD 'attitude' (2.8'')");
  field(v, "attitude", c.attitude, "inner attitude PD, used when attitude_loop = inner_pd");
  field(v, "swing_schedule", c.swing_schedule,
        "(2.6'''): upsilon_u, gamma_u (optionally lambda, gamma_a of x, y) over the cable length, read at its online "
        "estimate; empty: fixed gains");
  field(v, "cascade", c.cascade, "tau_p -> u1, roll/pitch set-points");
  field(v, "unused", c.unused, "gains listed in 3.0.2 that chapter 2 does not use");
}

AntiSwingController::AntiSwingController(std::string name, const AntiSwingParams& p)
    : name_(std::move(name)), p_(p), cable_(p.swing_schedule.estimate) {
  check_schedule(p.swing_schedule);
  if (!(p.E >= 0.0 && p.E < 1.0)) throw std::invalid_argument("anti_swing: E must be in [0, 1)");
  if (std::abs(p.swing_sign) != 1.0) throw std::invalid_argument("anti_swing: swing_sign must be +1 or -1");
  Ya_ = to_vec(p.upsilon_a);
  Ga_ = to_vec(p.gamma_a);
  Lambda_ = to_vec(p.lambda);
  const Vector6d b = to_vec(p.b_hat);
  if ((Ya_.array() <= 0).any() || (Ga_.array() <= 0).any() || (Lambda_.array() <= 0).any() || (b.array() <= 0).any())
    throw std::invalid_argument("anti_swing: diagonal gains and b_hat must be > 0");
  if (!(p.mass_min <= p.gravity_ff_mass && p.gravity_ff_mass <= p.mass_max) && p.mass_adapt_gain > 0.0)
    throw std::invalid_argument("anti_swing: gravity_ff_mass must lie in [mass_min, mass_max]");
  gain_ = p.b_hat_reading == BHatReading::kInverse ? Vector6d(b.cwiseInverse()) : Vector6d(b.cwiseQuotient(Ya_));
  reset();
}

void AntiSwingController::reset() {
  kappa_hat_ = p_.kappa_hat0;
  gamma_ = p_.use_gamma ? p_.gamma0 : 0.0;
  m_hat_ = p_.gravity_ff_mass;
  phi_d_ = theta_d_ = 0.0;
  cable_.reset();
  apply_schedule();
  const auto rejected = status_.rejected_inputs;
  status_ = ControllerStatus{};
  status_.rejected_inputs = rejected;
  status_.kappa_hat = kappa_hat_;
  status_.gamma = gamma_;
  status_.gravity_estimate = m_hat_ * math::kGravity;
  status_.cable_length = cable_length_status();
}

void AntiSwingController::apply_schedule() {
  upsilon_u_ = p_.upsilon_u;
  gamma_u_ = p_.gamma_u;
  if (!scheduled()) return;
  const auto& s = p_.swing_schedule;
  const double L = cable_.estimate();
  const auto [yu, gu] = scheduled_swing_gains(s, L);
  upsilon_u_ = {yu, yu};
  gamma_u_ = {gu, gu};
  for (int i = 0; i < 2; ++i) {
    const auto k = static_cast<std::size_t>(i);
    Lambda_(i) = s.lambda.empty() ? p_.lambda[k] : schedule_at(s, s.lambda, L);
    Ga_(i) = s.gamma_a.empty() ? p_.gamma_a[k] : schedule_at(s, s.gamma_a, L);
  }
}

void AntiSwingController::assume_cable_length(double length) {
  cable_.assume(length);
  apply_schedule();
  status_.cable_length = cable_length_status();
}

AntiSwingTerms AntiSwingController::evaluate(const State8& x, const Vector6d& qa_desired) const {
  AntiSwingTerms t;
  t.e_a = x.q.head<6>() - qa_desired;
  t.e_a(idx::kPsi) = math::wrap_pi(t.e_a(idx::kPsi));
  t.ed_a = x.qd.head<6>();
  const double su = p_.swing_sign * p_.swing_scale;
  const Vector2d u = su * x.q.tail<2>();
  const Vector2d ud = su * x.qd.tail<2>();
  // Upsilon_u, Gamma_u: 6x2 with entries only at (x, alpha_x) and (y, alpha_y).
  Vector6d Yu_ud = Vector6d::Zero(), Gu_u = Vector6d::Zero(), Gu_ud = Vector6d::Zero();
  for (int i = 0; i < 2; ++i) {
    Yu_ud(i) = upsilon_u_[static_cast<std::size_t>(i)] * ud(i);
    Gu_u(i) = gamma_u_[static_cast<std::size_t>(i)] * u(i);
    Gu_ud(i) = gamma_u_[static_cast<std::size_t>(i)] * ud(i);
  }
  t.r = Ya_.cwiseProduct(t.ed_a) + Ga_.cwiseProduct(t.e_a) + Yu_ud + Gu_u;  // (2.6)
  t.S_r = Ga_.cwiseProduct(t.ed_a) + Gu_ud;                                 // after (2.7)
  if (p_.attitude_loop == AttitudeLoop::kInnerPd) {                         // (2.8''): the translational rows only
    t.r.tail<3>().setZero();
    t.S_r.tail<3>().setZero();
  }
  t.xi << t.e_a, x.q.tail<2>(), t.ed_a, x.qd.tail<2>();
  t.chi << x.q.tail<2>(), x.qd.tail<2>();
  const double xn = t.xi.norm();
  t.rho = (kappa_hat_[0] + kappa_hat_[1] * xn + kappa_hat_[2] * xn * xn + gamma_) / (1.0 - p_.E);   // (2.19)
  if (p_.rho_max > 0.0) t.rho = std::min(t.rho, p_.rho_max);                                        // (2.19')
  t.delta_tau = p_.robust_adaptive ? Vector6d(t.rho * t.r / std::sqrt(t.r.squaredNorm() + p_.eps))  // Remark 3
                                   : Vector6d(Vector6d::Zero());
  t.v = -Lambda_.cwiseProduct(t.r) - t.S_r - t.delta_tau;  // (2.8)
  t.tau = gain_.cwiseProduct(t.v);
  t.tau(idx::kZ) += m_hat_ * math::kGravity;  // (2.8'): m_hat = gravity_ff_mass unless adapted
  return t;
}

double AntiSwingController::gamma_step(double gamma, double xi_norm, double gamma_1, double nu, double dt) {
  const double x2 = xi_norm * xi_norm;
  const double a = 1.0 + gamma_1 * x2 * x2;
  if (!std::isfinite(a)) return 0.0;  // ||xi|| -> inf: gamma_inf = 0 and exp(-a dt) = 0
  const double g_inf = nu / a;
  return g_inf + (gamma - g_inf) * std::exp(-a * dt);
}

double AntiSwingController::kappa_step(double kappa, int i, double r_norm, double chi_norm, double xi_norm, double beta,
                                       double dt, double sigma) {
  const double xp = std::pow(xi_norm, i);
  const double c = (r_norm + chi_norm) * xp;
  const double a = beta * chi_norm * xp + sigma;
  if (!(a > 1e-12)) return kappa + c * dt;
  if (!std::isfinite(a) || !std::isfinite(c)) return kappa;  // no usable step
  const double k_inf = c / a;
  return k_inf + (kappa - k_inf) * std::exp(-a * dt);
}

std::optional<Wrench> AntiSwingController::update(const State8& x, const Setpoint& sp, double dt,
                                                  const SaturationFeedback& sat) {
  if (!inputs_finite(x, sp, dt)) {
    ++status_.rejected_inputs;
    return std::nullopt;
  }
  if (scheduled()) {  // (2.6'''): the estimate sees this state before the law
    cable_.update(x.q.tail<2>(), x.qd.tail<2>(), x.qd.head<3>(), dt);
    apply_schedule();
  }
  const double phi = x.q(idx::kPhi), theta = x.q(idx::kTheta), psi = x.q(idx::kPsi);
  const Matrix3d R = math::R_WB(phi, theta, psi);
  Vector6d qd;
  qd << sp.p_WB, phi_d_, theta_d_, sp.psi;
  // Pass 1: the translational rows give the cascade's roll/pitch set-points.
  const AntiSwingTerms t1 = evaluate(x, qd);
  const CascadeOutput c1 = force_to_attitude(t1.tau.head<3>(), psi, R, p_.cascade);
  qd(idx::kPhi) = c1.phi_d;
  qd(idx::kTheta) = c1.theta_d;
  phi_d_ = c1.phi_d;
  theta_d_ = c1.theta_d;

  Wrench w;
  // thesis_rows, pass 2: the law with this step's q_a^d; its attitude rows give the torques.
  // inner_pd (2.8''): the translational rows do not depend on phi^d, theta^d, so pass 1 is the law;
  // the inner attitude PD tracks the cascade's set-points.
  const bool inner = p_.attitude_loop == AttitudeLoop::kInnerPd;
  const AntiSwingTerms t = inner ? t1 : evaluate(x, qd);
  if (inner) {
    w.u1 = c1.u1;
    w.tau_B = attitude_pd(x, Vector3d(c1.phi_d, c1.theta_d, sp.psi), p_.attitude);
  } else {
    const CascadeOutput c = force_to_attitude(t.tau.head<3>(), psi, R, p_.cascade);
    w.u1 = c.u1;
    const Matrix3d W = math::euler_rate_to_body_rate(phi, theta);
    w.tau_B = W.transpose().lu().solve(Vector3d(t.tau.tail<3>()));  // tau_B = W^-T tau_q
  }

  // Adaptive laws (2.20a-b), exact exponential steps; no growth while saturated.
  const bool freeze = p_.freeze_on_saturation && sat.any();
  const double rn = t.r.norm(), cn = t.chi.norm(), xn = t.xi.norm();
  const double rn_dz = std::max(0.0, rn - p_.r_dead_zone);
  for (int i = 0; i < 3 && p_.robust_adaptive; ++i) {
    auto& k = kappa_hat_[static_cast<std::size_t>(i)];
    double k_new = kappa_step(k, i, rn_dz, cn, xn, p_.beta, dt, p_.sigma);  // (2.20a')
    if (freeze) k_new = std::min(k_new, k);
    k = std::clamp(k_new, 0.0, p_.kappa_max);  // projection onto [0, kappa_max]
  }
  if (p_.robust_adaptive && p_.mass_adapt_gain > 0.0) {
    // (2.8'): m_hat' = -k_m g r_z - sigma_m (m_hat - m_nom), exact step for frozen r_z.
    const double m_nom = p_.gravity_ff_mass;
    const double drive = -p_.mass_adapt_gain * math::kGravity * t.r(idx::kZ);
    double m_new = 0.0;
    if (p_.mass_leak > 0.0) {
      const double m_inf = m_nom + drive / p_.mass_leak;
      m_new = m_inf + (m_hat_ - m_inf) * std::exp(-p_.mass_leak * dt);
    } else {
      m_new = m_hat_ + drive * dt;
    }
    if (freeze && std::abs(m_new - m_nom) > std::abs(m_hat_ - m_nom)) m_new = m_hat_;
    m_hat_ = std::clamp(m_new, p_.mass_min, p_.mass_max);  // projection
  }
  if (p_.use_gamma && p_.robust_adaptive) {
    double g_new = gamma_step(gamma_, xn, p_.gamma_1, p_.nu, dt);
    if (freeze) g_new = std::min(g_new, gamma_);
    gamma_ = std::max(g_new, 0.0);
  }

  ++status_.steps;
  status_.adaptation_frozen = freeze;
  status_.attitude_desired = Vector3d(c1.phi_d, c1.theta_d, sp.psi);
  status_.kappa_hat = kappa_hat_;
  status_.gamma = gamma_;
  status_.gravity_estimate = m_hat_ * math::kGravity;
  status_.cable_length = cable_length_status();
  status_.rho = t.rho;
  status_.r_norm = rn;
  status_.xi_norm = xn;
  return w;
}

}  // namespace antiswing::control
