// Functional tests of SwingSensorNode on the FakeBus, with the in-memory input-event port
// and with a FIFO as the device: calibration and signs end to end, EV_SYN framing, partial
// reads, SYN_DROPPED, device ranges, stale, missing device with backoff, disconnect and
// reconnect, garbage bytes, attitude handling, and the swing_raw source.
#include "antiswing/swing_node/swing_sensor_node.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include "antiswing/bus/fake_bus.hpp"
#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/math/rotation.hpp"
#include "antiswing/simulator/sensors.hpp"

namespace antiswing::swing_node {
namespace {

namespace topics = bus::topics;
using evdev::InputEvent;
using evdev::kAbsX;
using evdev::kAbsY;
using evdev::kEvAbs;
using evdev::kEvSyn;
using evdev::kSynDropped;
using evdev::kSynReport;
constexpr std::int64_t kMs = 1'000'000;
constexpr double kDeg = M_PI / 180.0;
constexpr std::int64_t kT0 = 10'000 * kMs;  // a start time far from 0 (event stamps are plausible)

std::vector<InputEvent> frame(std::int64_t t_ns, std::int32_t x, std::int32_t y) {
  return {{t_ns, kEvAbs, kAbsX, x}, {t_ns, kEvAbs, kAbsY, y}, {t_ns, kEvSyn, kSynReport, 0}};
}

SwingSensorNodeConfig level_cfg() {
  SwingSensorNodeConfig c;
  c.attitude_source = "level";
  c.log_period_s = 0.0;
  return c;
}

/// Counts of a body angle with the default calibration (10 bit over +-80 deg).
std::int32_t counts_of(double beta) {
  const swing::AxisCalibration a;
  return static_cast<std::int32_t>(std::lround(a.centre_counts + beta * a.counts_per_rad));
}

class SwingNodeTest : public ::testing::Test {
 protected:
  bus::FakeBus bus;
  evdev::MemoryEventStream dev{"memory-pot"};

  /// Runs the node from t0 for `n` steps of 5 ms, one frame per step of (x, y) counts.
  void run_frames(SwingSensorNode& node, std::int64_t& t, int n, std::int32_t x, std::int32_t y) {
    for (int k = 0; k < n; ++k) {
      dev.push(frame(t - 1 * kMs, x, y));
      node.step(t);
      t += 5 * kMs;
    }
  }
  static void expect_all_finite(const std::vector<msg::SwingState>& v) {
    for (const auto& s : v) {
      EXPECT_TRUE(std::isfinite(s.alpha_x()) && std::isfinite(s.alpha_y()) && std::isfinite(s.alpha_x_rate()) &&
                  std::isfinite(s.alpha_y_rate()));
    }
  }
};

TEST_F(SwingNodeTest, CalibratedSignsAndAxisMappingEndToEnd) {
  auto cfg = level_cfg();
  cfg.calibration.beta_y.inverted = true;
  SwingSensorNode node(bus, cfg, &dev);
  std::int64_t t = kT0;
  run_frames(node, t, 100, counts_of(0.2), counts_of(-0.1));
  const auto s = bus.last_published(topics::kSwing);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->valid());
  EXPECT_NEAR(s->alpha_x(), 0.2, 1e-3);
  EXPECT_NEAR(s->alpha_y(), 0.1, 1e-3) << "beta_y inverted";
  EXPECT_NEAR(s->alpha_x_rate(), 0.0, 1e-2);
  EXPECT_EQ(s->timestamp_sample(), static_cast<std::uint64_t>(t - 5 * kMs - 1 * kMs)) << "the event's stamp";
  EXPECT_EQ(node.stats().accepted, 100u);
  EXPECT_EQ(node.health(), runtime::Health::kOk);
}

TEST_F(SwingNodeTest, AttitudeFromMocapTurnsBodyAnglesIntoWorldAngles) {
  auto cfg = level_cfg();
  cfg.attitude_source = "mocap_pose";
  SwingSensorNode node(bus, cfg, &dev);
  std::int64_t t = kT0;
  // Yawed by +90 deg: a swing toward +X_B is a swing toward +Y_W.
  msg::MocapPose m;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()));
  m.q_WB({q.w(), q.x(), q.y(), q.z()});
  m.tracking_valid(true);
  for (int k = 0; k < 60; ++k) {
    bus.inject(topics::kMocapPose, m);
    dev.push(frame(t - kMs, counts_of(0.2), counts_of(0.0)));
    node.step(t);
    t += 5 * kMs;
  }
  auto s = bus.last_published(topics::kSwing);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->valid());
  EXPECT_NEAR(s->alpha_x(), 0.0, 2e-3);
  EXPECT_NEAR(s->alpha_y(), 0.2, 2e-3);
  // The attitude stops (mocap gone): readings go on, but valid = false after attitude_timeout_s
  // (0.3 s by default): 0.4 s of readings.
  for (int k = 0; k < 80; ++k) {
    dev.push(frame(t - kMs, counts_of(0.2), counts_of(0.0)));
    node.step(t);
    t += 5 * kMs;
  }
  s = bus.last_published(topics::kSwing);
  EXPECT_FALSE(s->valid());
  EXPECT_GT(node.stats().no_attitude, 0u);
  EXPECT_EQ(node.health(), runtime::Health::kDegraded);
  // A non-unit quaternion is rejected and counted.
  m.q_WB({2.0, 0.0, 0.0, 0.0});
  bus.inject(topics::kMocapPose, m);
  node.step(t);
  EXPECT_EQ(node.stats().attitude_rejected, 1u);
}

