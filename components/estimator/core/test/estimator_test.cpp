// Unit tests of the estimator core on synthetic inputs (docs/estimator.md, "Tests").
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "antiswing/estimator/estimator.hpp"
#include "antiswing/math/rotation.hpp"

namespace antiswing::estimator {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInfinity = std::numeric_limits<double>::infinity();

ImuMeasurement imu_at(std::int64_t t, const Vector3d& gyro = Vector3d::Zero(),
                      const Vector3d& accel = Vector3d(0.0, 0.0, math::kGravity)) {
  return ImuMeasurement{t, gyro, accel};
}
PoseMeasurement pose_at(std::int64_t t, const Vector3d& p = Vector3d(0.0, 0.0, 1.0),
                        const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity()) {
  return PoseMeasurement{t, p, q};
}

/// A vehicle at rest: IMU every 2 ms, pose every 8 ms (delivered with `latency_ms`), swing every 5 ms.
struct Hover {
  Estimator est;
  Vector3d gyro_bias = Vector3d::Zero(), accel_bias = Vector3d::Zero();
  Vector3d p = Vector3d(0.3, -0.2, 1.0);
  Vector2d alpha = Vector2d(0.05, -0.02);
  explicit Hover(const EstimatorParams& prm = {}) : est(prm) {}
  /// Runs from t0 to t1 (ms). Poses in [drop_from, drop_to) are not delivered.
  void run(int t0, int t1, int latency_ms = 8, int drop_from = -1, int drop_to = -1) {
    for (int t = t0; t < t1; ++t) {
      const std::int64_t tn = t * kMs;
      if (t % 2 == 0) est.add_imu(imu_at(tn, gyro_bias, Vector3d(0.0, 0.0, math::kGravity) + accel_bias));
      const int tp = t - latency_ms;
      if (tp >= 0 && tp % 8 == 0 && !(tp >= drop_from && tp < drop_to)) est.add_pose(pose_at(tp * kMs, p));
      if (t % 5 == 0 && t >= 20) est.add_swing(SwingMeasurement{(t - 2) * kMs, alpha, std::nullopt});
    }
  }
};

TEST(EstimatorParams, RejectsNonPositiveAndNonFinite) {
  EstimatorParams p;
  p.mocap_position_std = 0.0;
  EXPECT_THROW(Estimator{p}, std::invalid_argument);
  p = {};
  p.history_s = kNan;
  EXPECT_THROW(Estimator{p}, std::invalid_argument);
  p = {};
  p.reset_after_rejections = 0;
  EXPECT_THROW(Estimator{p}, std::invalid_argument);
  EXPECT_NO_THROW(Estimator{EstimatorParams{}});
}

TEST(EulerZyx, InvertsTheProjectsRotation) {
  for (const Vector3d& e : {Vector3d(0.1, -0.2, 0.3), Vector3d(-0.7, 0.5, -2.9), Vector3d(0.0, 1.2, 3.0)}) {
    const Vector3d back = euler_zyx(math::R_WB(e.x(), e.y(), e.z()));
    EXPECT_NEAR(back.x(), e.x(), 1e-12);
    EXPECT_NEAR(back.y(), e.y(), 1e-12);
    EXPECT_NEAR(back.z(), e.z(), 1e-12);
  }
}

TEST(SwingModel, SmallAnglePendulumAndTiltedEquilibrium) {
  const double L = 0.6;
  // At rest below a still attachment point: ax'' = -(g/L) ax, ay'' = -(g/L) ay (small angles).
  const Vector2d acc = swing_acceleration(Vector4d(0.01, -0.02, 0.0, 0.0), Vector3d::Zero(), L);
  EXPECT_NEAR(acc.x(), -math::kGravity / L * std::sin(0.01) / std::cos(0.02), 1e-9);
  EXPECT_NEAR(acc.y(), -math::kGravity / L * std::cos(0.01) * std::sin(-0.02), 1e-9);
  // Attachment accelerating along +X_W at a: the payload hangs back at ax = -atan(a/g).
  const double a = 2.0;
  const Vector2d eq =
      swing_acceleration(Vector4d(-std::atan(a / math::kGravity), 0.0, 0.0, 0.0), Vector3d(a, 0.0, 0.0), L);
  EXPECT_NEAR(eq.x(), 0.0, 1e-12);
  EXPECT_NEAR(eq.y(), 0.0, 1e-12);
  // Along +Y_W: ay = -atan(a/g).
  const Vector2d eqy =
      swing_acceleration(Vector4d(0.0, -std::atan(a / math::kGravity), 0.0, 0.0), Vector3d(0.0, a, 0.0), L);
  EXPECT_NEAR(eqy.y(), 0.0, 1e-12);
}

TEST(SwingBodyToWorld, LevelIsIdentityAndYawRotatesTheAxes) {
  const Vector2d b(0.2, -0.1);
  const Vector2d w = swing_body_to_world(b, Matrix3d::Identity());
  EXPECT_NEAR(w.x(), b.x(), 1e-12);
  EXPECT_NEAR(w.y(), b.y(), 1e-12);
  // Yawed by 90 deg: a cable toward +X_B points toward +Y_W.
  const Vector2d w90 = swing_body_to_world(Vector2d(0.2, 0.0), math::R_WB(0.0, 0.0, M_PI / 2.0));
  EXPECT_NEAR(w90.x(), 0.0, 1e-12);
  EXPECT_NEAR(w90.y(), 0.2, 1e-12);
  // Pitched by theta (nose down) with the cable hanging straight down in W: the pot reads +theta.
  const double th = 0.1;
  const Vector2d wp = swing_body_to_world(Vector2d(th, 0.0), math::R_WB(0.0, th, 0.0));
  EXPECT_NEAR(wp.x(), 0.0, 1e-12);
}

TEST(Estimator, NoStateBeforeTheFirstPoseAndImu) {
  Estimator est;
  EXPECT_FALSE(est.estimate(0));
  EXPECT_EQ(est.add_pose(pose_at(0)), InputResult::kNotReady);  // no IMU yet
  EXPECT_EQ(est.add_swing(SwingMeasurement{0, Vector2d::Zero(), std::nullopt}), InputResult::kNotReady);
  EXPECT_EQ(est.add_imu(imu_at(1 * kMs)), InputResult::kAccepted);
  EXPECT_FALSE(est.estimate(1 * kMs));
  EXPECT_EQ(est.add_pose(pose_at(2 * kMs)), InputResult::kAccepted);
  const auto e = est.estimate(2 * kMs);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->pose_valid);
  EXPECT_FALSE(e->swing_valid);
  EXPECT_FALSE(e->valid);  // require_swing
  EXPECT_NEAR(e->x.q[idx::kZ], 1.0, 1e-12);
}

