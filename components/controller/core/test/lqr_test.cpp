#include "antiswing/control/lqr.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "antiswing/control/factory.hpp"

namespace antiswing::control {
namespace {

constexpr double kG = 9.80665;

TEST(Dare, ScalarCaseIsTheGoldenRatio) {
  // x+ = x + u, q = r = 1: X = X - X^2 / (1 + X) + 1  =>  X^2 - X - 1 = 0  =>  X = (1 + sqrt 5) / 2.
  const Eigen::MatrixXd one = Eigen::MatrixXd::Identity(1, 1);
  const Eigen::MatrixXd X = solve_dare(one, one, one, one);
  EXPECT_NEAR(X(0, 0), (1.0 + std::sqrt(5.0)) / 2.0, 1e-12);
  // a = 2 (unstable), b = q = r = 1: X = 4X - 4X^2/(1+X) + 1  =>  X^2 - 4X - 1 = 0  =>  X = 2 + sqrt 5.
  const Eigen::MatrixXd X2 = solve_dare(2.0 * one, one, one, one);
  EXPECT_NEAR(X2(0, 0), 2.0 + std::sqrt(5.0), 1e-10);
}

TEST(Dare, DoubleIntegratorMatchesRiccatiIteration) {
  // Reference in another form: the Riccati difference equation iterated to its fixed point.
  Eigen::MatrixXd A(2, 2), B(2, 1), Q = Eigen::MatrixXd::Identity(2, 2), R = Eigen::MatrixXd::Identity(1, 1);
  const double T = 0.1;
  A << 1, T, 0, 1;
  B << T * T / 2, T;
  Eigen::MatrixXd P = Q;
  for (int k = 0; k < 20000; ++k)
    P = A.transpose() * P * A - A.transpose() * P * B * (R + B.transpose() * P * B).inverse() * B.transpose() * P * A +
        Q;
  const Eigen::MatrixXd X = solve_dare(A, B, Q, R);
  EXPECT_LT((X - P).norm(), 1e-9 * P.norm());
}

TEST(MatrixExp, RotationNilpotentAndScalar) {
  Eigen::MatrixXd S(2, 2);
  S << 0, -1, 1, 0;
  const Eigen::MatrixXd E = matrix_exp(3.0 * S);  // rotation by 3 rad
  EXPECT_NEAR(E(0, 0), std::cos(3.0), 1e-13);
  EXPECT_NEAR(E(1, 0), std::sin(3.0), 1e-13);
  Eigen::MatrixXd N(2, 2);
  N << 0, 5, 0, 0;
  const Eigen::MatrixXd En = matrix_exp(N);  // I + N
  EXPECT_NEAR(En(0, 1), 5.0, 1e-14);
  EXPECT_NEAR(En(0, 0), 1.0, 1e-14);
  EXPECT_NEAR(matrix_exp(Eigen::MatrixXd::Constant(1, 1, -40.0))(0, 0), std::exp(-40.0), 1e-27);
  // ZOH of x' = a x + b u: Ad = e^{aT}, Bd = b (e^{aT} - 1) / a.
  Eigen::MatrixXd Ad, Bd;
  discretise_zoh(Eigen::MatrixXd::Constant(1, 1, -2.0), Eigen::MatrixXd::Constant(1, 1, 3.0), 0.25, Ad, Bd);
  EXPECT_NEAR(Ad(0, 0), std::exp(-0.5), 1e-14);
  EXPECT_NEAR(Bd(0, 0), 3.0 * (std::exp(-0.5) - 1.0) / -2.0, 1e-14);
}

TEST(LqrModel, SwingFrequencyOfAPendulumOnAFreeMass) {
  // Small-angle swing of a pendulum on a free-floating mass: omega^2 = g (M_q + m_L) / (M_q L).
  LqrParams p;
  LqrMatrix A;
  LqrInput B;
  lqr_model(p, A, B);
  // The x / alpha_x subsystem with the attitude held: states [x ax xd axd].
  Eigen::Matrix4d S;
  const int ix[4] = {0, 6, 8, 14};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) S(i, j) = A(ix[i], ix[j]);
  const Eigen::EigenSolver<Eigen::Matrix4d> es(S);
  double w_max = 0.0;
  for (int i = 0; i < 4; ++i) w_max = std::max(w_max, std::abs(es.eigenvalues()(i).imag()));
  EXPECT_NEAR(w_max * w_max, kG * 1.7 / (1.5 * 0.6), 1e-9);
  // Tilt accelerates the whole mass: x'' = g theta (payload hanging, at the first instant):
  // row of xd depends on theta by g (M^-1 K): g * (M^-1 row x) . K col theta.
  EXPECT_GT(A(8, 4), 0.0);
  EXPECT_LT(A(9, 3), 0.0);                   // y'' = -g phi
  EXPECT_NEAR(A(10, 16), 1.0 / 1.7, 1e-12);  // z'' = du1 / m
  EXPECT_NEAR(A(11, 17), 1.0 / 0.0125, 1e-9);
}

TEST(LqrGain, ClosedLoopIsStableAtTheGraphRates) {
  LqrParams p;
  LqrMatrix A;
  LqrInput B;
  lqr_model(p, A, B);
  for (double hz : {120.0, 250.0, 1000.0}) {
    Eigen::MatrixXd Ad, Bd;
    discretise_zoh(A, B, 1.0 / hz, Ad, Bd);
    const LqrGain K = lqr_gain(p, 1.0 / hz);
    const Eigen::MatrixXd Acl = Ad - Bd * K;
    const Eigen::EigenSolver<Eigen::MatrixXd> es(Acl);
    EXPECT_LT(es.eigenvalues().cwiseAbs().maxCoeff(), 1.0) << hz;
  }
}

TEST(LqrController, HoverIsEquilibriumAndErrorsGiveRestoringCommands) {
  LqrParams p;
  LqrController c(p);
  State8 x;
  x.q(idx::kZ) = 1.0;
  Setpoint sp;
  sp.p_WB.z() = 1.0;
  auto w = c.update(x, sp, 1.0 / 250.0, {});
  ASSERT_TRUE(w.has_value());
  EXPECT_NEAR(w->u1, 1.7 * kG, 1e-9);  // nominal mass only
  EXPECT_NEAR(w->tau_B.norm(), 0.0, 1e-12);
  LqrController c2(p);
  x.q(idx::kX) = 0.1;  // ahead of the set-point: pitch down (negative theta torque)
  w = c2.update(x, sp, 1.0 / 250.0, {});
  ASSERT_TRUE(w.has_value());
  EXPECT_LT(w->tau_B.y(), 0.0);
  LqrController c3(p);
  x.q(idx::kX) = 0.0;
  x.q(idx::kZ) = 0.9;  // low: more thrust
  w = c3.update(x, sp, 1.0 / 250.0, {});
  EXPECT_GT(w->u1, 1.7 * kG);
}

TEST(LqrController, RedesignsWhenRunAtAnotherRateAndRejectsNonFinite) {
  ControllerConfig cfg;
  cfg.type = ControllerType::kLqr;
  cfg.rate_hz = 500.0;
  auto c = make_controller("lqr", cfg);
  auto* l = dynamic_cast<LqrController*>(c.get());
  ASSERT_NE(l, nullptr);
  EXPECT_DOUBLE_EQ(l->design_period(), 1.0 / 500.0);
  const LqrGain k500 = l->gain();
  State8 x;
  ASSERT_TRUE(c->update(x, Setpoint{}, 1.0 / 120.0, {}).has_value());
  EXPECT_DOUBLE_EQ(l->design_period(), 1.0 / 120.0);
  EXPECT_GT((l->gain() - k500).norm(), 1e-6);
  x.q(idx::kX) = std::nan("");
  EXPECT_FALSE(c->update(x, Setpoint{}, 1.0 / 120.0, {}).has_value());
  EXPECT_EQ(c->status().rejected_inputs, 1u);
}

}  // namespace
}  // namespace antiswing::control
