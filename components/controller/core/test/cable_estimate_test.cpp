// Unit tests of the cable-length estimate and the swing-gain schedule (cable_estimate.hpp,
// eq. 2.6''' of docs/controller.md). The pendulum the estimate is fed with is integrated here
// by the test's own RK4, from the pendulum's equation written out below, not from the project's
// plant: a hook (the vehicle) driven with a known acceleration, the payload on a rigid cable.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/control/anti_swing.hpp"
#include "antiswing/control/cable_estimate.hpp"
#include "antiswing/control/factory.hpp"

namespace antiswing::control {
namespace {

constexpr double kG = 9.80665;

struct PendulumRun {
  double L = 0.6;           // m, the true length
  double alpha0 = 0.5;      // rad, initial swing of the x axis
  double beta0 = 0.0;       // rad, initial swing of the y axis
  double accel = 1.0;       // m/s^2, amplitude of the hook's x acceleration
  double accel_w = 3.0;     // rad/s, its frequency
  double rate_noise = 0.0;  // rad/s, std of white noise on the swing rates
  double duration = 4.0;    // s
  double rate_hz = 250.0;   // samples fed to the estimator
  double push = 0.0;        // m/s^2, a force on the payload / m_L along x during [1.0, 1.2) s
};

// Planar pendulum per axis, hook at the vehicle's centre (docs/model.md, x_L = x + L sin a):
//   L a'' = -(a_h cos a + g sin a) + f cos a,  a_h = accel sin(w t) on x, 0 on y, no vertical
// motion; f = push on the x axis during [1.0, 1.2) s (a hand on the payload), else 0.
// Integrated by RK4 at 1 kHz; the hook's velocity is the exact integral of a_h.
CableLengthEstimator fly(const CableEstimateParams& p, const PendulumRun& run, std::uint64_t seed = 1) {
  CableLengthEstimator est(p);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double h = 1e-3;
  const int every = static_cast<int>(std::lround(1.0 / (run.rate_hz * h)));
  double t = 0.0;
  double a = run.alpha0, ad = 0.0, b = run.beta0, bd = 0.0;
  auto acc = [&](double ang, double ax, double f) {
    return (-(ax * std::cos(ang) + kG * std::sin(ang)) + f * std::cos(ang)) / run.L;
  };
  auto hook_ax = [&](double tt) { return run.accel * std::sin(run.accel_w * tt); };
  const int steps = static_cast<int>(std::lround(run.duration / h));
  for (int k = 0; k <= steps; ++k) {
    if (k % every == 0) {
      const double vx = run.accel / run.accel_w * (1.0 - std::cos(run.accel_w * t));
      const Vector2d rate(ad + run.rate_noise * noise(rng), bd + run.rate_noise * noise(rng));
      est.update(Vector2d(a, b), rate, Vector3d(vx, 0.0, 0.0), 1.0 / run.rate_hz);
    }
    // RK4 on (a, ad) with the hook acceleration, and on (b, bd) without.
    auto step = [&](double& q, double& qd, bool driven) {
      auto f = [&](double tt, double qq) {
        const double push = driven && tt >= 1.0 && tt < 1.2 ? run.push : 0.0;
        return acc(qq, driven ? hook_ax(tt) : 0.0, push);
      };
      const double k1v = f(t, q), k1x = qd;
      const double k2v = f(t + h / 2, q + h / 2 * k1x), k2x = qd + h / 2 * k1v;
      const double k3v = f(t + h / 2, q + h / 2 * k2x), k3x = qd + h / 2 * k2v;
      const double k4v = f(t + h, q + h * k3x), k4x = qd + h * k3v;
      q += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      qd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    };
    step(a, ad, true);
    step(b, bd, false);
    t += h;
  }
  return est;
}

TEST(CableEstimate, ConvergesToTheTrueLengthOfASwingingPendulum) {
  const CableEstimateParams p;  // nominal 0.6 m
  for (double L : {0.3, 0.9, 1.2}) {
    PendulumRun run;
    run.L = L;
    const auto est = fly(p, run);
    EXPECT_NEAR(est.estimate(), L, 0.02 * L) << "L " << L;
    EXPECT_GT(est.blocks_used(), 10U);
  }
}

TEST(CableEstimate, BothAxesCountAndLargeAnglesAreNotBiased) {
  const CableEstimateParams p;
  PendulumRun run;
  run.L = 0.45;
  run.alpha0 = 1.0;  // 57 deg: sin alpha != alpha by 16 %
  run.beta0 = 0.6;
  run.accel = 0.0;
  const auto est = fly(p, run);
  EXPECT_NEAR(est.estimate(), 0.45, 0.01);
}

TEST(CableEstimate, NoisyRatesStillGiveTheLengthWithinFivePercent) {
  const CableEstimateParams p;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    PendulumRun run;
    run.L = 1.0;
    run.rate_noise = 0.06;  // ~3.4 deg/s, the pot filter's rate noise (docs/swing_sensor.md)
    const auto est = fly(p, run, seed);
    EXPECT_NEAR(est.estimate(), 1.0, 0.05) << "seed " << seed;
  }
}

// A push on the payload is a force the regression does not model: the blocks it spans are left
// out by the median gate. Without the gate (outlier_fraction large) the same run is 10 % off.
TEST(CableEstimate, APushOnThePayloadIsLeftOutOfTheFit) {
  PendulumRun run;
  run.L = 1.2;
  run.alpha0 = 0.2;
  run.accel = 0.5;
  run.push = 8.0;  // 1.6 N on 0.2 kg
  CableEstimateParams p;
  EXPECT_NEAR(fly(p, run).estimate(), 1.2, 0.02 * 1.2);
  p.outlier_fraction = 100.0;
  EXPECT_GT(std::abs(fly(p, run).estimate() - 1.2), 0.1 * 1.2);
}

TEST(CableEstimate, AQuietSwingKeepsTheNominalLength) {
  CableEstimateParams p;
  p.nominal = 0.7;
  PendulumRun run;
  run.alpha0 = 0.0;  // hanging, the vehicle still
  run.accel = 0.0;
  run.rate_noise = 0.03;
  const auto est = fly(p, run);
  EXPECT_EQ(est.blocks_used(), 0U);
  EXPECT_DOUBLE_EQ(est.estimate(), 0.7);
}

TEST(CableEstimate, TheEstimateIsProjectedOntoItsBounds) {
  CableEstimateParams p;
  p.max = 1.0;
  PendulumRun run;
  run.L = 2.0;
  EXPECT_DOUBLE_EQ(fly(p, run).estimate(), 1.0);
  p.max = 2.0;
  p.min = 0.5;
  run.L = 0.3;
  EXPECT_DOUBLE_EQ(fly(p, run).estimate(), 0.5);
}

TEST(CableEstimate, AGapOrANonFiniteSampleStartsANewBlockAndChangesNothing) {
  const CableEstimateParams p;
  CableLengthEstimator est(p);
  const Vector3d v = Vector3d::Zero();
  // A rate jump of 3 rad/s across a 0.5 s gap (longer than the window): no block spans it.
  est.update(Vector2d(0.3, 0.0), Vector2d(0.0, 0.0), v, 0.004);
  est.update(Vector2d(0.3, 0.0), Vector2d(3.0, 0.0), v, 0.5);
  for (int k = 0; k < 5; ++k) est.update(Vector2d(0.3, 0.0), Vector2d(3.0, 0.0), v, 0.004);
  // NaN, infinity and a non-positive dt are ignored.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  est.update(Vector2d(nan, 0.0), Vector2d(0.0, 0.0), v, 0.004);
  est.update(Vector2d(0.3, 0.0), Vector2d(0.0, 0.0), Vector3d(std::numeric_limits<double>::infinity(), 0, 0), 0.004);
  est.update(Vector2d(0.3, 0.0), Vector2d(-9.0, 0.0), v, 0.0);
  EXPECT_EQ(est.blocks_used(), 0U);
  EXPECT_DOUBLE_EQ(est.estimate(), 0.6);
}

// Huge but finite values (1e300 m/s, DBL_MAX rad/s) overflow to infinity inside a block: the
// block is dropped and the estimate stays finite and where it was.
TEST(CableEstimate, HugeFiniteInputDropsTheBlockAndTheEstimateStaysFinite) {
  const CableEstimateParams p;
  CableLengthEstimator est(p);
  const double big = std::numeric_limits<double>::max();
  est.update(Vector2d(0.3, 0.0), Vector2d(0.0, 0.0), Vector3d::Zero(), 0.004);
  for (int k = 0; k < 70; ++k)
    est.update(Vector2d(0.3, 0.0), Vector2d(big, -big), Vector3d(1e300, -1e300, 1e300), 0.004);
  for (int k = 0; k < 70; ++k) est.update(Vector2d(1e300, 0.3), Vector2d(-big, 1.0), Vector3d(-1e300, 0, 0), 0.004);
  EXPECT_TRUE(std::isfinite(est.estimate()));
  EXPECT_DOUBLE_EQ(est.estimate(), 0.6);
}

TEST(CableEstimate, ResetAndAssume) {
  const CableEstimateParams p;
  PendulumRun run;
  run.L = 1.1;
  auto est = fly(p, run);
  ASSERT_NEAR(est.estimate(), 1.1, 0.03);
  est.assume(0.4);
  EXPECT_DOUBLE_EQ(est.estimate(), 0.4);
  est.reset();
  EXPECT_DOUBLE_EQ(est.estimate(), 0.6);
  EXPECT_EQ(est.blocks_used(), 0U);
}

TEST(CableEstimate, InconsistentParametersThrow) {
  CableEstimateParams p;
  p.min = 0.8;  // above nominal 0.6
  EXPECT_THROW(CableLengthEstimator{p}, std::invalid_argument);
  p = {};
  p.blocks = 0;
  EXPECT_THROW(CableLengthEstimator{p}, std::invalid_argument);
}

SwingScheduleParams table() {
  SwingScheduleParams s;
  s.cable = {0.3, 0.6, 1.2};
  s.upsilon_u = {0.02, 0.01, 0.004};
  s.gamma_u = {-0.04, -0.01, 0.01};
  return s;
}

TEST(SwingSchedule, PiecewiseLinearAndClampedAtTheEnds) {
  const auto s = table();
  auto [yu, gu] = scheduled_swing_gains(s, 0.45);  // half-way 0.3 .. 0.6
  EXPECT_DOUBLE_EQ(yu, 0.015);
  EXPECT_DOUBLE_EQ(gu, -0.025);
  std::tie(yu, gu) = scheduled_swing_gains(s, 1.0);  // 2/3 of 0.6 .. 1.2
  EXPECT_NEAR(yu, 0.01 - 2.0 / 3.0 * 0.006, 1e-15);
  EXPECT_NEAR(gu, -0.01 + 2.0 / 3.0 * 0.02, 1e-15);
  std::tie(yu, gu) = scheduled_swing_gains(s, 0.1);
  EXPECT_DOUBLE_EQ(yu, 0.02);
  std::tie(yu, gu) = scheduled_swing_gains(s, 5.0);
  EXPECT_DOUBLE_EQ(gu, 0.01);
  std::tie(yu, gu) = scheduled_swing_gains(s, 0.6);
  EXPECT_DOUBLE_EQ(yu, 0.01);
}

TEST(SwingSchedule, MalformedTablesAreRefused) {
  EXPECT_NO_THROW(check_schedule(SwingScheduleParams{}));
  auto s = table();
  s.gamma_u.pop_back();
  EXPECT_THROW(check_schedule(s), std::invalid_argument);
  s = table();
  s.cable = {0.3, 0.3, 1.2};
  EXPECT_THROW(check_schedule(s), std::invalid_argument);
  s = table();
  s.cable = {0.6};
  s.upsilon_u = {0.01};
  s.gamma_u = {0.0};
  EXPECT_THROW(check_schedule(s), std::invalid_argument);
  AntiSwingParams p;
  p.swing_schedule = table();
  p.swing_schedule.upsilon_u = {0.1};
  EXPECT_THROW(AntiSwingController("x", p), std::invalid_argument);
}

// A bad table in a gains file stops the load with one line naming the file, the key, the value
// and what was expected.
TEST(SwingSchedule, ABadTableInAFileIsOneLineNamingFileKeyValueAndExpectation) {
  const auto file = std::filesystem::path(::testing::TempDir()) / "bad_schedule.yaml";
  const auto expect_error = [&](const std::string& body, const std::string& key, const std::string& value) {
    std::ofstream(file) << "type: anti_swing\nanti_swing:\n  swing_schedule:\n" << body;
    try {
      (void)config::load_file<ControllerConfig>(file);
      ADD_FAILURE() << "accepted: " << body;
    } catch (const config::ConfigError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.find('\n'), std::string::npos) << m;
      EXPECT_NE(m.find(file.string()), std::string::npos) << m;
      EXPECT_NE(m.find("key '" + key + "'"), std::string::npos) << m;
      EXPECT_NE(m.find("value '" + value + "'"), std::string::npos) << m;
    }
  };
  expect_error("    cable: [0.3, 0.9]\n    upsilon_u: [0.01]\n    gamma_u: [0, 0]\n",
               "anti_swing.swing_schedule.upsilon_u", "1 number(s)");
  expect_error("    cable: [0.9, 0.3]\n    upsilon_u: [0.01, 0.01]\n    gamma_u: [0, 0]\n",
               "anti_swing.swing_schedule.cable", "[0.9, 0.3]");
  expect_error("    estimate:\n      nominal: 3\n", "anti_swing.swing_schedule.estimate.nominal", "3");
  std::ofstream(file) << "type: anti_swing\n";
  EXPECT_NO_THROW((void)config::load_file<ControllerConfig>(file));
}

