#include "antiswing/simulator/sensors.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "antiswing/math/rotation.hpp"

namespace antiswing::sim {
namespace {

constexpr double kDt = 1e-3;  // simulation step of these tests, s

SensorTruth hover_truth(double t) {
  SensorTruth s;
  s.t = t;
  s.state.q[2] = 1.0;
  return s;
}

struct Stats {
  double mean = 0.0, std = 0.0;
};
Stats stats(const std::vector<double>& x) {
  Stats s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  for (double v : x) s.std += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(s.std / static_cast<double>(x.size() - 1));
  return s;
}

TEST(MocapModel, RateLatencyDropoutsAndNoise) {
  MocapConfig c;
  c.dropout_probability = 0.1;
  c.latency = 0.0125;
  c.position_noise_std = 0.001;
  c.attitude_noise_std_deg = 0.5;
  MocapModel m(c, 99);
  std::vector<double> ex, ang;
  int delivered = 0, invalid = 0;
  std::uint64_t last_frame = 0;
  const int steps = 100000;  // 100 s
  for (int k = 1; k <= steps; ++k) {
    const auto s = m.update(hover_truth(k * kDt));
    if (!s) continue;
    if (delivered > 0) {
      EXPECT_EQ(s->frame, last_frame + 1);
    }
    last_frame = s->frame;
    ++delivered;
    const double lat = s->t_delivery - s->t_sample;
    ASSERT_GE(lat, c.latency - 1e-9);
    ASSERT_LT(lat, c.latency + kDt + 1e-9);
    if (!s->tracking_valid) {
      ++invalid;
      continue;
    }
    ex.push_back(s->p_WB.x());
    ang.push_back(2.0 * std::atan2(s->q_WB.vec().x(), s->q_WB.w()));
  }
  EXPECT_NEAR(delivered, 12000, 2);
  const double frac = static_cast<double>(invalid) / delivered;
  EXPECT_NEAR(frac, 0.1, 0.01);  // 3.6 sigma of a binomial with n = 12000
  EXPECT_EQ(m.dropouts(), static_cast<std::uint64_t>(invalid));
  EXPECT_NEAR(stats(ex).std, 0.001, 0.00005);
  EXPECT_NEAR(stats(ex).mean, 0.0, 0.00005);
  // The x-component of a random rotation with per-axis std sigma.
  EXPECT_NEAR(stats(ang).std, 0.5 * math::kDegToRad, 0.05 * 0.5 * math::kDegToRad);
}

TEST(ImuModel, RateNoiseAndSpecificForce) {
  ImuConfig c;
  c.gyro_bias_init_std = 0.0;
  c.gyro_bias_walk = 0.0;
  c.accel_bias_init_std = 0.0;
  c.accel_bias_walk = 0.0;
  c.gyro_noise_std = 0.01;
  c.accel_noise_std = 0.1;
  ImuModel m(c, 5);
  std::vector<double> gx, az;
  for (int k = 1; k <= 20000; ++k) {
    const auto s = m.update(hover_truth(k * kDt));
    if (!s) continue;
    EXPECT_NEAR(s->t_delivery - s->t_sample, c.latency, kDt + 1e-9);
    gx.push_back(s->gyro_B.x());
    az.push_back(s->accel_B.z());
  }
  EXPECT_EQ(gx.size(), 10000u);  // 500 Hz for 20 s
  EXPECT_NEAR(stats(gx).std, 0.01, 0.0005);
  EXPECT_NEAR(stats(gx).mean, 0.0, 0.0005);
  EXPECT_NEAR(stats(az).mean, math::kGravity, 0.005);  // hover: specific force +g along Z_B
  EXPECT_NEAR(stats(az).std, 0.1, 0.005);
}

TEST(ImuModel, SpecificForceInBodyFrameAndGyroFromEulerRates) {
  ImuConfig c;
  c.latency = 0.0;
  c.gyro_noise_std = c.gyro_bias_init_std = c.gyro_bias_walk = 0.0;
  c.accel_noise_std = c.accel_bias_init_std = c.accel_bias_walk = 0.0;
  ImuModel m(c, 1);
  SensorTruth t = hover_truth(0.0);
  t.state.q[idx::kPhi] = 0.3;
  t.state.qd[idx::kPsi] = 1.0;  // yaw rate while rolled
  t.qdd[0] = 2.0;               // accelerating along X_W
  const auto s = m.update(t);
  ASSERT_TRUE(s);
  const Matrix3d R = math::R_WB(0.3, 0.0, 0.0);
  EXPECT_LT((s->accel_B - R.transpose() * Vector3d(2.0, 0.0, math::kGravity)).norm(), 1e-12);
  EXPECT_LT((s->gyro_B - Vector3d(0.0, std::sin(0.3), std::cos(0.3))).norm(), 1e-12);
}

TEST(ImuModel, BiasRandomWalkGrowsWithSqrtTime) {
  ImuConfig c;
  c.gyro_bias_init_std = 0.0;
  c.gyro_bias_walk = 0.01;
  std::vector<double> finals;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    ImuModel m(c, seed);
    for (int k = 1; k <= 4000; ++k) m.update(hover_truth(k * kDt));
    finals.push_back(m.gyro_bias().x());
  }
  EXPECT_NEAR(stats(finals).std, 0.01 * std::sqrt(4.0), 0.2 * 0.02);
}

// The default pot reads every swing up to the safety monitor's swing limit (70 deg,
// config/safety_monitor.yaml) and the envelope's largest pushes (about 62 deg free) inside its
// travel: a pot that sat at its rail there (the earlier +-45 deg) reported 45 deg for a 60-80
// deg swing.
TEST(SwingSensorModel, TheDefaultPotReadsSwingsBeyondTheSafetyLimitInsideItsTravel) {
  SwingSensorConfig c;
  c.noise_std_deg = 0.0;
  SwingSensorModel m(c, 1);
  const int full = (1 << c.adc_bits) - 1;
  for (double deg : {-75.0, -70.0, 62.0, 70.0, 75.0}) {
    const int code = m.encode(deg * math::kDegToRad);
    EXPECT_GT(code, 0) << deg;
    EXPECT_LT(code, full) << deg;
    EXPECT_NEAR(m.decode(code), deg * math::kDegToRad, m.quantum()) << deg;
  }
}

TEST(SwingSensorModel, QuantisationStepAndCalibration) {
  SwingSensorConfig c;
  c.adc_bits = 10;
  c.span_deg = 45.0;
  SwingSensorModel m(c, 1);
  EXPECT_NEAR(m.quantum(), 2.0 * 45.0 * math::kDegToRad / 1023.0, 1e-15);
  EXPECT_EQ(m.encode(-45.0 * math::kDegToRad), 0);
  EXPECT_EQ(m.encode(45.0 * math::kDegToRad), 1023);
  EXPECT_EQ(m.encode(80.0 * math::kDegToRad), 1023);  // clamped
  for (double a = -0.7; a < 0.7; a += 0.0123) {
    EXPECT_LE(std::abs(m.decode(m.encode(a)) - a), 0.5 * m.quantum() + 1e-12);
  }
  EXPECT_EQ(m.encode(m.decode(500)), 500);
}

TEST(SwingSensorModel, NoiseRateAndBodyFrame) {
  SwingSensorConfig c;
  c.noise_std_deg = 1.0;  // >> quantum, so the measured std is the noise
  SwingSensorModel m(c, 8);
  SensorTruth t = hover_truth(0.0);
  t.state.q[idx::kAlphaX] = 10.0 * math::kDegToRad;
  std::vector<double> bx;
  for (int k = 1; k <= 50000; ++k) {
    t.t = k * kDt;
    const auto s = m.update(t);
    if (s) bx.push_back(s->angle_B.x());
  }
  EXPECT_EQ(bx.size(), 10000u);  // 200 Hz for 50 s
  EXPECT_NEAR(stats(bx).mean, 10.0 * math::kDegToRad, 0.03 * math::kDegToRad);
  const double expected_std =
      std::sqrt(1.0 + m.quantum() * m.quantum() / 12.0 * std::pow(math::kRadToDeg, 2)) * math::kDegToRad;
  EXPECT_NEAR(stats(bx).std, expected_std, 0.05 * expected_std);
  // Level vehicle: the pot reads alpha; pitched vehicle with a vertical cable: it reads theta.
  Vector8d q = Vector8d::Zero();
  q[idx::kAlphaX] = 0.2;
  q[idx::kAlphaY] = -0.1;
  EXPECT_LT((cable_angles_body(q) - Vector2d(0.2, -0.1)).norm(), 1e-12);
  q.setZero();
  q[idx::kTheta] = 0.15;
  EXPECT_LT((cable_angles_body(q) - Vector2d(0.15, 0.0)).norm(), 1e-12);
  q.setZero();
  q[idx::kPhi] = 0.15;
  EXPECT_LT((cable_angles_body(q) - Vector2d(0.0, -0.15)).norm(), 1e-12);
}

TEST(SwingSensorModel, QuantisedOutputWithoutNoiseIsStable) {
  SwingSensorConfig c;
  c.noise_std_deg = 0.0;
  SwingSensorModel m(c, 8);
  SensorTruth t = hover_truth(0.0);
  t.state.q[idx::kAlphaY] = 0.1;
  std::optional<int> first;
  for (int k = 1; k <= 1000; ++k) {
    t.t = k * kDt;
    if (const auto s = m.update(t)) {
      if (!first) first = s->counts[1];
      EXPECT_EQ(s->counts[1], *first);
      EXPECT_EQ(s->counts[0], m.encode(0.0));
    }
  }
  ASSERT_TRUE(first);
  EXPECT_EQ(*first, m.encode(0.1));
}

TEST(DeriveSeed, StreamsDiffer) {
  EXPECT_NE(derive_seed(1, 1), derive_seed(1, 2));
  EXPECT_NE(derive_seed(1, 1), derive_seed(2, 1));
  EXPECT_EQ(derive_seed(7, 3), derive_seed(7, 3));
}

TEST(MocapModel, DropoutBurstsLoseConsecutiveFrames) {
  MocapConfig c;
  c.latency = 0.0;
  c.dropout_probability = 0.0;
  c.burst_probability = 0.02;
  c.burst_frames = 30;
  MocapModel m(c, 7);
  int run = 0, longest = 0, lost = 0, frames = 0;
  for (int k = 0; k < 200000; ++k) {  // 200 s at 1 kHz, 24000 frames
    const auto f = m.update(hover_truth(k * kDt));
    if (!f) continue;
    ++frames;
    if (!f->tracking_valid) {
      ++lost;
      longest = std::max(longest, ++run);
    } else {
      run = 0;
    }
  }
  EXPECT_GT(longest, 10);  // bursts, not isolated frames
  EXPECT_LE(longest, 60);  // at most two bursts back to back
  // Expected fraction lost: p L / (1 + p L) with mean length L = 15.5: 0.237.
  EXPECT_NEAR(static_cast<double>(lost) / frames, 0.237, 0.04);
  // Bursts off: the same stream as before (the existing dropout model unchanged).
  MocapConfig off = c;
  off.burst_probability = 0.0;
  MocapModel a(off, 7);
  for (int k = 0; k < 2000; ++k) {
    const auto f = a.update(hover_truth(k * kDt));
    if (f) {
      EXPECT_TRUE(f->tracking_valid);
    }
  }
}

}  // namespace
}  // namespace antiswing::sim