TEST(Estimator, HoverConvergesAndEstimatesTheBiases) {
  Hover h;
  h.gyro_bias = Vector3d(0.01, -0.008, 0.005);
  h.accel_bias = Vector3d(0.08, -0.05, 0.1);
  h.run(0, 20000);
  const auto e = h.est.estimate(20000 * kMs);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->valid);
  EXPECT_LT((e->x.q.head<3>() - h.p).norm(), 1e-3);
  EXPECT_LT(e->x.qd.head<3>().norm(), 1e-3);
  EXPECT_LT(e->x.q.segment<3>(3).norm(), 1e-3);
  EXPECT_LT(e->x.qd.segment<3>(3).norm(), 1e-3);
  EXPECT_LT((h.est.gyro_bias() - h.gyro_bias).norm(), 1e-3);
  EXPECT_LT((h.est.accel_bias() - h.accel_bias).norm(), 0.01);
  EXPECT_NEAR(e->x.q[idx::kAlphaX], h.alpha.x(), 1e-3);
  EXPECT_NEAR(e->x.q[idx::kAlphaY], h.alpha.y(), 1e-3);
  // The quality figure: small and finite, positions better than one mocap sample.
  for (int i = 0; i < 8; ++i) {
    EXPECT_GT(e->q_std[i], 0.0);
    EXPECT_LT(e->q_std[i], 0.01);
  }
  EXPECT_LT(e->q_std[0], 0.001);
  EXPECT_EQ(h.est.stats().rejected(), 0u);
  EXPECT_EQ(h.est.stats().pose_gated, 0u);
}

TEST(Estimator, RejectsAndCountsBadInputs) {
  Hover h;
  h.run(0, 200);
  const auto before = h.est.estimate(200 * kMs);
  ASSERT_TRUE(before);
  Estimator& est = h.est;
  EXPECT_EQ(est.add_imu(imu_at(201 * kMs, Vector3d(kNan, 0, 0))), InputResult::kNonFinite);
  EXPECT_EQ(est.add_imu(imu_at(202 * kMs, Vector3d::Zero(), Vector3d(0, 0, INFINITY))), InputResult::kNonFinite);
  EXPECT_EQ(est.add_pose(pose_at(195 * kMs, Vector3d(kNan, 0, 1))), InputResult::kNonFinite);
  Eigen::Quaterniond qnan(kNan, 0, 0, 0);
  EXPECT_EQ(est.add_pose(pose_at(195 * kMs, Vector3d(0, 0, 1), qnan)), InputResult::kNonFinite);
  EXPECT_EQ(est.add_swing(SwingMeasurement{199 * kMs, Vector2d(kNan, 0), std::nullopt}), InputResult::kNonFinite);
  EXPECT_EQ(est.stats().non_finite, 5u);
  // Out of order: not newer than the last of its kind.
  EXPECT_EQ(est.add_imu(imu_at(100 * kMs)), InputResult::kOutOfOrder);
  EXPECT_EQ(est.add_pose(pose_at(100 * kMs)), InputResult::kOutOfOrder);
  EXPECT_EQ(est.add_swing(SwingMeasurement{100 * kMs, Vector2d::Zero(), std::nullopt}), InputResult::kOutOfOrder);
  EXPECT_EQ(est.stats().out_of_order, 3u);
  // Absurd: beyond the plausibility limits.
  EXPECT_EQ(est.add_imu(imu_at(203 * kMs, Vector3d(100.0, 0, 0))), InputResult::kAbsurd);
  EXPECT_EQ(est.add_pose(pose_at(199 * kMs, Vector3d(1e4, 0, 0))), InputResult::kAbsurd);
  EXPECT_EQ(est.add_pose(pose_at(199 * kMs, Vector3d(0, 0, 1), Eigen::Quaterniond(2.0, 0, 0, 0))),
            InputResult::kAbsurd);
  EXPECT_EQ(est.add_swing(SwingMeasurement{199 * kMs, Vector2d(1.6, 0), std::nullopt}), InputResult::kAbsurd);
  EXPECT_EQ(est.stats().absurd, 4u);
  const auto after = est.estimate(200 * kMs);
  ASSERT_TRUE(after);
  EXPECT_TRUE(after->x.q.allFinite());
  EXPECT_EQ(after->x.q, before->x.q);  // nothing rejected reached the state
}

