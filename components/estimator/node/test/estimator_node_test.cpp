// Functional tests of EstimatorNode on the FakeBus: sensor topics in, vehicle/state and
// component/status out (docs/estimator.md, "Node").
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "antiswing/bus/fake_bus.hpp"
#include "antiswing/estimator_node/estimator_node.hpp"
#include "antiswing/math/rotation.hpp"

namespace antiswing::estimator_node {
namespace {

namespace topics = bus::topics;
constexpr std::int64_t kMs = 1'000'000;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

msg::ImuSample imu(std::int64_t t, double gx = 0.0, bool valid = true) {
  msg::ImuSample m;
  m.timestamp_sample(static_cast<std::uint64_t>(t));
  m.timestamp(static_cast<std::uint64_t>(t));
  m.gyro_B({gx, 0.0, 0.0});
  m.accel_B({0.0, 0.0, math::kGravity});
  m.valid(valid);
  return m;
}
msg::MocapPose pose(std::int64_t t, double x = 0.2, bool tracked = true) {
  msg::MocapPose m;
  m.timestamp_sample(static_cast<std::uint64_t>(t));
  m.timestamp(static_cast<std::uint64_t>(t + 8 * kMs));
  m.p_WB({x, -0.1, 1.0});
  m.q_WB({1.0, 0.0, 0.0, 0.0});
  m.tracking_valid(tracked);
  return m;
}
msg::SwingState swing(std::int64_t t, double ax = 0.05) {
  msg::SwingState m;
  m.timestamp_sample(static_cast<std::uint64_t>(t));
  m.timestamp(static_cast<std::uint64_t>(t));
  m.alpha_x(ax);
  m.alpha_y(-0.03);
  m.alpha_x_rate(0.0);
  m.alpha_y_rate(0.0);
  m.valid(true);
  return m;
}

bool finite(const msg::VehicleState& s) {
  for (std::size_t i = 0; i < 8; ++i) {
    if (!std::isfinite(s.q()[i]) || !std::isfinite(s.qd()[i]) || !std::isfinite(s.q_std()[i]) ||
        !std::isfinite(s.qd_std()[i]))
      return false;
  }
  return true;
}

class EstimatorNodeTest : public ::testing::Test {
 protected:
  /// Runs the node at 250 Hz from t0 to t1 (ms), injecting a 500 Hz IMU (two samples per
  /// tick: the topic's depth keeps both), 120 Hz-ish mocap (every 8 ms, 8 ms late) and 200 Hz swing.
  void run(int t0, int t1, bool mocap = true) {
    for (int t = t0; t < t1; ++t) {
      if (t % 2 == 0) bus_.inject(topics::kImu, imu(t * kMs));
      if (mocap && t >= 8 && (t - 8) % 8 == 0) bus_.inject(topics::kMocapPose, pose((t - 8) * kMs));
      if (t >= 20 && t % 5 == 0) bus_.inject(topics::kSwing, swing((t - 2) * kMs));
      if (t % 4 == 3) node_.step(t * kMs);
    }
  }
  EstimatorNodeConfig cfg_;
  bus::FakeBus bus_;
  EstimatorNode node_{bus_, cfg_};
};

TEST_F(EstimatorNodeTest, PublishesTheFusedStateWithQualityAtTheControlRate) {
  run(0, 2000);
  const auto all = bus_.published(topics::kVehicleState);
  EXPECT_GE(all.size(), 495u);  // one per tick once initialised
  const auto s = *bus_.last_published(topics::kVehicleState);
  EXPECT_TRUE(s.valid());
  EXPECT_TRUE(s.pose_valid());
  EXPECT_TRUE(s.swing_valid());
  EXPECT_NEAR(s.q()[0], 0.2, 1e-3);
  EXPECT_NEAR(s.q()[1], -0.1, 1e-3);
  EXPECT_NEAR(s.q()[2], 1.0, 1e-3);
  EXPECT_NEAR(s.q()[6], 0.05, 2e-3);
  EXPECT_NEAR(s.q()[7], -0.03, 2e-3);
  EXPECT_EQ(s.timestamp_sample(), static_cast<std::uint64_t>(1998 * kMs));  // the newest IMU sample
  EXPECT_EQ(s.timestamp(), static_cast<std::uint64_t>(1999 * kMs));
  EXPECT_GT(s.q_std()[0], 0.0);
  EXPECT_LT(s.q_std()[0], 1e-3);
  EXPECT_GT(s.qd_std()[7], 0.0);
  EXPECT_EQ(node_.core().stats().imu_accepted, 1000u);  // every IMU sample reached the core
  EXPECT_EQ(node_.rejected_inputs(), 0u);
  EXPECT_EQ(node_.health(), runtime::Health::kOk);
  const auto hb = bus_.last_published(topics::kComponentStatus);
  ASSERT_TRUE(hb);
  EXPECT_EQ(hb->rejected_inputs(), 0u);
}

TEST_F(EstimatorNodeTest, NonFiniteAndFlaggedInputsAreCountedAndNeverPublished) {
  run(0, 500);
  bus_.inject(topics::kImu, imu(500 * kMs, kNan));
  bus_.inject(topics::kMocapPose, pose(497 * kMs, kNan));
  auto bad_swing = swing(499 * kMs, std::numeric_limits<double>::infinity());
  bus_.inject(topics::kSwing, bad_swing);
  node_.step(501 * kMs);
  bus_.inject(topics::kImu, imu(502 * kMs, 0.0, false));         // the sensor says bad
  bus_.inject(topics::kMocapPose, pose(505 * kMs, 0.2, false));  // mocap lost the body
  node_.step(503 * kMs);
  EXPECT_EQ(node_.core().stats().non_finite, 3u);
  EXPECT_EQ(node_.stats().sensor_invalid, 1u);
  EXPECT_EQ(node_.core().stats().pose_dropouts, 1u);
  EXPECT_EQ(node_.rejected_inputs(), 4u);
  EXPECT_EQ(node_.health(), runtime::Health::kDegraded);
  run(504, 1500);
  for (const auto& s : bus_.published(topics::kVehicleState)) ASSERT_TRUE(finite(s));
  EXPECT_TRUE(bus_.last_published(topics::kVehicleState)->valid());
  // The heartbeat carries the count.
  EXPECT_EQ(bus_.last_published(topics::kComponentStatus)->rejected_inputs(), 4u);
}

TEST_F(EstimatorNodeTest, WithoutMocapThePoseTurnsInvalidAfterTheTimeoutAndRecovers) {
  run(0, 1000);
  run(1000, 1500, false);
  EXPECT_TRUE(bus_.last_published(topics::kVehicleState)->pose_valid());  // 0.5 s: dead-reckoning
  EXPECT_EQ(node_.health(), runtime::Health::kOk);
  run(1500, 2100, false);
  const auto s = *bus_.last_published(topics::kVehicleState);
  EXPECT_FALSE(s.pose_valid());  // > pose_timeout_s 1.0 since the pose sampled at 992 ms
  EXPECT_FALSE(s.valid());
  EXPECT_TRUE(finite(s));
  EXPECT_EQ(node_.health(), runtime::Health::kDegraded);
  run(2100, 2200);
  EXPECT_TRUE(bus_.last_published(topics::kVehicleState)->valid());
}

// Issue 9 as recorded in a loaded launched flight: the simulator (the source of the IMU, mocap
// and swing samples) stalls for 60 ms, the node keeps ticking at 250 Hz, then the stalled
// samples arrive in one burst (sensors/imu keeps the newest 8 of the 30). vehicle/state stays
// valid throughout (the state's age is in timestamp_sample), and the burst is fused.
TEST_F(EstimatorNodeTest, AStalledSensorSourceKeepsTheStateValidAndTheBurstIsFused) {
  run(0, 1000);
  ASSERT_TRUE(bus_.last_published(topics::kVehicleState)->valid());
  const std::size_t before = bus_.published(topics::kVehicleState).size();
  for (int t = 1000; t < 1060; ++t) {
    if (t % 4 == 3) node_.step(t * kMs);  // nothing arrives
  }
  for (int t = 1000; t < 1060; ++t) {  // the burst: everything sampled in the stall
    if (t % 2 == 0) bus_.inject(topics::kImu, imu(t * kMs));
    if ((t - 8) % 8 == 0) bus_.inject(topics::kMocapPose, pose((t - 8) * kMs));
    if (t % 5 == 0) bus_.inject(topics::kSwing, swing((t - 2) * kMs));
  }
  run(1060, 1200);
  const auto all = bus_.published(topics::kVehicleState);
  ASSERT_GT(all.size(), before + 40);
  for (std::size_t i = before; i < all.size(); ++i) {
    EXPECT_TRUE(all[i].valid()) << "tick " << i - before << " after the stall began, timestamp " << all[i].timestamp();
  }
  EXPECT_EQ(all[before + 14].timestamp_sample(), static_cast<std::uint64_t>(998 * kMs));  // stalled: 57 ms old
  EXPECT_EQ(node_.core().stats().nav_resets, 0u);
  EXPECT_NEAR(all.back().q()[0], 0.2, 1e-3);
  EXPECT_NEAR(all.back().q()[6], 0.05, 2e-3);
}

TEST_F(EstimatorNodeTest, NothingIsPublishedBeforeThePoseAndImuExist) {
  for (int t = 0; t < 100; t += 4) node_.step(t * kMs);
  EXPECT_EQ(bus_.publish_count(topics::kVehicleState.info.name), 0u);
  EXPECT_EQ(node_.stats().not_published, 25u);
  bus_.inject(topics::kSwing, swing(100 * kMs));  // before any pose: not ready, not an error
  node_.step(101 * kMs);
  EXPECT_EQ(node_.rejected_inputs(), 0u);
}

TEST(EstimatorNodeConfigTest, BadFilterParametersThrowFromTheCore) {
  bus::FakeBus bus;
  EstimatorNodeConfig cfg;
  cfg.filter.mocap_position_std = -1.0;
  EXPECT_THROW(EstimatorNode(bus, cfg), std::invalid_argument);
}

}  // namespace
}  // namespace antiswing::estimator_node