TEST_F(SwingNodeTest, NothingWithoutSynReportAndPartialReadsGiveTheSameFrames) {
  auto cfg = level_cfg();
  SwingSensorNode node(bus, cfg, &dev);
  dev.push(
      std::vector<InputEvent>{{kT0 - kMs, kEvAbs, kAbsX, counts_of(0.1)}, {kT0 - kMs, kEvAbs, kAbsY, counts_of(0.1)}});
  node.step(kT0);
  EXPECT_EQ(node.stats().readings, 0u) << "no SYN_REPORT, no frame";
  EXPECT_EQ(bus.publish_count(topics::kSwing.info.name), 0u);
  dev.push(InputEvent{kT0, kEvSyn, kSynReport, 0});
  node.step(kT0 + 5 * kMs);
  EXPECT_EQ(node.stats().readings, 1u);

  // Same stream delivered 5 bytes per read: same estimates.
  bus::FakeBus bus2;
  evdev::MemoryEventStream dev2;
  dev2.set_read_chunk(5);
  SwingSensorNode a(bus, cfg, &dev);
  SwingSensorNode b(bus2, cfg, &dev2);
  std::int64_t t = kT0 + 10 * kMs;
  for (int k = 0; k < 50; ++k) {
    const auto f = frame(t - kMs, counts_of(0.3 * std::sin(0.1 * k)), counts_of(0.1));
    dev.push(f);
    dev2.push(f);
    a.step(t);
    b.step(t);
    t += 5 * kMs;
  }
  ASSERT_GT(a.stats().accepted, 40u);
  EXPECT_EQ(a.stats().accepted, b.stats().accepted);
  EXPECT_DOUBLE_EQ(bus.last_published(topics::kSwing)->alpha_x(), bus2.last_published(topics::kSwing)->alpha_x());
}

TEST_F(SwingNodeTest, SynDroppedDiscardsTheFrameAndRereadsTheDevice) {
  auto cfg = level_cfg();
  evdev::AbsInfo ax{.value = counts_of(0.05), .minimum = 0, .maximum = 1023};
  evdev::AbsInfo ay{.value = counts_of(0.0), .minimum = 0, .maximum = 1023};
  dev.set_abs_info(kAbsX, ax);
  dev.set_abs_info(kAbsY, ay);
  SwingSensorNode node(bus, cfg, &dev);
  std::int64_t t = kT0;
  run_frames(node, t, 10, counts_of(0.1), counts_of(0.0));
  const auto before = node.stats().accepted;
  // Overrun: a lost frame; the device now reports x = 0.25 (re-read by EVIOCGABS).
  dev.set_abs_info(kAbsX, {.value = counts_of(0.25), .minimum = 0, .maximum = 1023});
  dev.push(std::vector<InputEvent>{{t - kMs, kEvAbs, kAbsX, counts_of(0.9)},
                                   {t - kMs, kEvSyn, kSynDropped, 0},
                                   {t - kMs, kEvAbs, kAbsX, counts_of(0.8)},
                                   {t - kMs, kEvSyn, kSynReport, 0}});
  node.step(t);
  EXPECT_EQ(node.stats().syn_dropped, 1u);
  EXPECT_GE(node.stats().rejected_inputs(), 1u);
  EXPECT_EQ(node.stats().out_of_range + node.stats().too_large, 0u) << "0.9/0.8 rad never reached the filter";
  // A quiet real device holds the re-read value: the filter converges to 0.25.
  for (int k = 0; k < 100; ++k) node.step(t += 5 * kMs);
  EXPECT_GT(node.stats().accepted, before);
  EXPECT_FALSE(node.stale()) << "a still pot on an evdev device is not stale";
  EXPECT_NEAR(bus.last_published(topics::kSwing)->alpha_x(), 0.25, 2e-3);
}