TEST(Estimator, LateMeasurementOlderThanTheHistoryIsTooOld) {
  EstimatorParams p;
  p.history_s = 0.05;
  Estimator fresh(p);
  for (int t = 0; t <= 200; t += 2) fresh.add_imu(imu_at(t * kMs));
  ASSERT_EQ(fresh.add_pose(pose_at(196 * kMs)), InputResult::kAccepted);
  for (int t = 202; t <= 400; t += 2) fresh.add_imu(imu_at(t * kMs));
  EXPECT_EQ(fresh.add_swing(SwingMeasurement{300 * kMs, Vector2d::Zero(), std::nullopt}), InputResult::kTooOld);
  EXPECT_EQ(fresh.stats().too_old, 1u);
  EXPECT_EQ(fresh.add_swing(SwingMeasurement{390 * kMs, Vector2d::Zero(), std::nullopt}), InputResult::kAccepted);
}

TEST(Estimator, GatesAnOutlierPoseAndReinitialisesAfterConsecutiveOnes) {
  EstimatorParams prm;
  prm.reset_after_rejections = 5;
  Hover h(prm);
  h.run(0, 2000);
  const std::uint64_t resets = h.est.stats().nav_resets;
  // One pose 0.5 m off: gated, counted, no effect.
  EXPECT_EQ(h.est.add_pose(pose_at(1995 * kMs, h.p + Vector3d(0.5, 0, 0))), InputResult::kGated);
  EXPECT_EQ(h.est.stats().pose_gated, 1u);
  EXPECT_LT((h.est.estimate(2000 * kMs)->x.q.head<3>() - h.p).norm(), 1e-3);
  // The vehicle "teleports" (or the mocap re-origins): after 5 consecutive gated poses the
  // filter re-initialises from the new pose instead of rejecting it forever.
  h.p += Vector3d(0.5, 0.0, 0.0);
  h.run(2000, 2100);
  EXPECT_EQ(h.est.stats().nav_resets, resets + 1);
  EXPECT_EQ(h.est.stats().pose_gated, 5u);
  const auto e = h.est.estimate(2100 * kMs);
  ASSERT_TRUE(e);
  EXPECT_LT((e->x.q.head<3>() - h.p).norm(), 0.01);
}

/// A payload at rest under a still vehicle is pushed at t = 1 s: its swing rate jumps from 0 to
/// `kick` rad/s (a push is an impulse on the payload, so the angle is continuous and the rate
/// is not). The swing is measured every `period_ms` and delivered `latency_ms` late; validity
/// is judged every millisecond, as the node's ticks would. The truth is the pendulum
/// ax'' = -(g/L) sin(ax) (ay = 0), integrated here with RK4 at 0.1 ms, not with the
/// estimator's model.
struct PushedSwing {
  EstimatorParams prm;
  double kick = 4.0;
  int period_ms = 10, latency_ms = 15;
  int invalid_ms_after_push = 0;         // ms after the push with swing_valid false
  double rate_err_at_reset = kInfinity;  // |estimated - true rate| just after the first reset
  std::uint64_t swing_resets = 0, swing_gated = 0;
  void run() {
    Estimator est(prm);
    const double w2 = math::kGravity / prm.cable_length;
    double ax = 0.0, axd = 0.0;
    std::vector<double> angle(2001, 0.0), rate(2001, 0.0);  // truth per ms
    for (std::size_t t = 0; t <= 2000; ++t) {
      if (t == 1000) axd += kick;
      angle[t] = ax;
      rate[t] = axd;
      for (int k = 0; k < 10; ++k) {  // RK4 over 1 ms in 10 steps
        const double h = 1e-4;
        const double k1a = axd, k1b = -w2 * std::sin(ax);
        const double k2a = axd + 0.5 * h * k1b, k2b = -w2 * std::sin(ax + 0.5 * h * k1a);
        const double k3a = axd + 0.5 * h * k2b, k3b = -w2 * std::sin(ax + 0.5 * h * k2a);
        const double k4a = axd + h * k3b, k4b = -w2 * std::sin(ax + h * k3a);
        ax += h / 6.0 * (k1a + 2 * k2a + 2 * k3a + k4a);
        axd += h / 6.0 * (k1b + 2 * k2b + 2 * k3b + k4b);
      }
    }
    for (int t = 0; t <= 2000; ++t) {
      const std::int64_t tn = t * kMs;
      if (t % 2 == 0) est.add_imu(imu_at(tn));
      if (t >= 8 && (t - 8) % 8 == 0) est.add_pose(pose_at((t - 8) * kMs));
      const int ts = t - latency_ms;
      if (ts >= 20 && ts % period_ms == 0) {
        const auto resets = est.stats().swing_resets;
        const auto i = static_cast<std::size_t>(ts);
        est.add_swing(SwingMeasurement{ts * kMs, Vector2d(angle[i], 0.0), std::nullopt});
        const auto e = est.estimate(tn);
        if (resets == 0 && est.stats().swing_resets > 0 && e) {
          rate_err_at_reset = std::abs(e->x.qd[idx::kAlphaX] - rate[static_cast<std::size_t>(e->t_ns / kMs)]);
        }
      }
      const auto e = est.estimate(tn);
      if (t > 1000 && e && !e->swing_valid) ++invalid_ms_after_push;
    }
    swing_resets = est.stats().swing_resets;
    swing_gated = est.stats().swing_gated;
  }
};

