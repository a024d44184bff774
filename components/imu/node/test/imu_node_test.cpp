// Functional tests of ImuNode on the FakeBus: conversion and axis map end to end, sample
// stamps, rejected values, stale, missing device with backoff, disconnect and reconnect,
// the node on a temporary sysfs tree.
#include "antiswing/imu_node/imu_node.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "antiswing/bus/fake_bus.hpp"
#include "antiswing/config/yaml_loader.hpp"
#include "fake_iio_tree.hpp"

namespace antiswing::imu_node {
namespace {

namespace topics = bus::topics;
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kT0 = 20'000 * kMs;

IioDeviceInfo unit_info() {
  IioDeviceInfo i;
  for (auto& c : i.scales.anglvel) c = {0.001, 0.0};
  for (auto& c : i.scales.accel) c = {0.01, 0.0};
  return i;
}

IioRawSample raw(std::array<std::int64_t, 3> g, std::array<std::int64_t, 3> a, std::optional<std::int64_t> t = {}) {
  IioRawSample s;
  s.anglvel = g;
  s.accel = a;
  s.timestamp_ns = t;
  return s;
}

ImuNodeConfig quiet_cfg() {
  ImuNodeConfig c;
  c.log_period_s = 0.0;
  return c;
}

TEST(ImuNode, ConvertsMapsAxesAndStampsWithTheSampleTime) {
  bus::FakeBus bus;
  MemoryIioSource src(unit_info());
  auto cfg = quiet_cfg();
  cfg.body_x = "+y";  // sensor mounted rotated by -90 deg about Z: X_B = +Y_S, Y_B = -X_S
  cfg.body_y = "-x";
  cfg.body_z = "+z";
  ImuNode node(bus, cfg, &src);
  src.push(raw({100, 200, 300}, {0, 0, 981}, kT0 - 2 * kMs));
  src.push(raw({100, 200, 300}, {0, 0, 981}, kT0 - 1 * kMs));
  node.step(kT0);
  const auto pub = bus.published(topics::kImu);
  ASSERT_EQ(pub.size(), 2u);
  EXPECT_EQ(pub[0].timestamp_sample(), static_cast<std::uint64_t>(kT0 - 2 * kMs));
  EXPECT_EQ(pub[1].timestamp(), static_cast<std::uint64_t>(kT0));
  EXPECT_NEAR(pub[1].gyro_B()[0], 0.2, 1e-12);
  EXPECT_NEAR(pub[1].gyro_B()[1], -0.1, 1e-12);
  EXPECT_NEAR(pub[1].gyro_B()[2], 0.3, 1e-12);
  EXPECT_NEAR(pub[1].accel_B()[2], 9.81, 1e-12);
  EXPECT_TRUE(pub[1].valid());
  // An implausible stamp (an hour old): the receive time instead, counted.
  src.push(raw({0, 0, 0}, {0, 0, 981}, kT0 - 3'600'000 * kMs));
  node.step(kT0 + 2 * kMs);
  EXPECT_EQ(bus.last_published(topics::kImu)->timestamp_sample(), static_cast<std::uint64_t>(kT0 + 2 * kMs));
  EXPECT_EQ(node.stats().clock_mismatch, 1u);
  EXPECT_EQ(node.health(), runtime::Health::kOk);
}

TEST(ImuNode, OutOfRangeAndOutOfOrderSamplesAreRejected) {
  bus::FakeBus bus;
  MemoryIioSource src(unit_info());
  ImuNode node(bus, quiet_cfg(), &src);
  src.push(raw({40'000, 0, 0}, {0, 0, 981}, kT0 - kMs));  // 40 rad/s > max_gyro
  src.push(raw({0, 0, 0}, {0, 0, 17'000}, kT0 - kMs));    // 170 m/s^2 > max_accel
  src.push(raw({0, 0, 0}, {0, 0, 981}, kT0 - kMs));
  src.push(raw({0, 0, 0}, {0, 0, 981}, kT0 - 2 * kMs));  // older than the previous one
  node.step(kT0);
  EXPECT_EQ(node.stats().rejected_values, 2u);
  EXPECT_EQ(node.stats().out_of_order, 1u);
  EXPECT_EQ(node.stats().published, 1u);
  EXPECT_EQ(node.health(), runtime::Health::kDegraded);
  for (const auto& s : bus.published(topics::kImu)) {
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(s.gyro_B()[i]) && std::isfinite(s.accel_B()[i]));
  }
}

TEST(ImuNode, MissingDeviceBackoffThenDisconnectAndReconnect) {
  bus::FakeBus bus;
  MemoryIioSource src(unit_info());
  src.set_present(false);
  auto cfg = quiet_cfg();
  cfg.reconnect_max_s = 0.4;
  ImuNode node(bus, cfg, &src);
  std::int64_t t = kT0;
  for (int k = 0; k < 500; ++k) node.step(t += 2 * kMs);  // 1 s: attempts at 0, 0.1, 0.3, 0.7
  EXPECT_EQ(node.stats().open_failures, 4u);
  EXPECT_TRUE(node.stale());
  EXPECT_EQ(node.health(), runtime::Health::kDegraded);
  EXPECT_EQ(bus.publish_count(topics::kImu.info.name), 0u) << "nothing published without a device";
  src.set_present(true);
  for (int k = 0; k < 300; ++k) {
    if (src.is_open()) src.push(raw({0, 0, 0}, {0, 0, 981}, t - kMs));
    node.step(t += 2 * kMs);
  }
  EXPECT_TRUE(node.connected());
  EXPECT_FALSE(node.stale());
  src.set_present(false);
  node.step(t += 2 * kMs);
  EXPECT_EQ(node.stats().disconnects, 1u);
  src.set_present(true);
  for (int k = 0; k < 600; ++k) {  // 1.2 s: DEGRADED for 1 s after the disconnect, then OK
    if (src.is_open()) src.push(raw({0, 0, 0}, {0, 0, 981}, t - kMs));
    node.step(t += 2 * kMs);
  }
  EXPECT_EQ(src.opens(), 2u);
  EXPECT_EQ(node.health(), runtime::Health::kOk);
  EXPECT_GE(bus.last_published(topics::kComponentStatus)->rejected_inputs(), 5u);
}

TEST(ImuNode, OnATemporarySysfsTreeWithTheBufferedDevice) {
  const auto root = std::filesystem::path(::testing::TempDir()) / ("antiswing_imu_node_" + std::to_string(::getpid()));
  std::filesystem::remove_all(root);
  testing::FakeIioTree tree(root);
  auto cfg = quiet_cfg();
  cfg.sysfs_root = tree.sysfs_root().string();
  cfg.dev_root = tree.dev_root().string();
  SysfsIioSource src(sysfs_config(cfg));
  bus::FakeBus bus;
  ImuNode node(bus, cfg, &src);
  node.step(kT0);
  ASSERT_TRUE(node.connected());
  // 1 rad/s about Z_S = 938.7 counts; 1 g on Z_S with the -10 offset: 9.80665 / 0.009576807 + 10.
  tree.append(testing::FakeIioTree::record({0, 0, 939}, {0, 0, 1034}, kT0 + kMs));
  node.step(kT0 + 2 * kMs);
  const auto s = bus.last_published(topics::kImu);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->gyro_B()[2], 1.0, 1e-3);
  EXPECT_NEAR(s->accel_B()[2], 9.80665, 5e-3);
  EXPECT_EQ(s->timestamp_sample(), static_cast<std::uint64_t>(kT0 + kMs));
  std::filesystem::remove_all(root);
}

TEST(ImuNodeConfig, ChecksAndShippedFile) {
  ImuNodeConfig c;
  c.body_z = "-z";
  EXPECT_THROW(check_config(c, "f.yaml"), config::ConfigError) << "left-handed";
  c = ImuNodeConfig{};
  c.device = "";
  EXPECT_THROW(check_config(c, "f.yaml"), config::ConfigError);
  const auto path = std::filesystem::path(ANTISWING_SOURCE_DIR) / "config/imu.yaml";
  EXPECT_NO_THROW(check_config(config::load_file<ImuNodeConfig>(path), path.string()));
}

}  // namespace
}  // namespace antiswing::imu_node