TEST_F(SwingNodeTest, DeviceRangeFromEviocgabsElseConfigAndOutOfRangeRejected) {
  auto cfg = level_cfg();
  cfg.range_x_min = 100;
  cfg.range_x_max = 900;
  {
    SwingSensorNode node(bus, cfg, &dev);  // no abs info: a FIFO-like stream
    node.step(kT0);
    EXPECT_EQ(node.range().min[0], 100);
    EXPECT_EQ(node.range().max[0], 900);
    dev.push(frame(kT0, 950, 500));
    node.step(kT0 + 5 * kMs);
    EXPECT_EQ(node.stats().out_of_range, 1u);
    EXPECT_EQ(node.stats().accepted, 0u);
    EXPECT_EQ(node.health(), runtime::Health::kDegraded);
  }
  dev.set_abs_info(kAbsX, {.value = 2048, .minimum = 0, .maximum = 4095});
  dev.set_abs_info(kAbsY, {.value = 2048, .minimum = 0, .maximum = 4095});
  SwingSensorNode node(bus, cfg, &dev);
  node.step(kT0);
  EXPECT_EQ(node.range().max[0], 4095) << "EVIOCGABS wins when use_device_range";
}

// A pot at the end of its travel reads its rail, however far out the cable is: that count is
// a bound, not the angle, and must not reach the filter as one (a 60 deg swing on a 45 deg pot
// read as 45 deg hid it from the controller and the safety monitor's swing limit). Rejected,
// counted, and the stream turns invalid once it is stale; a reading inside the travel is
// accepted again.
TEST_F(SwingNodeTest, APotAtTheEndOfItsTravelIsRejectedNotReportedAsTheRailsAngle) {
  auto cfg = level_cfg();
  SwingSensorNode node(bus, cfg, &dev);  // no abs info: the range is range_* (0..1023)
  std::int64_t t = kT0;
  run_frames(node, t, 40, counts_of(0.5), counts_of(0.0));
  ASSERT_TRUE(bus.last_published(topics::kSwing)->valid());
  const auto accepted = node.stats().accepted;
  run_frames(node, t, 40, 1023, counts_of(0.0));  // 200 ms at the rail
  EXPECT_EQ(node.stats().at_rail, 40u);
  EXPECT_EQ(node.stats().accepted, accepted);
  EXPECT_GE(node.stats().rejected_inputs(), 40u);
  const auto last = bus.last_published(topics::kSwing);
  EXPECT_FALSE(last->valid()) << "no measurement for longer than stale_timeout_s";
  EXPECT_LT(last->alpha_x(), 0.6) << "the rail's angle (1.40 rad) never entered the filter";
  run_frames(node, t, 3, 0, counts_of(0.0));  // the other rail
  EXPECT_EQ(node.stats().at_rail, 43u);
  run_frames(node, t, 40, counts_of(1.2), counts_of(0.0));  // 69 deg: inside the travel
  EXPECT_GT(node.stats().accepted, accepted);
  EXPECT_TRUE(bus.last_published(topics::kSwing)->valid());
  EXPECT_NEAR(bus.last_published(topics::kSwing)->alpha_x(), 1.2, 5e-3);
}

TEST_F(SwingNodeTest, StaleFifoLikeStreamPublishesInvalidAndRecovers) {
  auto cfg = level_cfg();
  SwingSensorNode node(bus, cfg, &dev);
  std::int64_t t = kT0;
  run_frames(node, t, 20, counts_of(0.1), counts_of(0.1));
  EXPECT_TRUE(bus.last_published(topics::kSwing)->valid());
  for (int k = 0; k < 20; ++k) node.step(t += 5 * kMs);  // 100 ms without frames
  EXPECT_TRUE(node.stale());
  EXPECT_EQ(node.stats().stale_episodes, 1u);
  const auto s = bus.last_published(topics::kSwing);
  EXPECT_FALSE(s->valid());
  EXPECT_NEAR(s->alpha_x(), 0.1, 5e-3) << "the last values, finite";
  EXPECT_EQ(node.health(), runtime::Health::kDegraded);
  run_frames(node, t, 5, counts_of(0.1), counts_of(0.1));
  EXPECT_FALSE(node.stale());
  EXPECT_TRUE(bus.last_published(topics::kSwing)->valid());
  expect_all_finite(bus.published(topics::kSwing));
}

