#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "antiswing/control/anti_swing.hpp"
#include "antiswing/math/rotation.hpp"

namespace antiswing::control {
namespace {

constexpr double kG = 9.80665;

State8 sample_state() {
  State8 s;
  s.q(idx::kX) = 0.1;
  s.q(idx::kPhi) = 0.05;
  s.q(idx::kAlphaX) = 0.2;
  s.qd(idx::kX) = 0.3;
  s.qd(idx::kPhi) = 0.1;
  s.qd(idx::kAlphaX) = -0.1;
  return s;
}

// Hand computation of (2.6), (2.19), Remark 3, (2.8) for sample_state() with the 3.0.2 gains,
// q_a^d = 0 and kh_i = 0.01, gamma = 0.1 (initial values).
struct Hand {
  double r_x, r_phi, Sr_x, Sr_phi, xi_norm, rho, v_x, v_phi;
};
Hand hand(double su) {
  Hand h{};
  // (2.6): r = Ya e' + Ga e + Yu u' + Gu u, x row: Ya=1, Ga=1, Yu=0.02, Gu=0.05; phi row: Ya=2, Ga=4.
  h.r_x = 1.0 * 0.3 + 1.0 * 0.1 + 0.02 * (su * -0.1) + 0.05 * (su * 0.2);
  h.r_phi = 2.0 * 0.1 + 4.0 * 0.05;
  h.Sr_x = 1.0 * 0.3 + 0.05 * (su * -0.1);
  h.Sr_phi = 4.0 * 0.1;
  // xi = [e_a; q_u; e_a'; q_u'] = [0.1 0 0 0.05 0 0 | 0.2 0 | 0.3 0 0 0.1 0 0 | -0.1 0]
  h.xi_norm = std::sqrt(0.01 + 0.0025 + 0.04 + 0.09 + 0.01 + 0.01);
  // (2.19) with E = 0.3
  h.rho = (0.01 + 0.01 * h.xi_norm + 0.01 * h.xi_norm * h.xi_norm + 0.1) / 0.7;
  const double rn = std::sqrt(h.r_x * h.r_x + h.r_phi * h.r_phi);
  const double s = h.rho / std::sqrt(rn * rn + 0.1);  // Remark 3, eps = 0.1
  // (2.8): v = -Lambda r - S_r - Dtau, Lambda_x = 1, Lambda_phi = 0.5
  h.v_x = -1.0 * h.r_x - h.Sr_x - s * h.r_x;
  h.v_phi = -0.5 * h.r_phi - h.Sr_phi - s * h.r_phi;
  return h;
}

TEST(AntiSwingLaw, VerbatimTermsMatchHandComputation) {
  AntiSwingController c("anti_swing_thesis", AntiSwingParams{});
  const AntiSwingTerms t = c.evaluate(sample_state(), Vector6d::Zero());
  const Hand h = hand(1.0);
  EXPECT_NEAR(t.r(0), h.r_x, 1e-12);
  EXPECT_NEAR(t.r(3), h.r_phi, 1e-12);
  EXPECT_NEAR(t.r(1), 0.0, 1e-15);
  EXPECT_NEAR(t.S_r(0), h.Sr_x, 1e-12);
  EXPECT_NEAR(t.S_r(3), h.Sr_phi, 1e-12);
  EXPECT_NEAR(t.xi.norm(), h.xi_norm, 1e-12);
  EXPECT_NEAR(t.rho, h.rho, 1e-12);
  EXPECT_NEAR(t.v(0), h.v_x, 1e-12);
  EXPECT_NEAR(t.v(3), h.v_phi, 1e-12);
  // b_hat^-1 literally: diag{1.5, ..., 0.02, ...}^-1; no gravity term.
  EXPECT_NEAR(t.tau(0), h.v_x / 1.5, 1e-12);
  EXPECT_NEAR(t.tau(3), h.v_phi / 0.02, 1e-10);
  EXPECT_NEAR(t.tau(2), 0.0, 1e-15);
}

TEST(AntiSwingLaw, ProductReadingScalesSwingAndUsesNominalInertia) {
  AntiSwingParams p;
  p.b_hat_reading = BHatReading::kNominalInertia;
  p.swing_scale = 57.29577951308232;
  p.swing_sign = -1.0;
  p.gravity_ff_mass = 1.7;
  AntiSwingController c("anti_swing", p);
  const AntiSwingTerms t = c.evaluate(sample_state(), Vector6d::Zero());
  const Hand h = hand(-57.29577951308232);
  EXPECT_NEAR(t.r(0), h.r_x, 1e-12);
  EXPECT_NEAR(t.v(0), h.v_x, 1e-12);
  // tau = diag(b_hat) Ya^-1 v: x row 1.5 / 1, phi row 0.02 / 2; z row gets (M_q + m_L) g.
  EXPECT_NEAR(t.tau(0), 1.5 * h.v_x, 1e-12);
  EXPECT_NEAR(t.tau(3), 0.01 * h.v_phi, 1e-12);
  EXPECT_NEAR(t.tau(2), 1.7 * kG, 1e-12);
}

TEST(AdaptiveLaw, ExactStepsMatchHandFormulaAndFineEuler) {
  // kappa_1: c = (||r|| + ||chi||) ||xi||, a = beta ||chi|| ||xi||
  const double rn = 0.5, cn = 0.2, xn = 0.4, beta = 3.0, dt = 0.01, k0 = 0.01;
  const double c = 0.7 * 0.4, a = 3.0 * 0.2 * 0.4;
  const double expected = c / a + (k0 - c / a) * std::exp(-a * dt);
  EXPECT_NEAR(AntiSwingController::kappa_step(k0, 1, rn, cn, xn, beta, dt), expected, 1e-15);
  double k = k0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) k += dt / n * ((rn + cn) * xn - k * beta * cn * xn);  // (2.20a) Euler
  EXPECT_NEAR(AntiSwingController::kappa_step(k0, 1, rn, cn, xn, beta, dt), k, 1e-9);
  // gamma: (2.20b)
  double g = 0.1;
  for (int i = 0; i < n; ++i) g += dt / n * (-g * (1.0 + 1.0 * std::pow(xn, 4)) + 0.001);
  EXPECT_NEAR(AntiSwingController::gamma_step(0.1, xn, 1.0, 0.001, dt), g, 1e-9);
  const double a_g = 1.0 + std::pow(0.4, 4);
  EXPECT_NEAR(AntiSwingController::gamma_step(0.1, xn, 1.0, 0.001, dt),
              0.001 / a_g + (0.1 - 0.001 / a_g) * std::exp(-a_g * dt), 1e-15);
  // With chi = 0 the kappa law has no leakage: k grows by c dt.
  EXPECT_NEAR(AntiSwingController::kappa_step(0.01, 0, 0.5, 0.0, 0.4, 3.0, 0.01), 0.01 + 0.5 * 0.01, 1e-15);
}

TEST(AdaptiveLaw, StaysPositiveAndBoundedForHugeStepsAndHugeXi) {
  for (double xn : {0.0, 1.0, 6.0, 1e3, 1e80, 1e200}) {
    for (double dt : {1e-3, 1.0, 1e3}) {
      const double g = AntiSwingController::gamma_step(0.1, xn, 1.0, 0.001, dt);
      EXPECT_TRUE(std::isfinite(g));
      EXPECT_GE(g, 0.0);
      EXPECT_LE(g, 0.1);
      for (int i = 0; i < 3; ++i) {
        const double k = AntiSwingController::kappa_step(0.01, i, 1.0, 0.5, xn, 3.0, dt);
        EXPECT_TRUE(std::isfinite(k)) << xn << " " << dt;
        EXPECT_GE(k, 0.0);
        // Bounded by max(k0, c/a) = max(k0, (||r|| + ||chi||) / (beta ||chi||)) = 1.
        EXPECT_LE(k, 1.0 + 1e-12);
      }
    }
  }
  // Explicit Euler of (2.20b) at 1 kHz blows up for ||xi|| = 8 (the stiffness the exact step avoids).
  const double euler = 0.1 + 1e-3 * (-0.1 * (1.0 + std::pow(8.0, 4)) + 0.001);
  EXPECT_LT(euler, 0.0);
  EXPECT_GT(AntiSwingController::gamma_step(0.1, 8.0, 1.0, 0.001, 1e-3), 0.0);
}

TEST(AntiSwingController, UpdateIntegratesAdaptiveLawsWithDt) {
  AntiSwingController c("anti_swing_thesis", AntiSwingParams{});
  const State8 x = sample_state();
  Setpoint sp;
  // Expected gains after one step, from the signals of pass 2 (computed by evaluate with the
  // roll/pitch set-points the step itself reports).
  ASSERT_TRUE(c.update(x, sp, 0.002, {}).has_value());
  const ControllerStatus st = c.status();
  Vector6d qd;
  qd << 0, 0, 0, st.attitude_desired(0), st.attitude_desired(1), 0;
  AntiSwingController fresh("f", AntiSwingParams{});
  const AntiSwingTerms t = fresh.evaluate(x, qd);
  const double rn = t.r.norm(), cn = t.chi.norm(), xn = t.xi.norm();
  for (int i = 0; i < 3; ++i) {
    const double ci = (rn + cn) * std::pow(xn, i), ai = 3.0 * cn * std::pow(xn, i);
    EXPECT_NEAR(st.kappa_hat[static_cast<std::size_t>(i)], ci / ai + (0.01 - ci / ai) * std::exp(-ai * 0.002), 1e-12);
  }
  const double ag = 1.0 + std::pow(xn, 4);
  EXPECT_NEAR(st.gamma, 0.001 / ag + (0.1 - 0.001 / ag) * std::exp(-ag * 0.002), 1e-12);
  EXPECT_EQ(st.steps, 1u);
}

TEST(AntiSwingController, SaturationFreezesGrowth) {
  AntiSwingController a("a", AntiSwingParams{}), b("b", AntiSwingParams{});
  const State8 x = sample_state();
  SaturationFeedback sat;
  sat.roll_pitch = true;
  for (int i = 0; i < 100; ++i) {
    (void)a.update(x, Setpoint{}, 0.002, {});
    (void)b.update(x, Setpoint{}, 0.002, sat);
  }
  EXPECT_GT(a.kappa_hat()[0], 0.01);  // grows without saturation
  for (double k : b.kappa_hat()) EXPECT_LE(k, 0.01);
  EXPECT_LE(b.gamma(), 0.1);
  EXPECT_TRUE(b.status().adaptation_frozen);
}

TEST(AntiSwingController, NoGammaSettingHoldsGammaAtZero) {
  AntiSwingParams p;
  p.use_gamma = false;
  AntiSwingController c("anti_swing_no_gamma", p);
  for (int i = 0; i < 49; ++i) (void)c.update(sample_state(), Setpoint{}, 0.002, {});
  const auto k = c.kappa_hat();  // the gains the 50th step's rho uses
  (void)c.update(sample_state(), Setpoint{}, 0.002, {});
  EXPECT_EQ(c.gamma(), 0.0);
  const double xn = c.status().xi_norm;
  EXPECT_NEAR(c.status().rho, (k[0] + k[1] * xn + k[2] * xn * xn) / 0.7, 1e-12);  // (2.19), gamma = 0
}

TEST(AntiSwingController, BoundsOf221OverA60sDrivenRun) {
  // Driven run: a hover with a push-like swing burst every 10 s, 60 s at 500 Hz.
  AntiSwingController c("anti_swing_thesis", AntiSwingParams{});
  double g_min = 1e9, g_max = 0.0, k_max = 0.0, k_min = 1e9;
  const double dt = 0.002;
  for (int k = 0; k < 30000; ++k) {
    const double t = k * dt, tb = std::fmod(t, 10.0);
    State8 x;
    const double env = tb > 2.0 ? std::exp(-(tb - 2.0)) : 0.0;
    x.q(idx::kAlphaX) = 0.35 * env * std::sin(4.0 * (tb - 2.0));
    x.qd(idx::kAlphaX) = 0.35 * env * (4.0 * std::cos(4.0 * (tb - 2.0)) - std::sin(4.0 * (tb - 2.0)));
    x.q(idx::kX) = 0.05 * std::sin(0.7 * t);
    x.qd(idx::kX) = 0.035 * std::cos(0.7 * t);
    x.q(idx::kZ) = 1.0 - 0.02 * std::cos(0.3 * t);
    Setpoint sp;
    sp.p_WB.z() = 1.0;
    ASSERT_TRUE(c.update(x, sp, dt, {}).has_value());
    g_min = std::min(g_min, c.gamma());
    g_max = std::max(g_max, c.gamma());
    for (double kh : c.kappa_hat()) {
      k_max = std::max(k_max, kh);
      k_min = std::min(k_min, kh);
    }
  }
  EXPECT_GT(g_min, 0.0);  // (2.21) lower bound
  EXPECT_LE(g_max, 0.1);  // (2.21) upper bound: max(gamma(0), nu)
  EXPECT_GE(k_min, 0.0);
  EXPECT_LT(k_max, 1000.0);  // bounded, below the safety clamp
  EXPECT_TRUE(std::isfinite(k_max));
}

TEST(AntiSwingController, NonFiniteInputsRejectedAndCounted) {
  AntiSwingController c("a", AntiSwingParams{});
  ASSERT_TRUE(c.update(sample_state(), Setpoint{}, 0.002, {}).has_value());
  const auto k = c.kappa_hat();
  const double g = c.gamma();
  State8 bad = sample_state();
  bad.qd(idx::kAlphaY) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(c.update(bad, Setpoint{}, 0.002, {}).has_value());
  bad = sample_state();
  bad.q(idx::kZ) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(c.update(bad, Setpoint{}, 0.002, {}).has_value());
  EXPECT_FALSE(c.update(sample_state(), Setpoint{}, std::numeric_limits<double>::quiet_NaN(), {}).has_value());
  EXPECT_FALSE(c.update(sample_state(), Setpoint{}, 0.0, {}).has_value());
  EXPECT_EQ(c.status().rejected_inputs, 4u);
  EXPECT_EQ(c.status().steps, 1u);
  EXPECT_EQ(c.kappa_hat(), k);
  EXPECT_EQ(c.gamma(), g);
}

TEST(AntiSwingController, TorquesMapThroughWInverseTranspose) {
  // At a tilted attitude, tau_B = W^-T tau_q: check W^T tau_B equals the law's tau_q.
  AntiSwingParams p;
  p.b_hat_reading = BHatReading::kNominalInertia;
  p.gravity_ff_mass = 1.7;
  AntiSwingController c("a", p);
  State8 x;
  x.q(idx::kPhi) = 0.3;
  x.q(idx::kTheta) = -0.4;
  x.qd(idx::kPsi) = 0.5;
  x.q(idx::kZ) = 1.0;
  Setpoint sp;
  sp.p_WB.z() = 1.0;
  const auto w = c.update(x, sp, 0.002, {});
  ASSERT_TRUE(w.has_value());
  Vector6d qd;
  qd << 0, 0, 1.0, c.status().attitude_desired(0), c.status().attitude_desired(1), 0;
  AntiSwingController fresh("f", p);
  const AntiSwingTerms t = fresh.evaluate(x, qd);
  const Matrix3d W = math::euler_rate_to_body_rate(0.3, -0.4);
  EXPECT_TRUE((W.transpose() * w->tau_B).isApprox(t.tau.tail<3>(), 1e-9));
}

TEST(AntiSwingController, InvalidParamsThrow) {
  AntiSwingParams p;
  p.E = 1.0;
  EXPECT_THROW(AntiSwingController("a", p), std::invalid_argument);
  p = AntiSwingParams{};
  p.swing_sign = 0.5;
  EXPECT_THROW(AntiSwingController("a", p), std::invalid_argument);
}

TEST(AntiSwingLaw, HandComputedNumbersOf26To28) {
  // sample_state(): x = 0.1, phi = 0.05, alpha_x = 0.2, x' = 0.3, phi' = 0.1, alpha_x' = -0.1;
  // 3.0.2 gains, s_u = 1, q_a^d = 0, kh_i = 0.01, gamma = 0.1. Worked by hand:
  //   (2.6)  r_x   = 1(0.3) + 1(0.1) + 0.02(-0.1) + 0.05(0.2) = 0.3 + 0.1 - 0.002 + 0.01 = 0.408
  //          r_phi = 2(0.1) + 4(0.05)                         = 0.4
  //   (2.7)  S_r,x = 1(0.3) + 0.05(-0.1) = 0.295,  S_r,phi = 4(0.1) = 0.4
  //   xi^2 = 0.1^2 + 0.05^2 + 0.2^2 + 0.3^2 + 0.1^2 + 0.1^2 = 0.1625, ||xi|| = 0.40311289
  //   (2.19) rho = (0.01 + 0.01(0.40311) + 0.01(0.1625) + 0.1) / 0.7 = 0.11565613 / 0.7 = 0.16522304
  //   Remark 3: sqrt(0.408^2 + 0.4^2 + 0.1) = sqrt(0.426464) = 0.65304211
  //   (2.8)  v_x   = -0.408 - 0.295 - 0.16522304 (0.408) / 0.65304211 = -0.70300 - 0.10323 = -0.80622612
  //          v_phi = -0.5(0.4) - 0.4 - 0.16522304 (0.4) / 0.65304211 = -0.60000 - 0.10120 = -0.70120207
  //   tau = b_hat^-1 v: tau_x = -0.80622612 / 1.5 = -0.53748408, tau_phi = -0.70120207 / 0.02 = -35.060104
  AntiSwingController c("anti_swing_thesis", AntiSwingParams{});
  const AntiSwingTerms t = c.evaluate(sample_state(), Vector6d::Zero());
  EXPECT_NEAR(t.r(0), 0.408, 1e-12);
  EXPECT_NEAR(t.r(3), 0.4, 1e-12);
  EXPECT_NEAR(t.S_r(0), 0.295, 1e-12);
  EXPECT_NEAR(t.S_r(3), 0.4, 1e-12);
  EXPECT_NEAR(t.xi.norm(), 0.40311289, 1e-8);
  EXPECT_NEAR(t.rho, 0.16522304, 1e-8);
  EXPECT_NEAR(t.v(0), -0.80622612, 1e-8);
  EXPECT_NEAR(t.v(3), -0.70120207, 1e-8);
  EXPECT_NEAR(t.tau(0), -0.53748408, 1e-8);
  EXPECT_NEAR(t.tau(3), -35.060104, 1e-6);
}

TEST(AdaptiveLaw, ExplicitEulerGoesNegativeWhereTheControllersOwnStepDoesNot) {
  // ||xi|| = 8 (e_z = -8 m: the desired force points straight up, no tilt set-point): explicit Euler of (2.20b) at dt = 1 ms from gamma = 0.1 gives
  // 0.1 + 0.001 (-0.1 (1 + 8^4) + 0.001) = 0.1 - 0.4097 = -0.3097 < 0 (by hand). The
  // controller's own update must stay positive and equal the exact solution
  // nu/a + (gamma0 - nu/a) e^{-a dt}, a = 1 + 8^4 = 4097: 2.44e-7 + 0.1 e^{-4.097} = 0.0016624.
  AntiSwingController c("anti_swing_thesis", AntiSwingParams{});
  State8 x;
  x.q(idx::kZ) = -8.0;
  ASSERT_TRUE(c.update(x, Setpoint{}, 1e-3, {}).has_value());
  ASSERT_NEAR(c.status().xi_norm, 8.0, 1e-12);  // the cascade's attitude set-points add nothing to xi
  EXPECT_GT(c.gamma(), 0.0);
  EXPECT_NEAR(c.gamma(), 0.0016624, 1e-6);
}

TEST(RobustAdaptive, SigmaModificationBoundsKappaWithZeroSwing) {
  // No swing (chi = 0), constant altitude error: the printed (2.20a) has no leakage, kh_0 grows
  // without bound (by ||r|| per second); with sigma it tends to ||r|| / sigma.
  State8 x;
  x.q(idx::kZ) = 0.9;  // e_z = -0.1: r_z = Ga_z e_z = 2 (-0.1) = -0.2 (thesis gains)
  Setpoint sp;
  sp.p_WB.z() = 1.0;
  AntiSwingParams printed;
  AntiSwingParams leaky;
  leaky.sigma = 2.0;
  AntiSwingController a("printed", printed), b("leaky", leaky);
  const double dt = 0.004;
  for (int k = 0; k < 15000; ++k) {  // 60 s
    (void)a.update(x, sp, dt, {});
    (void)b.update(x, sp, dt, {});
  }
  EXPECT_GT(a.kappa_hat()[0], 5.0);  // grew ~ 60 s * ||r|| (>= 0.2/s)
  const double rn = b.status().r_norm;
  EXPECT_NEAR(b.kappa_hat()[0], rn / 2.0, 1e-3);  // c / a = ||r|| / sigma
  EXPECT_LT(b.kappa_hat()[0], 0.5);
  // Dead zone: ||r|| below it does not drive the gains at all, only the leakage acts.
  AntiSwingParams dz = leaky;
  dz.r_dead_zone = 10.0;
  AntiSwingController d("dz", dz);
  for (int k = 0; k < 2500; ++k) (void)d.update(x, sp, dt, {});
  EXPECT_LT(d.kappa_hat()[0], 0.01 * std::exp(-2.0 * 9.0));
}

TEST(RobustAdaptive, RhoMaxBoundsTheRobustTermWhateverTheError) {
  // A large error: ||xi|| = 10 (x error 10 m) so (2.19) gives rho = (0.01 + 0.01 * 10 +
  // 0.01 * 100 + 0.1) / 0.7 = 1.21 / 0.7 = 1.7286 with the default kh_i = 0.01, gamma = 0.1.
  State8 x;
  x.q(idx::kX) = 10.0;
  AntiSwingParams p;
  AntiSwingController unbounded("printed", p);
  const AntiSwingTerms a = unbounded.evaluate(x, Vector6d::Zero());
  EXPECT_NEAR(a.rho, 1.21 / 0.7, 1e-12);
  // rho_max = 0.5 caps it; Delta_tau = rho r / sqrt(||r||^2 + eps) has norm < rho_max.
  p.rho_max = 0.5;
  AntiSwingController bounded("bounded", p);
  const AntiSwingTerms b = bounded.evaluate(x, Vector6d::Zero());
  EXPECT_DOUBLE_EQ(b.rho, 0.5);
  EXPECT_LT(b.delta_tau.norm(), 0.5);
  // r = Ga_x e_x = 1 * 10 = 10 (thesis gains): ||Dtau|| = 0.5 * 10 / sqrt(100 + 0.1).
  EXPECT_NEAR(b.delta_tau.norm(), 0.5 * 10.0 / std::sqrt(100.1), 1e-12);
  // Below the bound the law is the printed one.
  p.rho_max = 100.0;
  AntiSwingController loose("loose", p);
  EXPECT_DOUBLE_EQ(loose.evaluate(x, Vector6d::Zero()).rho, a.rho);
}

TEST(RobustAdaptive, GravityTermAdaptsFromTheNominalMassWithinItsProjection) {
  // Below the set-point (r_z < 0) m_hat rises from the nominal 1.7 kg: m_hat' = -k_m g r_z.
  AntiSwingParams p;
  p.b_hat_reading = BHatReading::kNominalInertia;
  p.gravity_ff_mass = 1.7;
  p.mass_adapt_gain = 0.5;
  p.mass_min = 1.0;
  p.mass_max = 2.5;
  AntiSwingController c("a", p);
  EXPECT_NEAR(c.status().gravity_estimate, 1.7 * kG, 1e-12);
  State8 x;
  x.q(idx::kZ) = 0.95;  // e_z = -0.05, r_z = Ga_z e_z = -0.1 (e_z' = 0)
  Setpoint sp;
  sp.p_WB.z() = 1.0;
  ASSERT_TRUE(c.update(x, sp, 0.01, {}).has_value());
  // by hand: 1.7 + 0.5 * 9.80665 * 0.1 * 0.01 = 1.7 + 0.00490333 = 1.70490333
  EXPECT_NEAR(c.mass_estimate(), 1.70490333, 1e-8);
  for (int k = 0; k < 10000; ++k) (void)c.update(x, sp, 0.01, {});
  EXPECT_DOUBLE_EQ(c.mass_estimate(), 2.5);  // projection
  // Leakage toward the nominal: with r_z = 0 it relaxes back as exp(-sigma_m t).
  AntiSwingParams q = p;
  q.mass_leak = 1.0;
  AntiSwingController d("d", q);
  x.q(idx::kZ) = 1.0;
  for (int k = 0; k < 100; ++k) (void)d.update(x, sp, 0.01, {});
  EXPECT_NEAR(d.mass_estimate(), 1.7, 1e-9);
  // Saturation: |m_hat - m_nom| does not grow.
  AntiSwingController e("e", p);
  x.q(idx::kZ) = 0.95;
  SaturationFeedback sat;
  sat.thrust = true;
  for (int k = 0; k < 100; ++k) (void)e.update(x, sp, 0.01, sat);
  EXPECT_DOUBLE_EQ(e.mass_estimate(), 1.7);
}

TEST(RobustAdaptive, LinearAblationHasNoRobustTermAndNoAdaptation) {
  AntiSwingParams p;
  p.robust_adaptive = false;
  p.mass_adapt_gain = 1.0;
  p.gravity_ff_mass = 1.7;
  AntiSwingController c("anti_swing_linear", p);
  const AntiSwingTerms t = c.evaluate(sample_state(), Vector6d::Zero());
  EXPECT_EQ(t.delta_tau.norm(), 0.0);
  EXPECT_NEAR(t.v(0), -0.408 - 0.295, 1e-12);  // -Lambda r - S_r only (hand values above)
  for (int k = 0; k < 100; ++k) (void)c.update(sample_state(), Setpoint{}, 0.01, {});
  EXPECT_EQ(c.kappa_hat(), p.kappa_hat0);
  EXPECT_EQ(c.gamma(), p.gamma0);
  EXPECT_EQ(c.mass_estimate(), 1.7);
}

TEST(InnerAttitudeLoop, TranslationalRowsOnlyAndTheInnerPdGivesTheTorques) {
  // attitude_loop = inner_pd (2.8''): the attitude rows of r and S_r are zero, so the robust
  // term sees ||r|| of the translational rows only; the torques are the inner PD's.
  AntiSwingParams p;  // 3.0.2 gains, verbatim reading: the hand values of hand(1.0) apply
  p.attitude_loop = AttitudeLoop::kInnerPd;
  p.attitude.kp = {40.0, 40.0, 10.0};
  p.attitude.kd = {8.0, 8.0, 4.0};
  p.attitude.inertia = {0.0125, 0.0125, 0.023};
  AntiSwingController c("inner", p);
  const Hand h = hand(1.0);
  const AntiSwingTerms t = c.evaluate(sample_state(), Vector6d::Zero());
  EXPECT_NEAR(t.r(0), h.r_x, 1e-12);
  EXPECT_EQ(t.r(idx::kPhi), 0.0);
  EXPECT_EQ(t.S_r(idx::kPhi), 0.0);
  EXPECT_NEAR(t.xi.norm(), h.xi_norm, 1e-12);  // xi as printed, attitude error included
  // Remark 3 with ||r|| = |r_x| (the phi row no longer counts), Lambda_x = 1:
  const double dtau_x = h.rho * h.r_x / std::sqrt(h.r_x * h.r_x + 0.1);
  EXPECT_NEAR(t.delta_tau(0), dtau_x, 1e-12);
  EXPECT_NEAR(t.v(0), -h.r_x - h.Sr_x - dtau_x, 1e-12);
  EXPECT_EQ(t.v(idx::kPhi), 0.0);

  // Torques by hand: at theta = psi = 0 with only phi' non-zero, omega = W eta' = (phi', 0, 0)
  // and omega x J omega = 0; W's rows are [1 0 0] and [0 cos(phi) sin(phi)]. With a = kp e - kd eta':
  //   tau_x = J_xx (kp (phi_d - phi) - kd phi'),  tau_y = J_yy cos(phi) kp theta_d (yaw error 0).
  const State8 x = sample_state();  // phi = 0.05, phi' = 0.1
  const auto w = c.update(x, Setpoint{}, 0.004, {});
  ASSERT_TRUE(w.has_value());
  const double phi_d = c.status().attitude_desired(0);
  const double theta_d = c.status().attitude_desired(1);
  EXPECT_NEAR(phi_d, 0.0, 1e-12);      // no y error
  EXPECT_GT(std::abs(theta_d), 1e-3);  // the x error and the swing ask for a pitch
  EXPECT_NEAR(w->tau_B(0), 0.0125 * (40.0 * (phi_d - 0.05) - 8.0 * 0.1), 1e-12);
  EXPECT_NEAR(w->tau_B(1), 0.0125 * std::cos(0.05) * 40.0 * theta_d, 1e-12);
  // The printed law's attitude rows give another torque for the same state.
  AntiSwingParams rows = p;
  rows.attitude_loop = AttitudeLoop::kThesisRows;
  AntiSwingController printed("rows", rows);
  const auto w_rows = printed.update(x, Setpoint{}, 0.004, {});
  ASSERT_TRUE(w_rows.has_value());
  EXPECT_GT(std::abs(w_rows->tau_B(0) - w->tau_B(0)), 1e-3);
  EXPECT_NEAR(w_rows->u1, w->u1, 1e-9);  // the same translational rows, the same thrust
}

}  // namespace
}  // namespace antiswing::control