TEST(Estimator, APushedSwingOutrunsTheGateButTheStateStaysValid) {
  // A push on a 0.08 kg payload on 0.4 m (seed 158 of the evaluation envelope): the gate
  // rejects the swing, whose rate the filter's model cannot change in one step. The run of
  // gated samples re-initialises the filter at half of swing_timeout_s (count 10 would take
  // 80 ms at 125 Hz, past the 100 ms timeout with 15 ms of latency), so the state never turns
  // invalid and the monitor does not fail safe.
  PushedSwing p;
  p.prm.cable_length = 0.4;
  p.run();
  EXPECT_GT(p.swing_gated, 0u);  // the push is outside the gate: the case is the one meant
  EXPECT_GE(p.swing_resets, 1u);
  EXPECT_EQ(p.invalid_ms_after_push, 0);
}

TEST(Estimator, AReinitialisedSwingStartsAtTheRateTheGatedSamplesMoveAt) {
  // The re-initialisation restarts the rate at the gated run's slope, not at 0: just after it
  // the rate is within 0.5 rad/s of the truth (a 4 rad/s kick; restarting at 0 starts 3-4
  // rad/s off, a transient the swing damping of every law would act on).
  PushedSwing p;
  p.prm.cable_length = 0.4;
  p.run();
  ASSERT_GE(p.swing_resets, 1u);
  EXPECT_LT(p.rate_err_at_reset, 0.5);
  EXPECT_EQ(p.swing_resets, 1u);
}

TEST(Estimator, TwoRogueSwingSamplesAfterAGapAreGatedWithoutAReinitialisation) {
  // The time rule needs three gated samples: two rogue ones (a glitching pot) arriving 80 ms
  // after the last fused sample, past half of swing_timeout_s, are rejected and leave the
  // swing estimate alone; the next good sample is fused again.
  Hover h;
  h.run(0, 2000);
  for (int t = 2000; t <= 2090; t += 2) {  // IMU and poses on, no swing for 85 ms
    h.est.add_imu(imu_at(t * kMs));
    if (t % 8 == 0) h.est.add_pose(pose_at((t - 8) * kMs, h.p));
  }
  const auto before = h.est.stats();
  EXPECT_EQ(h.est.add_swing(SwingMeasurement{2078 * kMs, Vector2d(0.6, -0.5), std::nullopt}), InputResult::kGated);
  EXPECT_EQ(h.est.add_swing(SwingMeasurement{2079 * kMs, Vector2d(-0.6, 0.5), std::nullopt}), InputResult::kGated);
  EXPECT_EQ(h.est.stats().swing_resets, before.swing_resets);
  EXPECT_EQ(h.est.add_swing(SwingMeasurement{2080 * kMs, h.alpha, std::nullopt}), InputResult::kAccepted);
  const auto e = h.est.estimate(2080 * kMs);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->x.q[idx::kAlphaX], h.alpha.x(), 2e-3);
  EXPECT_NEAR(e->x.q[idx::kAlphaY], h.alpha.y(), 2e-3);
}

TEST(Estimator, APoseReinitialisationTakesTheVelocityOfTheGatedPoses) {
  // The vehicle flies at 1 m/s along X when the mocap re-origins by 0.5 m: the gated poses
  // re-initialise the filter with their own motion, so the velocity right after it is 1 m/s,
  // not 0 (which the old re-initialisation set, with init_velocity_std 0.5 m/s).
  EstimatorParams prm;
  prm.reset_after_rejections = 5;
  Estimator est(prm);
  const double v = 1.0;
  auto p_at = [&](int t) { return Vector3d(v * 1e-3 * t + (t >= 2000 ? 0.5 : 0.0), 0.0, 1.0); };
  std::optional<std::int64_t> reset_t;
  for (int t = 0; t <= 2200; ++t) {
    if (t % 2 == 0) est.add_imu(imu_at(t * kMs));
    const int tp = t - 8;
    if (tp < 0 || tp % 8 != 0) continue;
    const auto resets = est.stats().nav_resets;
    est.add_pose(pose_at(tp * kMs, p_at(tp)));
    if (tp > 1000 && !reset_t && est.stats().nav_resets > resets) {
      reset_t = tp;
      const auto e = est.estimate(t * kMs);
      ASSERT_TRUE(e);
      EXPECT_NEAR(e->x.qd[idx::kX], v, 0.05);
      EXPECT_NEAR(e->x.q[idx::kX], p_at(static_cast<int>(e->t_ns / kMs)).x(), 0.01);
    }
  }
  ASSERT_TRUE(reset_t);
  EXPECT_GE(*reset_t, 2000);
}