// The law reads Upsilon_u, Gamma_u from the schedule at the estimate: with only a swing rate in
// the state, r_x = Yu s_u alpha_x' (2.6), so r_x / (s_u alpha_x') is the scheduled Upsilon_u.
TEST(SwingSchedule, TheLawUsesTheGainsAtTheEstimatedLength) {
  AntiSwingParams p;
  p.swing_schedule = table();
  AntiSwingController law("x", p);
  EXPECT_DOUBLE_EQ(law.upsilon_u()[0], 0.01);  // nominal 0.6 m until the estimate moves
  State8 s;
  s.qd(idx::kAlphaX) = 0.5;
  law.assume_cable_length(0.45);
  EXPECT_DOUBLE_EQ(law.upsilon_u()[1], 0.015);
  EXPECT_DOUBLE_EQ(law.evaluate(s, Vector6d::Zero()).r(idx::kX), 0.015 * 0.5);
  law.assume_cable_length(1.2);
  EXPECT_DOUBLE_EQ(law.evaluate(s, Vector6d::Zero()).r(idx::kX), 0.004 * 0.5);
  EXPECT_DOUBLE_EQ(law.status().cable_length, 1.2);
  law.reset();
  EXPECT_DOUBLE_EQ(law.cable_length_estimate(), 0.6);
  // Without a table the fixed gains, and the status says 0 (no schedule).
  AntiSwingController fixed("y", AntiSwingParams{});
  EXPECT_DOUBLE_EQ(fixed.upsilon_u()[0], AntiSwingParams{}.upsilon_u[0]);
  EXPECT_DOUBLE_EQ(fixed.status().cable_length, 0.0);
}

