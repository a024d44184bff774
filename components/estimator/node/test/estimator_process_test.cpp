// Process-level tests of antiswing-estimator over Fast DDS on loopback: sensor topics in,
// vehicle/state out; NaN inputs counted on component/status and nothing non-finite
// published; bad configuration -> exit code 2 with one line; SIGTERM -> exit 0. Domains 140-149.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/bus/text.hpp"
#include "child_process.hpp"
#include "process_fixture.hpp"

namespace {
using antiswing::testing::ChildProcess;
using namespace std::chrono_literals;
namespace topics = antiswing::bus::topics;

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

antiswing::msg::ImuSample imu(std::uint64_t t, double gx) {
  antiswing::msg::ImuSample m;
  m.timestamp_sample(t);
  m.timestamp(t);
  m.gyro_B({gx, 0.0, 0.0});
  m.accel_B({0.0, 0.0, 9.80665});
  m.valid(true);
  return m;
}
antiswing::msg::MocapPose pose(std::uint64_t t, double x) {
  antiswing::msg::MocapPose m;
  m.timestamp_sample(t);
  m.timestamp(t);
  m.p_WB({x, 0.0, 1.0});
  m.q_WB({1.0, 0.0, 0.0, 0.0});
  m.tracking_valid(true);
  return m;
}
antiswing::msg::SwingState swing(std::uint64_t t) {
  antiswing::msg::SwingState m;
  m.timestamp_sample(t);
  m.timestamp(t);
  m.alpha_x(0.02);
  m.alpha_y(0.0);
  m.alpha_x_rate(0.0);
  m.alpha_y_rate(0.0);
  m.valid(true);
  return m;
}
bool finite(const antiswing::msg::VehicleState& s) {
  for (std::size_t i = 0; i < 8; ++i) {
    if (!std::isfinite(s.q()[i]) || !std::isfinite(s.qd()[i]) || !std::isfinite(s.q_std()[i]) ||
        !std::isfinite(s.qd_std()[i]))
      return false;
  }
  return true;
}

class EstimatorProcess : public antiswing::testing::ProcessFixture {
 protected:
  static void expect_bad_input(const std::vector<std::string>& args, const std::vector<std::string>& parts) {
    ProcessFixture::expect_bad_input(ESTIMATOR_BIN, args, parts);
  }
};

TEST_F(EstimatorProcess, OutOfRangeFilterKeyExitsWith2) {
  const std::string f = write_file("range.yaml", "filter:\n  pose_timeout_s: 99\n");
  expect_bad_input({"--config", f}, {f, "key 'filter.pose_timeout_s'", "value '99'", "expected a number in"});
}

TEST_F(EstimatorProcess, UnknownKeyExitsWith2) {
  const std::string f = write_file("unknown.yaml", "rate_hz: 250\nfilterr: {}\n");
  expect_bad_input({"--config", f}, {f, "filterr"});
}

TEST_F(EstimatorProcess, SensorsInStateOutNanCountedNothingNonFiniteAndSigtermStopsCleanly) {
  constexpr int kDomain = 141;
  antiswing::bus::FastDdsBus bus(kDomain, "estimator_process_test");
  auto imu_pub = bus.publisher(topics::kImu);
  auto pose_pub = bus.publisher(topics::kMocapPose);
  auto swing_pub = bus.publisher(topics::kSwing);
  auto state_sub = bus.subscriber(topics::kVehicleState);
  auto status_sub = bus.subscriber(topics::kComponentStatus);
  bool all_finite = true;
  std::uint32_t rejected = 0;
  state_sub.on_sample([&](const antiswing::msg::VehicleState& s) { all_finite = all_finite && finite(s); });
  status_sub.on_sample([&](const antiswing::msg::ComponentStatus& s) {
    if (antiswing::bus::get_text(s.name()) == "estimator") rejected = s.rejected_inputs();
  });
  const std::string f = write_file("ok.yaml", "rate_hz: 250\nstatus_period_s: 0.1\nlog_period_s: 0\n");
  ChildProcess node({ESTIMATOR_BIN, "--config", f, "--domain", std::to_string(kDomain), "--log-level", "warn"});
  ASSERT_TRUE(node.wait_for_stdout("ready", 20s)) << node.stderr_text();
  ASSERT_TRUE(imu_pub.wait_for_readers(1, 20s)) << node.stderr_text();
  ASSERT_TRUE(state_sub.wait_for_writers(1, 20s)) << node.stderr_text();

  // Sensors at about 500 / 125 / 250 Hz (paced by polling the state topic) until a valid state returns.
  bool valid = false;
  int k = 0;
  auto feed = [&](double gx, double x) {
    const std::uint64_t t = now_ns();
    imu_pub.publish(imu(t, gx));
    if (k % 4 == 0) pose_pub.publish(pose(t, x));
    if (k % 2 == 0) swing_pub.publish(swing(t));
    ++k;
    if (state_sub.wait_for_sample(2ms)) valid = valid || state_sub.latest().valid();
  };
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (!valid && std::chrono::steady_clock::now() < end) feed(0.0, 0.3);
  ASSERT_TRUE(valid) << node.stderr_text();
  EXPECT_NEAR(state_sub.latest().q()[0], 0.3, 0.01);

  // NaN in the IMU and in the pose: counted on component/status; no state carries a NaN.
  const auto end2 = std::chrono::steady_clock::now() + 20s;
  while (rejected == 0 && std::chrono::steady_clock::now() < end2) {
    feed(std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN());
    status_sub.poll();
  }
  EXPECT_GT(rejected, 0u) << node.stderr_text();
  for (int i = 0; i < 50; ++i) feed(0.0, 0.3);
  EXPECT_TRUE(all_finite);
  EXPECT_NE(node.stderr_text().find("non-finite"), std::string::npos) << node.stderr_text();

  node.terminate();
  EXPECT_EQ(node.wait_for_exit(10s), 0) << node.stderr_text();
}

}  // namespace