TEST(Estimator, AReinitialisationAcrossAJumpTakesTheVelocityOfThePosesAfterIt) {
  // The simulator's SIM_RESET in a launched graph (LaunchFlight.RestartEstimatorMidFlight...):
  // the vehicle falls (free fall for 1 s, 9.8 m/s at the end), the last poses before the reset
  // fail the gate, then the body is back on its stand 6 m higher, at rest. The gated run
  // straddles the jump: its least-squares slope is tens of m/s upwards, and a filter
  // restarted at that velocity drifts out of the gate again within a few samples. The velocity
  // must come from the poses after the jump (consecutive poses farther apart than max_speed
  // allows are a discontinuity, not a motion).
  Estimator est;
  auto falling = [](int t) { return t >= 1000 && t < 2000; };
  auto p_at = [&](int t) {
    const double s = (t - 1000) * 1e-3;
    return falling(t) ? Vector3d(0.0, 0.0, 1.0 - 0.5 * math::kGravity * s * s) : Vector3d(0.0, 0.0, 1.0);
  };
  double worst_v = 0.0;
  bool valid_at_end = false;
  for (int t = 0; t <= 3000; ++t) {
    if (t % 2 == 0)
      est.add_imu(imu_at(t * kMs, Vector3d::Zero(), falling(t) ? Vector3d::Zero() : Vector3d(0, 0, math::kGravity)));
    if (t % 8 == 0) {
      Vector3d p = p_at(t);
      if (t >= 1976 && t < 2000) p.z() += 0.05;  // the last 3 frames of the fall 5 cm off (gated)
      est.add_pose(pose_at(t * kMs, p));
    }
    if (t > 2000 && t % 4 == 0) {
      const auto e = est.estimate(t * kMs);
      ASSERT_TRUE(e);
      if (est.stats().nav_resets > 0) worst_v = std::max(worst_v, e->x.qd.head<3>().norm());
      valid_at_end = e->pose_valid && (e->x.q.head<3>() - p_at(t)).norm() < 0.01;
    }
  }
  EXPECT_GE(est.stats().nav_resets, 1u);
  EXPECT_LT(worst_v, 1.0);  // m/s, after the first re-initialisation
  EXPECT_TRUE(valid_at_end);
}

TEST(Estimator, StartedOnAVehicleMovingFasterThanItsInitialVelocityStdItConvergesByReinitialising) {
  // `antiswing restart estimator` while the vehicle moves at 4 m/s: the filter starts at the
  // first pose with velocity 0 (init_velocity_std 0.5 m/s), so the next poses fail the gate and
  // its position variance passes max_position_std within a few samples (pose lost). A lost
  // filter resets its position to each rejected pose but keeps its velocity; those resets must
  // count towards reset_after_rejections like the gated poses, or the filter alternates between
  // gated and reset for ever with its velocity still 0.
  Estimator est;
  const double v = 4.0;  // m/s along X
  auto p_at = [&](int t) { return Vector3d(v * 1e-3 * t, 0.0, 1.0); };
  bool converged = false;
  for (int t = 0; t <= 1500; ++t) {
    if (t % 2 == 0) est.add_imu(imu_at(t * kMs));
    if (t % 8 == 0) est.add_pose(pose_at(t * kMs, p_at(t)));
    if (t >= 1000 && t % 4 == 0) {
      const auto e = est.estimate(t * kMs);
      ASSERT_TRUE(e);
      EXPECT_TRUE(e->pose_valid) << t;
      EXPECT_NEAR(e->x.qd[idx::kX], v, 0.1) << t;
      converged = true;
    }
  }
  EXPECT_TRUE(converged);
  EXPECT_GE(est.stats().nav_resets, 1u);
}

TEST(Estimator, PredictsThroughADropoutThenInvalidThenRecovers) {
  EstimatorParams prm;
  prm.pose_timeout_s = 0.2;
  Hover h(prm);
  h.run(0, 3000);
  // No pose with a sample time in [3000, 3300) ms.
  h.run(3000, 3150, 8, 3000, 3300);
  auto e = h.est.estimate(3150 * kMs);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->pose_valid);  // 150 ms without a pose: still predicting
  EXPECT_LT((e->x.q.head<3>() - h.p).norm(), 0.01);
  h.run(3150, 3250, 8, 3000, 3300);
  e = h.est.estimate(3250 * kMs);
  ASSERT_TRUE(e);
  EXPECT_FALSE(e->pose_valid);  // > 0.2 s since the last fused pose
  EXPECT_FALSE(e->valid);
  EXPECT_TRUE(e->x.q.allFinite());
  EXPECT_GT(e->q_std[0], 1e-4);  // the covariance grew
  h.run(3250, 3400, 8, 3000, 3300);
  e = h.est.estimate(3400 * kMs);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->pose_valid);
  EXPECT_TRUE(e->valid);
  EXPECT_LT((e->x.q.head<3>() - h.p).norm(), 2e-3);
}

