// Process-level tests of antiswing-imu over Fast DDS on loopback, on a temporary sysfs tree:
// bad config -> exit 2 with one line; a missing device -> a clear line, counted, DEGRADED, no
// crash; a device that disappears and comes back, with garbage records. Domains 175-176.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>

#include "antiswing/bus/fastdds_bus.hpp"
#include "child_process.hpp"
#include "fake_iio_tree.hpp"
#include "process_fixture.hpp"

namespace {
using antiswing::imu_node::testing::FakeIioTree;
using antiswing::testing::ChildProcess;
using namespace std::chrono_literals;
namespace topics = antiswing::bus::topics;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

class ImuProcess : public antiswing::testing::ProcessFixture {};

TEST_F(ImuProcess, BadConfigExitsWith2AndOneLine) {
  const std::string f = write_file("hand.yaml", "body_z: \"-z\"\n");
  expect_bad_input(IMU_BIN, {"--config", f}, {f, "key 'body_z'", "value '-z'", "right-handed"});
  const std::string g = write_file("mode.yaml", "mode: spi\n");
  expect_bad_input(IMU_BIN, {"--config", g}, {g, "key 'mode'", "value 'spi'"});
}

TEST_F(ImuProcess, MissingDeviceIsReportedCountedAndDegraded) {
  constexpr int kDomain = 175;
  antiswing::bus::FastDdsBus bus(kDomain, "imu_process_test");
  auto status_sub = bus.subscriber(topics::kComponentStatus);
  const std::string f =
      write_file("missing.yaml", "sysfs_root: " + (dir_ / "nothing").string() +
                                     "\nstatus_period_s: 0.1\nreconnect_max_s: 0.2\nlog_period_s: 0\n");
  ChildProcess node({IMU_BIN, "--config", f, "--domain", std::to_string(kDomain)});
  ASSERT_TRUE(node.wait_for_stdout("ready", 20s)) << node.stderr_text();
  EXPECT_TRUE(node.wait_for_stderr("device missing", 10s)) << node.stderr_text();
  bool degraded = false;
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (!degraded && std::chrono::steady_clock::now() < end) {
    if (status_sub.wait_for_sample(100ms)) {
      const auto& s = status_sub.latest();
      degraded = antiswing::bus::get_text(s.name()) == "imu" && s.health() == antiswing::msg::HEALTH_DEGRADED &&
                 s.rejected_inputs() >= 2;
    }
  }
  EXPECT_TRUE(degraded) << node.stderr_text();
  EXPECT_TRUE(node.running());
  node.terminate();
  EXPECT_EQ(node.wait_for_exit(10s), 0) << node.stderr_text();
}

TEST_F(ImuProcess, DeviceDisappearsAndComesBackGarbageNeverNonFinite) {
  constexpr int kDomain = 176;
  antiswing::bus::FastDdsBus bus(kDomain, "imu_process_test");
  auto imu_sub = bus.subscriber(topics::kImu);
  const auto root = dir_ / "tree";
  auto tree = std::make_unique<FakeIioTree>(root);
  const std::string f =
      write_file("ok.yaml", "sysfs_root: " + tree->sysfs_root().string() + "\ndev_root: " + tree->dev_root().string() +
                                "\nreconnect_min_s: 0.02\nreconnect_max_s: 0.1\nlog_period_s: 0\n");
  ChildProcess node({IMU_BIN, "--config", f, "--domain", std::to_string(kDomain)});
  ASSERT_TRUE(node.wait_for_stdout("ready", 20s)) << node.stderr_text();
  ASSERT_TRUE(imu_sub.wait_for_writers(1, 20s));
  // Appends a record every 2 ms until one with its stamp comes back (best effort).
  auto stream_until_received = [&](FakeIioTree& t) {
    const auto end = std::chrono::steady_clock::now() + 15s;
    while (std::chrono::steady_clock::now() < end) {
      const std::int64_t ts = now_ns();
      t.append(FakeIioTree::record({0, 0, 939}, {0, 0, 1034}, ts));
      if (imu_sub.wait_for_sample(2ms) &&
          imu_sub.latest().timestamp_sample() >= static_cast<std::uint64_t>(ts) - 50'000'000u &&
          std::abs(imu_sub.latest().gyro_B()[2] - 1.0) < 1e-2)
        return true;
    }
    return false;
  };
  ASSERT_TRUE(stream_until_received(*tree)) << node.stderr_text();
  // Four records of garbage: counted when implausible, never non-finite.
  std::vector<std::uint8_t> junk(96);
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<std::uint8_t>((i * 131u + 7u) & 0xffu);
  tree->append(junk);
  // The device goes away ...
  tree.reset();
  std::filesystem::remove_all(root);
  EXPECT_TRUE(node.wait_for_stderr("disconnected", 10s)) << node.stderr_text();
  // ... and comes back.
  tree = std::make_unique<FakeIioTree>(root);
  EXPECT_TRUE(stream_until_received(*tree)) << node.stderr_text();
  while (imu_sub.poll() > 0) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_TRUE(std::isfinite(imu_sub.latest().gyro_B()[static_cast<std::size_t>(i)]));
      EXPECT_TRUE(std::isfinite(imu_sub.latest().accel_B()[static_cast<std::size_t>(i)]));
    }
  }
  EXPECT_TRUE(node.running());
  node.terminate();
  EXPECT_EQ(node.wait_for_exit(10s), 0) << node.stderr_text();
}

}  // namespace
