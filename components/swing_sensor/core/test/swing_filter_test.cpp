// Unit tests of the swing Kalman filter: accuracy against the truth of a synthetic swing
// with the pot's noise and ADC quantisation (the simulator's own pot model), compared with
// finite differences and the raw angle; time handling (gaps, out of order, NaN).
#include "antiswing/swing/swing_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "antiswing/simulator/sensors.hpp"

namespace antiswing::swing {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct Rms {
  double filt_angle = 0.0, raw_angle = 0.0, filt_rate = 0.0, fd_rate = 0.0;
};

/// A damped two-axis swing (27 deg, the thesis-sized push, 4.3 rad/s: the model's pendulum)
/// read by the 200 Hz, 10-bit, 0.1 deg-noise pot; RMS errors after the first 0.5 s.
Rms run_swing(const SwingFilterConfig& fc, std::uint64_t seed) {
  sim::SwingSensorConfig sc;
  sim::SwingSensorModel pot(sc, seed);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, sc.noise_std_deg * kDeg);
  SwingFilter f(fc);
  const double w = 4.3, zeta = 0.05;
  const double ax0 = 20.7 * kDeg, ay0 = 17.8 * kDeg;
  Rms e;
  int count = 0;
  Vector2d prev_raw = Vector2d::Zero();
  const std::int64_t dt_ns = 5'000'000;  // 200 Hz
  for (int k = 0; k < 2000; ++k) {
    const double t = static_cast<double>(k) * 5e-3;
    const double env = std::exp(-zeta * w * t);
    const Vector2d a(ax0 * env * std::sin(w * t), ay0 * env * std::cos(w * t + 0.3));
    const Vector2d ad(ax0 * env * (w * std::cos(w * t) - zeta * w * std::sin(w * t)),
                      ay0 * env * (-w * std::sin(w * t + 0.3) - zeta * w * std::cos(w * t + 0.3)));
    Vector2d raw;
    for (int i = 0; i < 2; ++i) raw[i] = pot.decode(pot.encode(a[i] + n(rng)));
    EXPECT_TRUE(f.update(k * dt_ns, raw));
    if (t > 0.5) {
      const auto est = f.estimate();
      e.filt_angle += (est.alpha - a).squaredNorm();
      e.raw_angle += (raw - a).squaredNorm();
      e.filt_rate += (est.rate - ad).squaredNorm();
      e.fd_rate += ((raw - prev_raw) / 5e-3 - ad).squaredNorm();
      ++count;
    }
    prev_raw = raw;
  }
  const double c = 2.0 * count;  // per axis
  e.filt_angle = std::sqrt(e.filt_angle / c);
  e.raw_angle = std::sqrt(e.raw_angle / c);
  e.filt_rate = std::sqrt(e.filt_rate / c);
  e.fd_rate = std::sqrt(e.fd_rate / c);
  return e;
}

TEST(SwingFilter, RateBeatsFiniteDifferencesAndAngleBeatsTheRawReading) {
  const SwingFilterConfig fc;  // the defaults shipped in config/swing_sensor.yaml
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Rms e = run_swing(fc, seed);
    RecordProperty("rate_rms_filter_deg_s_seed" + std::to_string(seed), std::to_string(e.filt_rate / kDeg));
    std::printf(
        "seed %lu: angle RMS filter %.4f deg, raw %.4f deg; rate RMS filter %.3f deg/s, finite "
        "difference %.3f deg/s\n",
        static_cast<unsigned long>(seed), e.filt_angle / kDeg, e.raw_angle / kDeg, e.filt_rate / kDeg,
        e.fd_rate / kDeg);
    EXPECT_LT(e.filt_rate, 0.15 * e.fd_rate) << "seed " << seed;
    EXPECT_LT(e.filt_rate, 4.0 * kDeg) << "seed " << seed;
    EXPECT_LT(e.filt_angle, e.raw_angle) << "seed " << seed;
    EXPECT_LT(e.filt_angle, 0.08 * kDeg) << "seed " << seed;
  }
}

TEST(SwingFilter, FirstReadingInitialisesAndAGapReinitialises) {
  SwingFilter f(SwingFilterConfig{});
  EXPECT_FALSE(f.initialised());
  ASSERT_TRUE(f.update(1'000'000, Vector2d(0.1, -0.1)));
  EXPECT_TRUE(f.initialised());
  EXPECT_EQ(f.estimate().alpha, Vector2d(0.1, -0.1));
  EXPECT_EQ(f.estimate().rate, Vector2d::Zero());
  // A steady ramp: the rate converges to its slope.
  for (int k = 1; k <= 400; ++k) f.update(1'000'000 + k * 5'000'000LL, Vector2d(0.1 + 0.5 * k * 5e-3, -0.1));
  EXPECT_NEAR(f.estimate().rate.x(), 0.5, 1e-3);
  EXPECT_NEAR(f.estimate().rate.y(), 0.0, 1e-3);
  // 0.5 s without readings (> max_gap_s): the next one starts afresh.
  const std::int64_t t = f.estimate().t_ns + 500'000'000LL;
  ASSERT_TRUE(f.update(t, Vector2d(0.3, 0.2)));
  EXPECT_EQ(f.gap_resets(), 1u);
  EXPECT_EQ(f.estimate().alpha, Vector2d(0.3, 0.2));
  EXPECT_EQ(f.estimate().rate, Vector2d::Zero());
}

TEST(SwingFilter, RejectsNonFiniteAndOutOfOrderReadings) {
  SwingFilter f(SwingFilterConfig{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(f.update(0, Vector2d(nan, 0.0)));
  EXPECT_FALSE(f.initialised());
  ASSERT_TRUE(f.update(10'000'000, Vector2d(0.1, 0.1)));
  EXPECT_FALSE(f.update(10'000'000, Vector2d(0.2, 0.2))) << "same time";
  EXPECT_FALSE(f.update(5'000'000, Vector2d(0.2, 0.2))) << "older";
  EXPECT_FALSE(f.update(15'000'000, Vector2d(0.2, std::numeric_limits<double>::infinity())));
  EXPECT_EQ(f.estimate().alpha, Vector2d(0.1, 0.1));
  EXPECT_TRUE(f.estimate().alpha.allFinite());
}

TEST(SwingFilter, InvalidSettingsThrow) {
  SwingFilterConfig c;
  c.measurement_std = 0.0;
  EXPECT_THROW(SwingFilter{c}, std::invalid_argument);
  c = SwingFilterConfig{};
  c.accel_psd = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(SwingFilter{c}, std::invalid_argument);
}

}  // namespace
}  // namespace antiswing::swing