// The envelope's occlusions (config/envelope/eval.yaml): bursts of up to 30 frames (0.25 s)
// that can follow each other back to back, seen 30 ms late. Two chained bursts are 0.5 s
// without a pose: the filter dead-reckons on the IMU and stays valid while its position
// variance is small, and the first pose after the gap is fused, not gated.
TEST(Estimator, TwoChainedMocapBurstsAreDeadReckonedValid) {
  Hover h;
  h.run(0, 3000, 30);
  // No pose sampled in [3000, 3500) ms; poses arrive 30 ms after their sample time.
  for (int t = 3000; t < 3560; t += 10) {
    h.run(t, t + 10, 30, 3000, 3500);
    const auto e = h.est.estimate((t + 10) * kMs);
    ASSERT_TRUE(e);
    EXPECT_TRUE(e->pose_valid) << t;  // 0.3 s (the former timeout) is passed at ~3290 ms
    EXPECT_TRUE(e->valid) << t;
    EXPECT_LT(e->q_std.head<3>().maxCoeff(), h.est.params().max_position_std) << t;
    EXPECT_LT((e->x.q.head<3>() - h.p).norm(), 0.005) << t;
  }
  h.run(3560, 3700, 30, 3000, 3500);
  EXPECT_EQ(h.est.stats().pose_gated, 0u);
  EXPECT_EQ(h.est.stats().pose_lost_resets, 0u);
  EXPECT_LT(h.est.estimate(3700 * kMs)->q_std[0], 1e-3);
}

// A real loss of mocap: valid ends pose_timeout_s (1.0 s) after the newest fused pose's
// sample time, whatever the covariance; the safety monitor fails safe on valid = false.
TEST(Estimator, ARealLossOfMocapEndsValidAtThePoseTimeout) {
  Hover h;
  h.run(0, 2000);
  // The last pose delivered is sampled at 1992 ms (8 ms late at 2000 ms).
  h.run(2000, 2980, 8, 1993, 100000);
  auto e = h.est.estimate(2980 * kMs);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->pose_valid);  // 0.988 s: the covariance is small, the time not out yet
  EXPECT_LT(e->q_std.head<3>().maxCoeff(), h.est.params().max_position_std);
  h.run(2980, 3000, 8, 1993, 100000);
  e = h.est.estimate(3000 * kMs);
  ASSERT_TRUE(e);
  EXPECT_FALSE(e->pose_valid);  // 1.008 s > pose_timeout_s
  EXPECT_FALSE(e->valid);
  EXPECT_TRUE(e->x.q.allFinite());
  h.run(3000, 5000, 8, 1993, 100000);
  EXPECT_FALSE(h.est.estimate(5000 * kMs)->valid);  // and stays not valid
}

// The variance decides before the timeout when the filter knows it is uncertain: here an
// accelerometer modelled ~170 times noisier than the shipped one, so the position 1-sigma
// passes 2 cm about 0.2 s into the gap.
TEST(Estimator, APositionVarianceAboveTheLimitIsNotValidBeforeTheTimeout) {
  EstimatorParams prm;
  prm.accel_noise_density = 0.5;
  Hover h(prm);
  h.run(0, 2000);
  ASSERT_TRUE(h.est.estimate(2000 * kMs)->valid);
  h.run(2000, 2100, 8, 1993, 100000);
  ASSERT_TRUE(h.est.estimate(2100 * kMs)->pose_valid);
  h.run(2100, 2220, 8, 1993, 100000);
  const auto e = h.est.estimate(2220 * kMs);
  ASSERT_TRUE(e);
  EXPECT_GT(e->q_std.head<3>().maxCoeff(), prm.max_position_std);
  EXPECT_FALSE(e->pose_valid);  // 0.23 s: well within the timeout (and the former 0.3 s), but too uncertain
  EXPECT_FALSE(e->valid);
}

// After the position was declared lost, the first pose is the truth: it resets position and
// attitude (velocity and biases kept) instead of being gated; the vehicle moved 0.4 m while
// the IMU (at rest) could not see it.
TEST(Estimator, TheFirstPoseAfterTheLossResetsInsteadOfBeingGated) {
  Hover h;
  h.run(0, 2000);
  h.run(2000, 3400, 8, 1993, 3400);
  ASSERT_FALSE(h.est.estimate(3400 * kMs)->valid);
  const Vector3d bias_before = h.est.accel_bias();
  h.p += Vector3d(0.4, 0.0, 0.0);
  h.run(3400, 3420, 8, 1993, 3400);  // poses sampled from 3400 ms on arrive from 3408 ms on
  EXPECT_EQ(h.est.stats().pose_lost_resets, 1u);
  EXPECT_EQ(h.est.stats().pose_gated, 0u);
  const auto e = h.est.estimate(3420 * kMs);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->pose_valid);
  EXPECT_LT((e->x.q.head<3>() - h.p).norm(), 0.005);
  EXPECT_LT((h.est.accel_bias() - bias_before).norm(), 0.01);
}