// With lambda and gamma_a in the table the law's x, y rows use them at the estimate, the z and
// attitude rows keep the law's own; with only a position error e_x in the state (2.6)-(2.8) give
// r_x = Gamma_a,x e_x and v_x = -Lambda_x r_x, so v_x / e_x = -Lambda_x Gamma_a,x.
TEST(SwingSchedule, TheLateralRowsUseTheirScheduledLambdaAndGammaA) {
  AntiSwingParams p;
  p.robust_adaptive = false;
  p.swing_schedule = table();
  p.swing_schedule.lambda = {2.0, 1.6, 1.0};
  p.swing_schedule.gamma_a = {2.0, 3.0, 4.0};
  AntiSwingController law("x", p);
  EXPECT_DOUBLE_EQ(law.lambda()(0), 1.6);  // nominal 0.6 m
  law.assume_cable_length(0.45);           // half-way 0.3 .. 0.6
  EXPECT_DOUBLE_EQ(law.lambda()(1), 1.8);
  EXPECT_DOUBLE_EQ(law.gamma_a()(0), 2.5);
  EXPECT_DOUBLE_EQ(law.lambda()(2), p.lambda[2]);
  EXPECT_DOUBLE_EQ(law.gamma_a()(3), p.gamma_a[3]);
  State8 s;
  s.q(idx::kX) = 0.1;
  const auto t = law.evaluate(s, Vector6d::Zero());
  EXPECT_DOUBLE_EQ(t.r(idx::kX), 2.5 * 0.1);
  EXPECT_NEAR(t.v(idx::kX), -1.8 * 2.5 * 0.1, 1e-15);
  law.assume_cable_length(2.0);  // held at the table's end
  EXPECT_DOUBLE_EQ(law.lambda()(0), 1.0);
  EXPECT_DOUBLE_EQ(law.gamma_a()(1), 4.0);
  // Without these columns the law's own lambda, gamma_a at every length.
  p.swing_schedule = table();
  AntiSwingController own("y", p);
  own.assume_cable_length(0.3);
  EXPECT_DOUBLE_EQ(own.lambda()(0), p.lambda[0]);
  EXPECT_DOUBLE_EQ(own.gamma_a()(1), p.gamma_a[1]);
}

TEST(SwingSchedule, LateralColumnsOfTheWrongSizeOrNotPositiveAreRefused) {
  auto s = table();
  s.lambda = {1.0, 1.0};
  EXPECT_THROW(check_schedule(s), std::invalid_argument);
  s.lambda = {1.0, 0.0, 1.0};
  EXPECT_THROW(check_schedule(s), std::invalid_argument);
  s.lambda = {1.0, 1.0, 1.0};
  EXPECT_NO_THROW(check_schedule(s));
  s.gamma_a = {1.0, -1.0, 1.0};
  try {
    check_schedule(s, "anti_swing.swing_schedule");
    ADD_FAILURE() << "accepted gamma_a -1";
  } catch (const config::RuleViolation& e) {
    EXPECT_NE(std::string(e.what()).find("gamma_a"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace antiswing::control