TEST_F(SwingNodeTest, MissingDeviceIsRetriedWithBackoffAndOpenedWhenItAppears) {
  auto cfg = level_cfg();
  cfg.reconnect_min_s = 0.1;
  cfg.reconnect_max_s = 0.4;
  dev.set_present(false);
  SwingSensorNode node(bus, cfg, &dev);
  std::int64_t t = kT0;
  std::vector<double> delays;
  for (int k = 0; k < 400; ++k) {  // 2 s
    const auto before = node.stats().open_attempts;
    node.step(t);
    if (node.stats().open_attempts > before) delays.push_back(static_cast<double>(t - kT0) * 1e-9);
    t += 5 * kMs;
  }
  // Attempts at 0, 0.1, 0.3, 0.7, 1.1, 1.5, 1.9 s: doubling up to reconnect_max_s.
  ASSERT_GE(delays.size(), 6u);
  EXPECT_NEAR(delays[1] - delays[0], 0.1, 0.006);
  EXPECT_NEAR(delays[2] - delays[1], 0.2, 0.006);
  EXPECT_NEAR(delays[3] - delays[2], 0.4, 0.006);
  EXPECT_NEAR(delays[4] - delays[3], 0.4, 0.006);
  EXPECT_EQ(node.stats().open_failures, delays.size());
  EXPECT_EQ(node.health(), runtime::Health::kDegraded);
  EXPECT_FALSE(node.connected());
  const auto pub = bus.published(topics::kSwing);
  ASSERT_FALSE(pub.empty());
  for (const auto& s : pub) EXPECT_FALSE(s.valid());
  expect_all_finite(pub);
  // The device appears: opened at the next attempt, readings flow.
  dev.set_present(true);
  for (int k = 0; k < 100; ++k) {
    if (dev.is_open()) dev.push(frame(t - kMs, counts_of(0.05), counts_of(0.0)));
    node.step(t);
    t += 5 * kMs;
  }
  EXPECT_TRUE(node.connected());
  EXPECT_TRUE(bus.last_published(topics::kSwing)->valid());
  const auto hb = bus.last_published(topics::kComponentStatus);
  ASSERT_TRUE(hb);
  EXPECT_GE(hb->rejected_inputs(), delays.size());
}

TEST_F(SwingNodeTest, DisconnectIsCountedAndTheDeviceReopenedWhenBack) {
  auto cfg = level_cfg();
  SwingSensorNode node(bus, cfg, &dev);
  std::int64_t t = kT0;
  run_frames(node, t, 10, counts_of(0.1), counts_of(0.0));
  dev.set_present(false);  // unplugged
  node.step(t += 5 * kMs);
  EXPECT_EQ(node.stats().disconnects, 1u);
  EXPECT_FALSE(node.connected());
  EXPECT_FALSE(bus.last_published(topics::kSwing)->valid());
  for (int k = 0; k < 40; ++k) node.step(t += 5 * kMs);
  EXPECT_GT(node.stats().open_failures, 0u);
  dev.set_present(true);
  for (int k = 0; k < 100; ++k) {
    if (dev.is_open()) dev.push(frame(t - kMs, counts_of(0.1), counts_of(0.0)));
    node.step(t += 5 * kMs);
  }
  EXPECT_EQ(dev.opens(), 2u);
  EXPECT_TRUE(bus.last_published(topics::kSwing)->valid());
}

TEST_F(SwingNodeTest, GarbageBytesNeverCrashNorPublishNonFinite) {
  auto cfg = level_cfg();
  SwingSensorNode node(bus, cfg, &dev);
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int> byte(0, 255);
  std::int64_t t = kT0;
  for (int k = 0; k < 300; ++k) {
    std::vector<std::uint8_t> junk(static_cast<std::size_t>(byte(rng)));
    for (auto& b : junk) b = static_cast<std::uint8_t>(byte(rng));
    dev.push_bytes(junk);
    if (k % 3 == 0) dev.push(frame(t - kMs, counts_of(0.1), counts_of(0.1)));
    node.step(t);
    t += 5 * kMs;
  }
  expect_all_finite(bus.published(topics::kSwing));
  EXPECT_GT(node.stats().ignored_events + node.stats().out_of_range + node.stats().too_large, 0u);
}