// While the dead-reckoned position is still valid the gate stays in force: a rogue pose at
// the end of a 0.5 s gap is rejected, not taken as a reset.
TEST(Estimator, ARoguePoseAfterAShortGapIsStillGated) {
  Hover h;
  h.run(0, 2000);
  h.run(2000, 2500, 8, 1993, 100000);
  ASSERT_TRUE(h.est.estimate(2500 * kMs)->pose_valid);
  EXPECT_EQ(h.est.add_pose(pose_at(2496 * kMs, h.p + Vector3d(0.3, 0.0, 0.0))), InputResult::kGated);
  EXPECT_EQ(h.est.stats().pose_gated, 1u);
  EXPECT_EQ(h.est.stats().pose_lost_resets, 0u);
  EXPECT_LT((h.est.estimate(2500 * kMs)->x.q.head<3>() - h.p).norm(), 0.005);
  // Absurd is refused before any of this.
  EXPECT_EQ(h.est.add_pose(pose_at(2497 * kMs, Vector3d(1e6, 0.0, 1.0))), InputResult::kAbsurd);
}

TEST(Estimator, ImuSilenceInvalidatesAndALongGapReinitialises) {
  Hover h;
  h.run(0, 500);
  EXPECT_TRUE(h.est.estimate(500 * kMs)->valid);
  EXPECT_TRUE(h.est.estimate(598 * kMs)->pose_valid);   // 100 ms after the newest sample (498 ms)
  EXPECT_FALSE(h.est.estimate(600 * kMs)->pose_valid);  // 102 ms > imu_timeout_s 0.1
  EXPECT_FALSE(h.est.estimate(600 * kMs)->swing_valid);
  const std::uint64_t resets = h.est.stats().nav_resets;
  h.run(700, 800);  // IMU resumes after a 0.2 s gap > max_imu_gap_s
  EXPECT_EQ(h.est.stats().nav_resets, resets + 1);
  const auto e = h.est.estimate(800 * kMs);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->pose_valid);
}

// Issue 9: a loaded launched flight recorded the simulator (the IMU's source) stalled for 48 ms
// (IMU, pose and swing samples then delivered in one burst): the estimator, judging the IMU at
// its own clock with imu_timeout_s 0.05, published pose_valid = swing_valid = valid = false for
// a few ticks (57 ms without a sample), and the monitor's estimator rule fails safe at once.
TEST(Estimator, AStalledImuSourceStaysValidAndItsBunchedSamplesAreFused) {
  Hover h;
  h.run(0, 1000);
  ASSERT_TRUE(h.est.estimate(999 * kMs)->valid);
  // The source stalls 70 ms (newest IMU sample 998 ms): the estimator's ticks see nothing new.
  for (int t = 1000; t < 1070; t += 4) {
    const auto e = h.est.estimate(t * kMs);
    ASSERT_TRUE(e);
    EXPECT_TRUE(e->pose_valid) << "t = " << t << " ms";
    EXPECT_TRUE(e->swing_valid) << "t = " << t << " ms";
    EXPECT_TRUE(e->valid) << "t = " << t << " ms";
    EXPECT_EQ(e->t_ns, 998 * kMs);  // the state's age is in its time
  }
  // Then everything sampled in the stall arrives at once (IMU first, as the node takes it).
  const std::uint64_t resets = h.est.stats().nav_resets;
  for (int t = 1000; t < 1070; t += 2)
    h.est.add_imu(imu_at(t * kMs, h.gyro_bias, Vector3d(0.0, 0.0, math::kGravity) + h.accel_bias));
  for (int tp = 992; tp < 1062; tp += 8) h.est.add_pose(pose_at(tp * kMs, h.p));
  for (int t = 1000; t < 1070; t += 5) h.est.add_swing(SwingMeasurement{(t - 2) * kMs, h.alpha, std::nullopt});
  EXPECT_EQ(h.est.stats().nav_resets, resets);  // 70 ms < max_imu_gap_s: integrated through
  const auto e = h.est.estimate(1070 * kMs);
  ASSERT_TRUE(e);
  EXPECT_TRUE(e->valid);
  EXPECT_EQ(e->t_ns, 1068 * kMs);
  EXPECT_LT((e->x.q.head<3>() - h.p).norm(), 0.002);
  EXPECT_NEAR(e->x.q[6], h.alpha.x(), 2e-3);
  h.run(1070, 1500);
  EXPECT_TRUE(h.est.estimate(1500 * kMs)->valid);
  EXPECT_EQ(h.est.stats().rejected(), 0u);
}

