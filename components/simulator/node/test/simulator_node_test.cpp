// Functional tests of the simulator node on the in-memory FakeBus (no DDS, no clock:
// the test passes the loop times).
#include "simulator_node.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "antiswing/bus/fake_bus.hpp"
#include "antiswing/bus/topics.hpp"
#include "antiswing/math/rotation.hpp"

namespace antiswing::sim {
namespace {

namespace topics = bus::topics;
constexpr std::int64_t kTick = 4'000'000;  // ns, 250 Hz
constexpr std::int64_t kT0 = 1'000'000'000;

class RecordingSink final : public NatNetSink {
 public:
  void send(std::span<const std::uint8_t> d) override { frames.emplace_back(d.begin(), d.end()); }
  std::vector<std::vector<std::uint8_t>> frames;
};

msg::MotorCommand motors(const Vector4d& w, bool armed = true) {
  msg::MotorCommand m;
  for (std::size_t i = 0; i < 4; ++i) m.omega()[i] = w[static_cast<int>(i)];
  m.armed(armed);
  return m;
}

class SimulatorNodeTest : public ::testing::Test {
 protected:
  SimulatorNodeTest() {
    scenario_.duration = 60.0;
    cfg_.status_period_s = 0.05;
    node_ = std::make_unique<SimulatorNode>(bus_, cfg_, params_, scenario_, &sink_);
  }
  /// Runs n ticks, optionally injecting the hover motor command before each.
  void run(int n, bool feed_motors = true) {
    for (int k = 0; k < n; ++k) {
      if (feed_motors)
        bus_.inject(topics::kMotors,
                    motors(hover_rotor_speeds(params_, node_->simulation().plant().payload_attached())));
      node_->step(t_);
      t_ += kTick;
    }
  }
  bus::FakeBus bus_;
  SimulatorConfig cfg_;
  VehicleParams params_;
  Scenario scenario_;
  RecordingSink sink_;
  std::unique_ptr<SimulatorNode> node_;
  std::int64_t t_ = kT0;
};

TEST_F(SimulatorNodeTest, HoldsThePlantUntilTheFirstArmedMotorCommandButSensorsRun) {
  run(250, false);  // 1 s without motor commands
  EXPECT_TRUE(node_->holding());
  EXPECT_EQ(node_->simulation().scenario_time(), 0.0);
  EXPECT_NEAR(node_->simulation().time(), 0.996, 1e-9);
  EXPECT_GT(bus_.publish_count(topics::kImu.info.name), 400u);
  EXPECT_EQ(bus_.publish_count(topics::kSimGroundTruth.info.name), 250u);
  const auto gt = bus_.last_published(topics::kSimGroundTruth);
  ASSERT_TRUE(gt);
  EXPECT_EQ(gt->q()[2], 1.0);
  run(1);  // armed hover command: released
  EXPECT_FALSE(node_->holding());
  EXPECT_GT(node_->simulation().scenario_time(), 0.0);
}

TEST_F(SimulatorNodeTest, PublishesSensorsAtTheirRatesWithStampsOnTheRuntimeTimeBase) {
  run(1250);  // 5 s
  const auto imu = bus_.published(topics::kImu);
  const auto swing = bus_.published(topics::kSwingRaw);
  EXPECT_NEAR(static_cast<double>(imu.size()), 500.0 * 5.0, 5.0);
  EXPECT_NEAR(static_cast<double>(swing.size()), 200.0 * 5.0, 3.0);
  EXPECT_EQ(bus_.publish_count(topics::kMocapPose.info.name), 0u);  // off by default
  for (const auto& s : imu) {
    ASSERT_GE(s.timestamp(), s.timestamp_sample());
    ASSERT_GE(s.timestamp_sample(), static_cast<std::uint64_t>(kT0));
    ASSERT_LE(s.timestamp() - s.timestamp_sample(), static_cast<std::uint64_t>(kTick + 2'000'000));
  }
  // Hover: the accelerometer reads about +g along Z_B.
  double az = 0.0;
  for (const auto& s : imu) az += s.accel_B()[2];
  EXPECT_NEAR(az / static_cast<double>(imu.size()), math::kGravity, 0.1);
  // Real-time pacing: simulated time follows the loop time.
  EXPECT_NEAR(node_->simulation().time(), static_cast<double>(t_ - kTick - kT0) * 1e-9, 1.5e-3);
}

TEST_F(SimulatorNodeTest, MocapGoesOutAsNatNetFramesInMotiveYUp) {
  run(500);  // 2 s
  const auto n = sink_.frames.size();
  EXPECT_NEAR(static_cast<double>(n), 240.0, 3.0);
  EXPECT_EQ(node_->counters().natnet_frames, n);
  int valid = 0;
  std::int32_t last_frame = -1;
  for (const auto& d : sink_.frames) {
    const auto r = natnet::decode_frame(d);
    ASSERT_TRUE(r.ok()) << r.error;
    ASSERT_EQ(r.frame->rigid_bodies.size(), 1u);
    EXPECT_EQ(r.frame->frame_number, last_frame + 1);
    last_frame = r.frame->frame_number;
    const auto& rb = r.frame->rigid_bodies[0];
    EXPECT_EQ(rb.id, 1);
    if (!rb.tracking_valid()) continue;
    ++valid;
    // Motive Y-up: the 1 m height is on the second axis; back in W it is z.
    EXPECT_NEAR(rb.position[1], 1.0, 0.01);
    const Eigen::Vector3d p_W = natnet::position_to_world(rb.position, natnet::UpAxis::kY);
    EXPECT_NEAR(p_W.z(), 1.0, 0.01);
    EXPECT_GE(r.frame->transmit_ticks, r.frame->camera_mid_exposure_ticks);
  }
  EXPECT_GT(valid, static_cast<int>(0.9 * static_cast<double>(n)));
}

TEST_F(SimulatorNodeTest, SimCommandsPushWindClaspUnclaspReset) {
  run(250);
  msg::SimCommand push;
  push.kind(msg::SIM_PUSH);
  push.force_W({1.5, 0.0, 0.0});
  push.duration_s(0.2);
  bus_.inject(topics::kSimCommand, push);
  double peak = 0.0;
  for (int k = 0; k < 150; ++k) {
    run(1);
    peak = std::max(peak, std::abs(node_->simulation().truth().q[idx::kAlphaX]));
  }
  EXPECT_GT(peak, 10.0 * math::kDegToRad);  // open-loop hover command: the push swings the payload

  msg::SimCommand unclasp;
  unclasp.kind(msg::SIM_UNCLASP);
  bus_.inject(topics::kSimCommand, unclasp);
  run(2);
  ASSERT_TRUE(bus_.last_published(topics::kSimGroundTruth));
  EXPECT_FALSE(bus_.last_published(topics::kSimGroundTruth)->payload_attached());
  msg::SimCommand clasp;
  clasp.kind(msg::SIM_CLASP);
  bus_.inject(topics::kSimCommand, clasp);
  run(2);
  EXPECT_TRUE(bus_.last_published(topics::kSimGroundTruth)->payload_attached());

  msg::SimCommand wind;
  wind.kind(msg::SIM_WIND);
  wind.wind_W({0.0, 4.0, 0.0});
  bus_.inject(topics::kSimCommand, wind);
  run(2);
  EXPECT_NEAR(node_->simulation().disturbance().wind_W.y(), 4.0, 1e-12);

  msg::SimCommand reset;
  reset.kind(msg::SIM_RESET);
  bus_.inject(topics::kSimCommand, reset);
  node_->step(t_);  // no motor command in this tick: held at the initial state
  t_ += kTick;
  EXPECT_TRUE(node_->holding());
  EXPECT_EQ(node_->simulation().truth().q, scenario_.initial_state().q);
  EXPECT_EQ(node_->simulation().scenario_time(), 0.0);
  EXPECT_EQ(node_->counters().sim_commands, 5u);
  EXPECT_EQ(node_->counters().sim_commands_rejected, 0u);
}

TEST_F(SimulatorNodeTest, RejectsNonFiniteMotorAndSimCommandsAndCountsThem) {
  run(10);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  bus_.inject(topics::kMotors, motors(Vector4d(nan, 500.0, 500.0, 500.0)));
  node_->step(t_);
  t_ += kTick;
  msg::SimCommand bad;
  bad.kind(msg::SIM_PUSH);
  bad.force_W({std::numeric_limits<double>::infinity(), 0.0, 0.0});
  bus_.inject(topics::kSimCommand, bad);
  msg::SimCommand unknown;
  unknown.kind(42);
  bus_.inject(topics::kSimCommand, unknown);
  run(300);
  EXPECT_EQ(node_->counters().motor_rejected, 1u);
  EXPECT_EQ(node_->counters().sim_commands_rejected, 2u);
  EXPECT_TRUE(node_->simulation().truth().q.allFinite());
  const auto status = bus_.last_published(topics::kComponentStatus);
  ASSERT_TRUE(status);
  EXPECT_EQ(bus::get_text(status->name()), "simulator");
  EXPECT_EQ(status->rejected_inputs(), 3u);
}

TEST_F(SimulatorNodeTest, StaleMotorCommandsAreCountedAndReportedDegraded) {
  run(10);
  run(100, false);  // 0.4 s without motor commands
  EXPECT_GT(node_->counters().stale_ticks, 60u);
  const auto status = bus_.last_published(topics::kComponentStatus);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->health(), msg::HEALTH_DEGRADED);
}

TEST(SimulatorConfigTest, OnlyLoopbackNatNetHostsAreAccepted) {
  SimulatorConfig c;
  EXPECT_NO_THROW(check_loopback(c, "x"));
  c.natnet.host = "127.0.0.2";
  EXPECT_NO_THROW(check_loopback(c, "x"));
  for (const char* h : {"192.168.1.5", "0.0.0.0", "239.255.42.99", "localhost", "127.0.0.1x", "127.0.0.256"}) {
    c.natnet.host = h;
    EXPECT_THROW(check_loopback(c, "x"), config::ConfigError) << h;
  }
}

}  // namespace
}  // namespace antiswing::sim