TEST_F(SwingNodeTest, FifoAsTheDeviceWriterGoneAndBack) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / ("antiswing_swing_node_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto path = (dir / "pot").string();
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  auto cfg = level_cfg();
  cfg.device_path = path;
  cfg.use_event_time = false;  // the test's stamps are not the node's time base
  evdev::DeviceEventStream fifo(path);
  SwingSensorNode node(bus, cfg, &fifo);
  std::int64_t t = kT0;
  node.step(t);
  EXPECT_TRUE(fifo.is_open());
  EXPECT_FALSE(node.connected()) << "open, but no writer yet";
  EXPECT_EQ(node.stats().disconnects, 0u);
  auto write_frames = [&](int fd, int n) {
    for (int k = 0; k < n; ++k) {
      const auto b = evdev::encode_events(frame(t, counts_of(-0.15), counts_of(0.05)));
      ASSERT_EQ(::write(fd, b.data(), b.size()), static_cast<ssize_t>(b.size()));
      node.step(t += 5 * kMs);
    }
  };
  int w = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);
  ASSERT_GE(w, 0);
  write_frames(w, 40);
  EXPECT_NEAR(bus.last_published(topics::kSwing)->alpha_x(), -0.15, 2e-3);
  EXPECT_TRUE(bus.last_published(topics::kSwing)->valid());
  ::close(w);  // the writer goes away: EOF
  node.step(t += 5 * kMs);
  EXPECT_EQ(node.stats().disconnects, 1u);
  EXPECT_FALSE(node.connected());
  for (int k = 0; k < 500; ++k) node.step(t += 5 * kMs);  // 2.5 s: the path is reopened meanwhile
  EXPECT_EQ(node.stats().disconnects, 1u) << "one episode";
  EXPECT_GE(node.stats().open_attempts, 2u);
  EXPECT_TRUE(node.stale());
  EXPECT_FALSE(bus.last_published(topics::kSwing)->valid());
  w = ::open(path.c_str(), O_WRONLY | O_NONBLOCK);
  ASSERT_GE(w, 0);
  write_frames(w, 40);
  EXPECT_TRUE(node.connected());
  EXPECT_TRUE(bus.last_published(topics::kSwing)->valid());
  EXPECT_EQ(node.stats().disconnects, 1u);
  ::close(w);
  node.stop(t);
  std::filesystem::remove_all(dir);
}

TEST_F(SwingNodeTest, SwingRawSourceUsesTheSameCalibrationAndFilter) {
  auto cfg = level_cfg();
  cfg.source = "swing_raw";
  SwingSensorNode node(bus, cfg, nullptr);
  sim::SwingSensorConfig sc;
  const sim::SwingSensorModel pot(sc, 1);
  std::int64_t t = kT0;
  for (int k = 0; k < 100; ++k) {
    msg::SwingRaw r;
    r.timestamp_sample(static_cast<std::uint64_t>(t - 2 * kMs));
    r.adc_x(pot.encode(12.0 * kDeg));
    r.adc_y(pot.encode(-5.0 * kDeg));
    bus.inject(topics::kSwingRaw, r);
    node.step(t);
    t += 5 * kMs;
  }
  const auto s = bus.last_published(topics::kSwing);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->valid());
  EXPECT_NEAR(s->alpha_x(), 12.0 * kDeg, pot.quantum());
  EXPECT_NEAR(s->alpha_y(), -5.0 * kDeg, pot.quantum());
  // The same sample again is not a new reading.
  node.step(t);
  EXPECT_EQ(node.stats().readings, 100u);
  EXPECT_THROW(SwingSensorNode(bus, level_cfg(), nullptr), std::invalid_argument) << "evdev needs a port";
}

TEST(SwingNodeConfig, CrossKeyChecksNameTheKey) {
  SwingSensorNodeConfig c;
  c.range_x_max = c.range_x_min;
  try {
    check_config(c, "f.yaml");
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'range_x_max'"), std::string::npos) << e.what();
  }
  c = SwingSensorNodeConfig{};
  c.calibration.beta_y.axis = 0;
  EXPECT_THROW(check_config(c, "f.yaml"), config::ConfigError);
  c = SwingSensorNodeConfig{};
  c.reconnect_min_s = 5.0;
  EXPECT_THROW(check_config(c, "f.yaml"), config::ConfigError);
  EXPECT_NO_THROW(check_config(SwingSensorNodeConfig{}, "f.yaml"));
}

TEST(SwingNodeConfig, ShippedFilesLoadAndPassTheChecks) {
  for (const char* f : {"config/swing_sensor.yaml", "config/swing_sensor_sim.yaml"}) {
    const auto path = std::filesystem::path(ANTISWING_SOURCE_DIR) / f;
    const auto c = config::load_file<SwingSensorNodeConfig>(path);
    EXPECT_NO_THROW(check_config(c, path.string())) << f;
  }
}

}  // namespace
}  // namespace antiswing::swing_node
