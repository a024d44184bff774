// Process-level tests of antiswing-swing-sensor over Fast DDS on loopback: bad config -> exit 2
// with one line; a missing device -> a clear line, counted, DEGRADED, invalid but finite
// payload/swing, no crash; a FIFO as the device that disappears (writer closes) and comes
// back, with garbage bytes in between. Domains 171-172.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/evdev/input_event.hpp"
#include "antiswing/swing/calibration.hpp"
#include "child_process.hpp"
#include "process_fixture.hpp"

namespace {
using antiswing::testing::ChildProcess;
using namespace std::chrono_literals;
namespace topics = antiswing::bus::topics;
namespace ev = antiswing::evdev;
const antiswing::swing::AxisCalibration kCal;  // the default calibration (the simulated pot)

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::vector<std::uint8_t> frame_bytes(std::int32_t x, std::int32_t y) {
  const std::int64_t t = now_ns();
  const std::vector<ev::InputEvent> f{
      {t, ev::kEvAbs, ev::kAbsX, x}, {t, ev::kEvAbs, ev::kAbsY, y}, {t, ev::kEvSyn, ev::kSynReport, 0}};
  return ev::encode_events(f);
}

class SwingProcess : public antiswing::testing::ProcessFixture {};

TEST_F(SwingProcess, BadConfigExitsWith2AndOneLine) {
  const std::string f = write_file("bad.yaml", "attitude_source: imu\n");
  expect_bad_input(SWING_SENSOR_BIN, {"--config", f}, {f, "key 'attitude_source'", "value 'imu'"});
  const std::string g = write_file("range.yaml", "range_x_min: 500\nrange_x_max: 400\n");
  expect_bad_input(SWING_SENSOR_BIN, {"--config", g}, {g, "key 'range_x_max'", "value '400'"});
  const std::string h = write_file("rate.yaml", "filter:\n  accel_psd: -1\n");
  expect_bad_input(SWING_SENSOR_BIN, {"--config", h}, {h, "key 'filter.accel_psd'", "value '-1'"});
}

TEST_F(SwingProcess, MissingDeviceIsReportedCountedAndDegradedWithoutACrash) {
  constexpr int kDomain = 171;
  antiswing::bus::FastDdsBus bus(kDomain, "swing_process_test");
  auto swing_sub = bus.subscriber(topics::kSwing);
  auto status_sub = bus.subscriber(topics::kComponentStatus);
  const std::string dev = (dir_ / "no_such_event").string();
  const std::string f = write_file("missing.yaml", "device_path: " + dev +
                                                       "\nattitude_source: level\nstatus_period_s: 0.1\n"
                                                       "reconnect_max_s: 0.2\nlog_period_s: 0\n");
  ChildProcess node({SWING_SENSOR_BIN, "--config", f, "--domain", std::to_string(kDomain)});
  ASSERT_TRUE(node.wait_for_stdout("ready", 20s)) << node.stderr_text();
  EXPECT_TRUE(node.wait_for_stderr("device missing", 10s)) << node.stderr_text();
  EXPECT_NE(node.stderr_text().find(dev), std::string::npos) << "the line names the path";
  bool degraded = false;
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (!degraded && std::chrono::steady_clock::now() < end) {
    if (status_sub.wait_for_sample(100ms)) {
      const auto& s = status_sub.latest();
      degraded = antiswing::bus::get_text(s.name()) == "swing_sensor" &&
                 s.health() == antiswing::msg::HEALTH_DEGRADED && s.rejected_inputs() >= 2;
    }
  }
  EXPECT_TRUE(degraded) << node.stderr_text();
  ASSERT_TRUE(swing_sub.wait_for_sample(10s));
  const auto& s = swing_sub.latest();
  EXPECT_FALSE(s.valid());
  EXPECT_TRUE(std::isfinite(s.alpha_x()) && std::isfinite(s.alpha_y()) && std::isfinite(s.alpha_x_rate()) &&
              std::isfinite(s.alpha_y_rate()));
  EXPECT_TRUE(node.running());
  node.terminate();
  EXPECT_EQ(node.wait_for_exit(10s), 0) << node.stderr_text();
}

TEST_F(SwingProcess, FifoDeviceDisappearsComesBackAndSurvivesGarbage) {
  constexpr int kDomain = 172;
  antiswing::bus::FastDdsBus bus(kDomain, "swing_process_test");
  auto swing_sub = bus.subscriber(topics::kSwing);
  const std::string fifo = (dir_ / "pot.fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string f = write_file("fifo.yaml", "device_path: " + fifo +
                                                    "\nattitude_source: level\nreconnect_min_s: 0.02\n"
                                                    "reconnect_max_s: 0.1\nlog_period_s: 0\n");
  ChildProcess node({SWING_SENSOR_BIN, "--config", f, "--domain", std::to_string(kDomain)});
  ASSERT_TRUE(node.wait_for_stdout("ready", 20s)) << node.stderr_text();
  ASSERT_TRUE(swing_sub.wait_for_writers(1, 20s));

  // The writer can open (non-blocking) only while the node holds the read end: retry.
  auto open_writer = [&] {
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < end) {
      const int w = ::open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
      if (w >= 0) return w;
      std::this_thread::sleep_for(5ms);  // polling a condition that has no notification
    }
    return -1;
  };
  // Writes a frame every 5 ms until a valid payload/swing near alpha_x arrives.
  auto stream_until_valid = [&](int w, double alpha_x) {
    const auto end = std::chrono::steady_clock::now() + 15s;
    while (std::chrono::steady_clock::now() < end) {
      const auto b =
          frame_bytes(static_cast<std::int32_t>(std::lround(kCal.centre_counts + alpha_x * kCal.counts_per_rad)), 512);
      if (::write(w, b.data(), b.size()) < 0) return false;
      if (swing_sub.wait_for_sample(5ms) && swing_sub.latest().valid() &&
          std::abs(swing_sub.latest().alpha_x() - alpha_x) < 0.01)
        return true;
    }
    return false;
  };
  int w = open_writer();
  ASSERT_GE(w, 0);
  EXPECT_TRUE(stream_until_valid(w, 0.2)) << node.stderr_text();

  // Garbage bytes: counted or ignored, never non-finite, no crash.
  std::vector<std::uint8_t> junk(4000);
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<std::uint8_t>((i * 7919u + 13u) & 0xffu);
  ASSERT_GT(::write(w, junk.data(), junk.size()), 0);
  // The writer goes away mid-stream: the node says so and reopens.
  ::close(w);
  EXPECT_TRUE(node.wait_for_stderr("disconnected", 10s)) << node.stderr_text();
  w = open_writer();
  ASSERT_GE(w, 0);
  EXPECT_TRUE(stream_until_valid(w, -0.1)) << node.stderr_text();
  ::close(w);
  while (swing_sub.poll() > 0) {
    const auto& s = swing_sub.latest();
    EXPECT_TRUE(std::isfinite(s.alpha_x()) && std::isfinite(s.alpha_x_rate()));
  }
  EXPECT_TRUE(node.running());
  node.terminate();
  EXPECT_EQ(node.wait_for_exit(10s), 0) << node.stderr_text();
}

}  // namespace
