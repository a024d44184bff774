#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "antiswing/control/factory.hpp"

namespace antiswing::control {
namespace {

constexpr double kG = 9.80665;

State8 hover() {
  State8 x;
  x.q(idx::kZ) = 1.0;
  return x;
}
Setpoint sp1() {
  Setpoint s;
  s.p_WB.z() = 1.0;
  return s;
}

TEST(Pid, HoverAtSetPointGivesWeightAndNoTorque) {
  PidController c{PidParams{}};
  const auto w = c.update(hover(), sp1(), 0.002, {});
  ASSERT_TRUE(w.has_value());
  EXPECT_NEAR(w->u1, 1.7 * kG, 1e-9);
  EXPECT_NEAR(w->tau_B.norm(), 0.0, 1e-12);
}

TEST(Pid, PositionErrorTiltsTowardTheSetPoint) {
  PidController c{PidParams{}};
  State8 x = hover();
  x.q(idx::kX) = -0.5;  // set-point is ahead: pitch forward (theta_d > 0)
  (void)c.update(x, sp1(), 0.002, {});
  EXPECT_GT(c.status().attitude_desired(1), 0.0);
}

TEST(Pid, IntegratorsFrozenWhileSaturated) {
  PidController a{PidParams{}}, b{PidParams{}};
  State8 x = hover();
  x.q(idx::kZ) = 0.8;
  SaturationFeedback sat;
  sat.thrust = true;
  double ua = 0, ub = 0;
  for (int i = 0; i < 500; ++i) {
    ua = a.update(x, sp1(), 0.002, {})->u1;
    ub = b.update(x, sp1(), 0.002, sat)->u1;
  }
  EXPECT_GT(ua, ub + 0.5);  // a's integral grew, b's did not
}

TEST(Pid, OptionalSwingRateFeedback) {
  PidParams p;
  PidController off{p};
  p.swing_rate_gain = 2.0;
  p.swing_sign = -1.0;
  PidController on{p};
  State8 x = hover();
  x.qd(idx::kAlphaX) = 0.5;
  (void)off.update(x, sp1(), 0.002, {});
  (void)on.update(x, sp1(), 0.002, {});
  EXPECT_NEAR(off.status().attitude_desired(1), 0.0, 1e-12);  // no swing feedback by default
  // a_x = k s alpha_x' = -1 m/s^2 -> theta_d = atan(-1 / g)
  EXPECT_NEAR(on.status().attitude_desired(1), std::atan2(-1.0, kG), 1e-9);
}

TEST(AdaptiveBaseline, CompositeErrorAndGravityAdaptation) {
  AdaptiveBaselineParams p;
  p.lambda_s = 0.5;
  p.cable_length = 0.6;
  AdaptiveBaselineController c{p};
  State8 x = hover();
  x.q(idx::kAlphaX) = 0.1;
  const auto w = c.update(x, sp1(), 0.002, {});
  ASSERT_TRUE(w.has_value());
  // F_x = -kp (lambda L sin 0.1) = -3 * 0.3 sin 0.1; F_z = theta_hat0 = 15.
  const double Fx = -3.0 * 0.5 * 0.6 * std::sin(0.1);
  EXPECT_NEAR(c.status().attitude_desired(1), std::atan2(Fx, 15.0), 1e-9);
  // Below the set-point the gravity estimate grows: theta' = -k (ez' + c ez) = 4 * 0.2.
  State8 low = hover();
  low.q(idx::kZ) = 0.8;
  AdaptiveBaselineController d{p};
  (void)d.update(low, sp1(), 0.01, {});
  EXPECT_NEAR(d.status().gravity_estimate, 15.0 + 4.0 * 0.2 * 0.01, 1e-12);
  SaturationFeedback sat;
  sat.thrust = true;
  (void)d.update(low, sp1(), 0.01, sat);
  EXPECT_NEAR(d.status().gravity_estimate, 15.0 + 4.0 * 0.2 * 0.01, 1e-12);  // frozen
}

TEST(Factory, BuildsEveryTypeAndRejectsNaN) {
  for (const auto& [t, name] : kControllerTypeNames) {
    const std::string type(name);
    ControllerConfig cfg;
    cfg.type = t;
    EXPECT_EQ(to_string(t), type);
    auto c = make_controller(type, cfg);
    ASSERT_NE(c, nullptr);
    State8 x = hover();
    EXPECT_TRUE(c->update(x, sp1(), 0.002, {}).has_value());
    x.q(idx::kPsi) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(c->update(x, sp1(), 0.002, {}).has_value()) << type;
    EXPECT_EQ(c->status().rejected_inputs, 1u) << type;
    EXPECT_EQ(c->status().steps, 1u) << type;
  }
  ControllerConfig bad;
  bad.type = static_cast<ControllerType>(42);  // a file cannot say this: unknown names fail at load
  EXPECT_THROW((void)make_controller("x", bad), std::invalid_argument);
}

}  // namespace
}  // namespace antiswing::control
