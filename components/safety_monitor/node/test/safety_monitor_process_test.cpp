// Process-level tests of antiswing-safety-monitor: the monitor (Cyclone DDS) reads topics
// written by Fast DDS publishers in this test and publishes safety/status, read here by a
// Fast DDS subscriber; bad configuration -> exit code 2 with one line; SIGTERM -> exit 0 with
// a final HEALTH_STOPPING heartbeat. Domains 150-159.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "antiswing/bus/fastdds_bus.hpp"
#include "child_process.hpp"
#include "process_fixture.hpp"
#include "vehicle_state_sample.hpp"

namespace {
using antiswing::testing::ChildProcess;
using antiswing::testing::hover_state;
using antiswing::testing::steady_now_ns;
using namespace std::chrono_literals;
namespace topics = antiswing::bus::topics;
namespace msg = antiswing::msg;

constexpr char kBin[] = SAFETY_MONITOR_BIN;
using SafetyMonitorProcess = antiswing::testing::ProcessFixtureFor<kBin>;

TEST_F(SafetyMonitorProcess, OutOfRangeKeyExitsWith2) {
  const std::string f = write_file("range.yaml", "swing_angle:\n  limit_deg: 200\n");
  expect_bad_input({"--config", f}, {f, "key 'swing_angle.limit_deg'", "value '200'", "expected a number in"});
}

TEST_F(SafetyMonitorProcess, ClearAboveLimitExitsWith2) {
  const std::string f = write_file("clear.yaml", "tilt:\n  limit_deg: 30\n  clear_deg: 40\n");
  expect_bad_input({"--config", f}, {f, "key 'tilt.clear_deg'", "value '40'", "expected less than tilt.limit_deg"});
}

TEST_F(SafetyMonitorProcess, UnknownSeverityExitsWith2) {
  const std::string f = write_file("sev.yaml", "geofence:\n  severity: panic\n");
  expect_bad_input({"--config", f}, {f, "key 'geofence.severity'", "value 'panic'"});
}

TEST_F(SafetyMonitorProcess, CycloneMonitorDecidesOnFastDdsTopicsAndAFastDdsReaderGetsIt) {
  constexpr int kDomain = 151;
  antiswing::bus::FastDdsBus bus(kDomain, "safety_monitor_process_test");
  std::optional<antiswing::bus::Publisher<msg::VehicleState>> state_pub(bus.publisher(topics::kVehicleState));
  auto swing_pub = bus.publisher(topics::kSwing);
  auto beat_pub = bus.publisher(topics::kComponentStatus);
  auto safety_sub = bus.subscriber(topics::kSafetyStatus);
  auto beats_sub = bus.subscriber(topics::kComponentStatus);
  const std::string f = write_file("ok.yaml",
                                   "min_dwell_s: 0.2\nstartup_grace_s: 3.5\nlatch_kill: false\n"
                                   "stale_data:\n  mocap_pose_s: 0\n  swing_s: 0\n  control_wrench_s: 0\n"
                                   "  vehicle_state_s: 5.0\n  clear_time_s: 0.1\n"
                                   "liveness:\n  components:\n    - {name: controller, timeout_s: 1.0}\n"
                                   "swing_angle:\n  clear_time_s: 0.1\n  limit_deg: 30\n  clear_deg: 20\n"
                                   "non_finite:\n  clear_time_s: 0.2\n");
  ChildProcess monitor({SAFETY_MONITOR_BIN, "--config", f, "--domain", std::to_string(kDomain), "--log-level", "info"});
  ASSERT_TRUE(monitor.wait_for_stdout("ready", 20s)) << monitor.stderr_text();
  ASSERT_TRUE(state_pub->wait_for_readers(1, 20s)) << monitor.stderr_text();
  ASSERT_TRUE(swing_pub.wait_for_readers(1, 20s)) << monitor.stderr_text();
  ASSERT_TRUE(beat_pub.wait_for_readers(1, 20s)) << monitor.stderr_text();
  ASSERT_TRUE(safety_sub.wait_for_writers(1, 20s)) << monitor.stderr_text();

  // The test plays estimator, swing sensor and controller at 100 Hz; `swing_deg` and `nan`
  // shape what it publishes. pump() runs until `done(latest safety/status)` or the timeout.
  double swing_deg = 0.0;
  bool nan_state = false;
  bool publish_state = true;
  std::uint64_t statuses = 0;
  const auto pump = [&](const std::function<bool(const msg::SafetyStatus&)>& done, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    int tick = 0;
    while (std::chrono::steady_clock::now() < end) {
      const std::uint64_t ts = steady_now_ns();
      if (publish_state) {
        auto s = hover_state(ts);
        if (nan_state) {
          auto q = s.q();
          q[4] = std::numeric_limits<double>::quiet_NaN();
          s.q(q);
        }
        state_pub->publish(s);
      }
      msg::SwingState sw;
      sw.timestamp_sample(ts);
      sw.timestamp(ts);
      sw.alpha_x(swing_deg * std::numbers::pi / 180.0);
      sw.valid(true);
      swing_pub.publish(sw);
      if (tick++ % 10 == 0) {
        msg::ComponentStatus hb;
        hb.timestamp_sample(ts);
        hb.timestamp(ts);
        antiswing::bus::set_text(hb.name(), "controller");
        hb.rate_hz(100.0);
        beat_pub.publish(hb);
      }
      statuses += safety_sub.poll();
      if (safety_sub.has_sample() && done(safety_sub.latest())) return true;
      std::this_thread::sleep_for(10ms);  // the publishers' rate, not a synchronisation
    }
    return false;
  };
  const auto in_state = [](std::uint8_t s) { return [s](const msg::SafetyStatus& m) { return m.state() == s; }; };

  // Fresh topics and heartbeats. Until the monitor has seen every required heartbeat and
  // stream once it is WARNING ("starting: waiting for ..."): a reliable transient-local Fast DDS
  // writer's first data can reach Cyclone only after its first HEARTBEAT (up to the 3 s
  // heartbeat period). Then NOMINAL, and safety/status every 20 ms meanwhile.
  ASSERT_TRUE(pump(in_state(msg::SAFETY_NOMINAL), 15s))
      << antiswing::bus::get_text(safety_sub.latest().reason()) << "\n"
      << monitor.stderr_text();
  statuses = 0;
  pump([](const msg::SafetyStatus&) { return false; }, 2s);
  ASSERT_EQ(safety_sub.latest().state(), msg::SAFETY_NOMINAL) << antiswing::bus::get_text(safety_sub.latest().reason());
  EXPECT_GE(statuses, 60u) << "safety/status about every 20 ms";

  // Human-safety rule: the payload swings 40 deg (> 30): FAILSAFE, caused by swing_angle.
  swing_deg = 40.0;
  ASSERT_TRUE(pump(in_state(msg::SAFETY_FAILSAFE), 10s)) << monitor.stderr_text();
  {
    const auto& m = safety_sub.latest();
    EXPECT_EQ(m.worst_rule(), msg::SAFETY_RULE_SWING_ANGLE);
    EXPECT_EQ(m.cause_rules(), 1u << msg::SAFETY_RULE_SWING_ANGLE);
    EXPECT_NEAR(m.worst_value(), 40.0 * std::numbers::pi / 180.0, 1e-9);
    EXPECT_NEAR(m.worst_limit(), 30.0 * std::numbers::pi / 180.0, 1e-9);
    EXPECT_EQ(m.previous_state(), msg::SAFETY_NOMINAL);
    EXPECT_NE(std::string(antiswing::bus::get_text(m.reason())).find("swing_angle"), std::string::npos)
        << antiswing::bus::get_text(m.reason()) << "\n"
        << monitor.stderr_text();
  }
  swing_deg = 0.0;
  ASSERT_TRUE(pump(in_state(msg::SAFETY_NOMINAL), 10s)) << monitor.stderr_text();

  // A NaN in vehicle/state: counted, FAILSAFE by non_finite.
  nan_state = true;
  ASSERT_TRUE(pump(
      [](const msg::SafetyStatus& m) { return m.non_finite_samples() > 0 && m.state() == msg::SAFETY_FAILSAFE; }, 10s))
      << monitor.stderr_text();
  EXPECT_NE(safety_sub.latest().violated_rules() & (1u << msg::SAFETY_RULE_NON_FINITE), 0u);
  nan_state = false;
  ASSERT_TRUE(pump(in_state(msg::SAFETY_NOMINAL), 10s)) << monitor.stderr_text();

  // vehicle/state stops: the DDS deadline (100 ms) is missed: stale, FAILSAFE.
  publish_state = false;
  ASSERT_TRUE(pump(in_state(msg::SAFETY_FAILSAFE), 3s)) << monitor.stderr_text();
  EXPECT_NE(safety_sub.latest().cause_rules() & (1u << msg::SAFETY_RULE_STALE_DATA), 0u);
  EXPECT_NE(
      std::string(antiswing::bus::get_text(safety_sub.latest().reason())).find("vehicle/state DDS deadline missed"),
      std::string::npos)
      << "vehicle_state_s is 5 s: within 3 s only the DDS deadline status can tell; " << monitor.stderr_text();
  EXPECT_NE(monitor.stderr_text().find("NOMINAL -> FAILSAFE"), std::string::npos) << "transitions are logged";

  // The only vehicle/state writer is deleted: DDS liveliness (alive writers 0) -> liveness.
  state_pub.reset();
  ASSERT_TRUE(pump(
      [](const msg::SafetyStatus& m) { return (m.violated_rules() & (1u << msg::SAFETY_RULE_LIVENESS)) != 0; }, 10s))
      << monitor.stderr_text();

  // SIGTERM: exit 0, last heartbeat HEALTH_STOPPING.
  // 2 writers: the monitor's and this process's own beat_pub (Fast DDS matches local endpoints).
  ASSERT_TRUE(beats_sub.wait_for_writers(2, 10s));
  monitor.terminate();
  EXPECT_EQ(monitor.wait_for_exit(10s), 0) << monitor.stderr_text();
  bool stopping = false;
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (!stopping && std::chrono::steady_clock::now() < end) {
    beats_sub.on_sample([&stopping](const msg::ComponentStatus& s) {
      if (antiswing::bus::get_text(s.name()) == "safety_monitor" && s.health() == msg::HEALTH_STOPPING) stopping = true;
    });
    beats_sub.wait_for_sample(100ms);
  }
  EXPECT_TRUE(stopping);
}

}  // namespace
