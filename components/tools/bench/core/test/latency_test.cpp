// Unit tests of the bench's pure half: nearest-rank statistics, the chain matched on the
// carried timestamp_sample (first publication counts, missing links left out, a pose followed
// to the first state published after it) and the period statistics of a publisher.
#include <gtest/gtest.h>

#include "antiswing/bench/latency.hpp"

namespace antiswing::bench {
namespace {

constexpr std::uint64_t kUs = 1000;

TEST(LatencyStats, NearestRankOfOneToThousand) {
  std::vector<double> d;
  for (int k = 1000; k >= 1; --k) d.push_back(k * 1000.0);  // 1..1000 us, reversed
  const auto s = latency_stats(d);
  EXPECT_EQ(s.count, 1000u);
  EXPECT_DOUBLE_EQ(s.min_us, 1.0);
  EXPECT_DOUBLE_EQ(s.median_us, 500.0);
  EXPECT_DOUBLE_EQ(s.p99_us, 990.0);
  EXPECT_DOUBLE_EQ(s.p999_us, 999.0);
  EXPECT_DOUBLE_EQ(s.max_us, 1000.0);
  EXPECT_DOUBLE_EQ(s.mean_us, 500.5);
}

TEST(LatencyStats, EmptyAndSingle) {
  EXPECT_EQ(latency_stats({}).count, 0u);
  const auto s = latency_stats({2500.0});
  EXPECT_DOUBLE_EQ(s.median_us, 2.5);
  EXPECT_DOUBLE_EQ(s.p999_us, 2.5);
}

TEST(ChainLatency, HopsFromCarriedStamps) {
  ChainStamps c;
  // Two IMU samples at 1000 and 3000 us, each followed through; the controller republishes
  // the first state's stamp once more later (ignored: the first publication counts).
  c.imu = {{1000 * kUs, 1010 * kUs}, {3000 * kUs, 3020 * kUs}};
  c.state = {{1000 * kUs, 1110 * kUs}, {3000 * kUs, 3220 * kUs}};
  c.wrench = {{1000 * kUs, 1300 * kUs}, {1000 * kUs, 2300 * kUs}, {3000 * kUs, 3500 * kUs}};
  c.motors = {{1000 * kUs, 1400 * kUs}, {3000 * kUs, 3800 * kUs}};
  const auto r = chain_latency(c);
  EXPECT_EQ(r.imu_chains, 2u);
  EXPECT_DOUBLE_EQ(r.imu_publish.max_us, 20.0);
  EXPECT_DOUBLE_EQ(r.imu_to_state.min_us, 100.0);
  EXPECT_DOUBLE_EQ(r.imu_to_state.max_us, 200.0);
  EXPECT_DOUBLE_EQ(r.state_to_wrench.min_us, 190.0);
  EXPECT_DOUBLE_EQ(r.state_to_wrench.max_us, 280.0);
  EXPECT_DOUBLE_EQ(r.wrench_to_motors.max_us, 300.0);
  EXPECT_DOUBLE_EQ(r.imu_pub_to_motors.min_us, 390.0);
  EXPECT_DOUBLE_EQ(r.imu_to_motors.min_us, 400.0);
  EXPECT_DOUBLE_EQ(r.imu_to_motors.max_us, 800.0);
}

TEST(ChainLatency, MissingLinkIsLeftOut) {
  ChainStamps c;
  c.imu = {{1000 * kUs, 1010 * kUs}, {3000 * kUs, 3020 * kUs}};
  c.state = {{1000 * kUs, 1110 * kUs}, {3000 * kUs, 3220 * kUs}};
  c.wrench = {{3000 * kUs, 3500 * kUs}};  // the recorder missed the first wrench
  c.motors = {{1000 * kUs, 1400 * kUs}, {3000 * kUs, 3800 * kUs}};
  const auto r = chain_latency(c);
  EXPECT_EQ(r.imu_chains, 1u);
  EXPECT_DOUBLE_EQ(r.imu_to_motors.max_us, 800.0);
}

TEST(ChainLatency, PoseFollowedToTheFirstStateAfterIt) {
  ChainStamps c;
  c.state = {{1000 * kUs, 1110 * kUs}, {3000 * kUs, 3220 * kUs}};
  c.wrench = {{1000 * kUs, 1300 * kUs}, {3000 * kUs, 3500 * kUs}};
  c.motors = {{1000 * kUs, 1400 * kUs}, {3000 * kUs, 3800 * kUs}};
  // Exposed at 500 us, published at 1200 us: after the first state, so the second carries it.
  c.pose = {{500 * kUs, 1200 * kUs}};
  const auto r = chain_latency(c);
  EXPECT_EQ(r.pose_chains, 1u);
  EXPECT_DOUBLE_EQ(r.pose_publish.max_us, 700.0);
  EXPECT_DOUBLE_EQ(r.pose_to_state.max_us, 2020.0);
  EXPECT_DOUBLE_EQ(r.pose_to_motors.max_us, 3300.0);
}

TEST(PeriodStats, JitterAndLateTicks) {
  // 1 kHz with one tick 1 ms late (a 2 ms interval, then 0 ms... here a skipped tick).
  std::vector<std::uint64_t> t;
  for (std::uint64_t k = 0; k <= 100; ++k) {
    if (k == 50) continue;
    t.push_back(k * 1000 * kUs);
  }
  const auto p = period_stats(t, 1000.0);
  EXPECT_EQ(p.intervals, 99u);
  EXPECT_EQ(p.late, 1u);
  EXPECT_DOUBLE_EQ(p.max_s, 0.002);
  EXPECT_NEAR(p.mean_s, 0.1 / 99.0, 1e-12);
  EXPECT_GT(p.jitter_s, 0.0);
  const auto steady = period_stats({0, 1000 * kUs, 2000 * kUs, 3000 * kUs}, 1000.0);
  EXPECT_EQ(steady.late, 0u);
  EXPECT_NEAR(steady.jitter_s, 0.0, 1e-15);
}

}  // namespace
}  // namespace antiswing::bench