// Issue 9, LaunchFlight.RestartEstimatorMidFlightReturnsTheGraphToNominal under load (recorded):
// the disarmed simulator's vehicle fell (no ground model) at ~10 m/s until SIM_RESET put it back on
// its stand. The re-initialisation after 10 gated poses kept the fall's velocity, so no later
// pose agreed with it (gated, then the position lost by its variance and reset, velocity kept
// again): pose_valid flickered (false ~8 ms of every ~40 ms) for as long as the test waited
// (15 s), and the monitor's estimator rule never held clear for its 0.5 s.
TEST(Estimator, AVelocityNoPoseAgreesWithIsReinitialisedAndTheStateTurnsValidForGood) {
  Estimator est;
  const Vector3d p0(0.0, 0.0, 1.0);
  auto fall = [&](double t) { return Vector3d(p0.x(), p0.y(), p0.z() - 0.5 * math::kGravity * t * t); };
  // 1.2 s of free fall (specific force 0), mocap every 8 ms, 8 ms late.
  for (int t = 0; t <= 1200; ++t) {
    if (t % 2 == 0) est.add_imu(imu_at(t * kMs, Vector3d::Zero(), Vector3d::Zero()));
    const int tp = t - 8;
    if (tp >= 0 && tp % 8 == 0) est.add_pose(pose_at(tp * kMs, fall(tp * 1e-3)));
  }
  const auto falling = est.estimate(1200 * kMs);
  ASSERT_TRUE(falling && falling->pose_valid);
  ASSERT_LT(falling->x.qd[2], -10.0);  // m/s
  // SIM_RESET: the vehicle is back at p0, at rest.
  int valid_since = -1;
  for (int t = 1201; t <= 3000; ++t) {
    if (t % 2 == 0) est.add_imu(imu_at(t * kMs));
    const int tp = t - 8;
    if (tp > 1200 && tp % 8 == 0) est.add_pose(pose_at(tp * kMs, p0));
    if (t % 4 == 0) {
      const bool v = est.estimate(t * kMs)->pose_valid;
      if (!v) valid_since = -1;
      if (v && valid_since < 0) valid_since = t;
    }
  }
  ASSERT_GE(valid_since, 0);
  EXPECT_LT(valid_since, 1700) << "pose_valid flickered until " << valid_since << " ms";
  const auto e = est.estimate(3000 * kMs);
  EXPECT_LT((e->x.q.head<3>() - p0).norm(), 0.005);
  EXPECT_LT(e->x.qd.head<3>().norm(), 0.05);
}

TEST(Estimator, MeasurementNewerThanTheImuWaitsForIt) {
  Estimator est;
  for (int t = 0; t <= 100; t += 2) est.add_imu(imu_at(t * kMs));
  ASSERT_EQ(est.add_pose(pose_at(100 * kMs)), InputResult::kAccepted);
  // A pose 5 ms ahead of the newest IMU sample: queued, fused when the IMU passes it.
  EXPECT_EQ(est.add_pose(pose_at(105 * kMs, Vector3d(0.0, 0.0, 1.002))), InputResult::kAccepted);
  EXPECT_EQ(est.stats().pose_accepted, 1u);
  for (int t = 102; t <= 110; t += 2) est.add_imu(imu_at(t * kMs));
  EXPECT_EQ(est.stats().pose_accepted, 2u);
  EXPECT_GT(est.estimate(110 * kMs)->x.q[idx::kZ], 1.0005);
}

TEST(Estimator, LateSwingIsFusedAtItsSampleTime) {
  // A swinging payload under a still vehicle: measurements 20 ms late still track it.
  EstimatorParams prm;
  Estimator est(prm);
  const double w = std::sqrt(math::kGravity / prm.cable_length), A = 0.2;
  double err2 = 0.0, rate_err2 = 0.0;
  int n = 0;
  for (int t = 0; t < 6000; ++t) {
    const std::int64_t tn = t * kMs;
    if (t % 2 == 0) est.add_imu(imu_at(tn));
    if (t >= 8 && (t - 8) % 8 == 0) est.add_pose(pose_at((t - 8) * kMs));
    const int ts = t - 20;
    if (ts >= 20 && ts % 5 == 0) {
      const double s = 1e-3 * ts;
      est.add_swing(SwingMeasurement{ts * kMs, Vector2d(A * std::cos(w * s), 0.5 * A * std::sin(w * s)), std::nullopt});
    }
    if (t > 3000 && t % 2 == 0) {
      const auto e = est.estimate(tn);
      ASSERT_TRUE(e);
      const double s = 1e-3 * static_cast<double>(e->t_ns) / 1e6;
      err2 += std::pow(e->x.q[idx::kAlphaX] - A * std::cos(w * s), 2);
      rate_err2 += std::pow(e->x.qd[idx::kAlphaX] + A * w * std::sin(w * s), 2);
      ++n;
    }
  }
  // Small-amplitude cos is only approximately the nonlinear pendulum: bounds with room.
  EXPECT_LT(std::sqrt(err2 / n), 0.01);       // rad, 0.6 deg at 20 ms latency
  EXPECT_LT(std::sqrt(rate_err2 / n), 0.06);  // rad/s
  EXPECT_EQ(est.stats().swing_gated, 0u);
}

}  // namespace
}  // namespace antiswing::estimator
