// The Fast DDS mixer obeys the Cyclone DDS safety monitor, over processes: this test plays
// estimator, swing sensor and controller (Fast DDS publishers), arms the mixer, then violates
// a rule and measures the time from the violating sample to the motors in the failsafe or
// killed state. Repeated trials; median and worst are printed (docs/safety.md reports them).
//   FAILSAFE trial: payload swing 40 deg (> the 30 deg this test sets, swing_angle, severity failsafe). Latency: from
//     the violating payload/swing sample's timestamp_sample to the first actuators/motors
//     sample published at or after the mixer's FAILSAFE transition.
//   KILL trial: tilt 80 deg in vehicle/state (> 60, tilt, severity kill). Latency: from the
//     violating sample's timestamp_sample to the first actuators/motors sample with armed = false.
// Every stamp is CLOCK_MONOTONIC of this host (the processes share it). Domains 160-169.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "antiswing/bus/fastdds_bus.hpp"
#include "child_process.hpp"
#include "process_fixture.hpp"

namespace {
using antiswing::testing::ChildProcess;
using namespace std::chrono_literals;
namespace topics = antiswing::bus::topics;
namespace msg = antiswing::msg;

constexpr int kTrials = 10;  // per kind

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
          .count());
}

class SafetyMixer : public antiswing::testing::ProcessFixture {};

void report(const char* what, std::vector<double> ms) {
  std::sort(ms.begin(), ms.end());
  const double median = ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
  std::string all;
  for (double v : ms) all += (all.empty() ? "" : " ") + std::to_string(v).substr(0, 5);
  std::printf("[latency] %s over %zu trials: median %.1f ms, worst %.1f ms (all: %s)\n", what, ms.size(), median,
              ms.back(), all.c_str());
  std::fflush(stdout);
}

TEST_F(SafetyMixer, FastDdsMixerObeysTheCycloneMonitor) {
  constexpr int kDomain = 161;
  antiswing::bus::FastDdsBus bus(kDomain, "safety_mixer_test");
  auto state_pub = bus.publisher(topics::kVehicleState);
  auto swing_pub = bus.publisher(topics::kSwing);
  auto wrench_pub = bus.publisher(topics::kControlWrench);
  auto arming_pub = bus.publisher(topics::kArming);
  auto safety_sub = bus.subscriber(topics::kSafetyStatus);
  auto mixer_sub = bus.subscriber(topics::kMixerStatus);
  auto motors_sub = bus.subscriber(topics::kMotors);

  const std::string monitor_cfg =
      write_file("monitor.yaml",
                 "min_dwell_s: 0.2\nstartup_grace_s: 0.0\nlatch_kill: false\n"
                 "stale_data:\n  mocap_pose_s: 0\n  swing_s: 0\n  vehicle_state_s: 0\n  control_wrench_s: 0\n"
                 "liveness:\n  components: []\n  use_dds_liveliness: false\n"
                 "tilt:\n  trigger_time_s: 0.0\n  clear_time_s: 0.1\n"
                 "swing_angle:\n  trigger_time_s: 0.0\n  clear_time_s: 0.1\n  limit_deg: 30.0\n  clear_deg: 20.0\n"
                 "position_error:\n  enabled: false\nsaturation:\n  enabled: false\n");
  const std::string mixer_cfg = write_file(
      "mixer.yaml", "command_timeout_s: 0.5\nmonitor_timeout_s: 0.5\nfailsafe_hold_s: 30\nstatus_period_s: 0.1\n");
  const std::string d = std::to_string(kDomain);
  ChildProcess monitor({SAFETY_MONITOR_BIN, "--config", monitor_cfg, "--domain", d, "--log-level", "warn"});
  ChildProcess mixer({MIXER_BIN, "--config", mixer_cfg, "--domain", d, "--log-level", "warn"});
  ASSERT_TRUE(monitor.wait_for_stdout("ready", 20s)) << monitor.stderr_text();
  ASSERT_TRUE(mixer.wait_for_stdout("ready", 20s)) << mixer.stderr_text();
  ASSERT_TRUE(state_pub.wait_for_readers(1, 20s));
  ASSERT_TRUE(swing_pub.wait_for_readers(1, 20s));
  ASSERT_TRUE(wrench_pub.wait_for_readers(2, 20s));  // mixer and monitor
  ASSERT_TRUE(arming_pub.wait_for_readers(1, 20s));
  ASSERT_TRUE(safety_sub.wait_for_writers(1, 20s));
  ASSERT_TRUE(mixer_sub.wait_for_writers(1, 20s));
  ASSERT_TRUE(motors_sub.wait_for_writers(1, 20s));

  // What the test publishes every 5 ms: tilt and swing angles (deg), a hover wrench.
  double tilt_deg = 0.0;
  double swing_deg = 0.0;
  std::uint64_t violation_ts = 0;  // timestamp_sample of the first violating sample of a trial
  bool stamp_violation = false;
  std::uint32_t command_id = 0;
  std::function<void(const msg::MotorCommand&)> on_motors;
  motors_sub.on_sample([&on_motors](const msg::MotorCommand& m) {
    if (on_motors) on_motors(m);
  });
  const auto pump = [&](const std::function<bool()>& done, std::chrono::seconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      const std::uint64_t ts = now_ns();
      if (stamp_violation) {
        violation_ts = ts;
        stamp_violation = false;
      }
      msg::VehicleState s;
      s.timestamp_sample(ts);
      s.timestamp(ts);
      std::array<double, 8> q{};
      q[2] = 1.0;
      q[3] = tilt_deg * std::numbers::pi / 180.0;
      s.q(q);
      s.pose_valid(true);
      s.swing_valid(true);
      s.valid(true);
      state_pub.publish(s);
      msg::SwingState sw;
      sw.timestamp_sample(ts);
      sw.timestamp(ts);
      sw.alpha_x(swing_deg * std::numbers::pi / 180.0);
      sw.valid(true);
      swing_pub.publish(sw);
      msg::ControlWrench w;
      w.timestamp_sample(ts);
      w.timestamp(ts);
      w.u1(1.7 * 9.81);
      wrench_pub.publish(w);
      safety_sub.poll();
      mixer_sub.poll();
      motors_sub.poll();
      if (done()) return true;
      std::this_thread::sleep_for(5ms);  // the publishers' rate, not a synchronisation
    }
    return false;
  };
  const auto mixer_state = [&]() -> int { return mixer_sub.has_sample() ? mixer_sub.latest().state() : -1; };
  const auto safety_state = [&]() -> int { return safety_sub.has_sample() ? safety_sub.latest().state() : -1; };
  const auto command = [&](std::uint8_t kind) {
    msg::ArmingCommand c;
    c.kind(kind);
    c.command_id(++command_id);
    antiswing::bus::set_text(c.source(), "safety_mixer_test");
    arming_pub.publish(c);
  };
  // From any state: back to ARMED with the monitor NOMINAL.
  const auto arm = [&]() {
    if (!pump([&] { return safety_state() == msg::SAFETY_NOMINAL; }, 10s)) return false;
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < end) {
      const int s = mixer_state();
      if (s == msg::MIXER_ARMED) return true;
      command(s == msg::MIXER_KILLED ? msg::ARM_RESET : (s == msg::MIXER_FAILSAFE ? msg::ARM_DISARM : msg::ARM_ARM));
      pump([&] { return mixer_state() != s; }, 1s);
    }
    return false;
  };

  std::vector<double> failsafe_ms;
  std::vector<double> kill_ms;
  for (int trial = 0; trial < 2 * kTrials; ++trial) {
    const bool kill = trial % 2 == 1;
    ASSERT_TRUE(arm()) << "trial " << trial << ": mixer " << mixer_state() << " safety " << safety_state() << "\n"
                       << mixer.stderr_text() << monitor.stderr_text();
    std::uint64_t transition_ns = 0;
    std::vector<std::pair<std::uint64_t, bool>> motors;  // (timestamp, armed) of every sample since the violation
    on_motors = [&](const msg::MotorCommand& m) {
      if (violation_ts != 0) motors.emplace_back(m.timestamp(), m.armed());
    };
    // The first motors sample in the target state (whichever topic is delivered first).
    const auto motors_in_state = [&]() -> std::uint64_t {
      for (const auto& [ts, armed] : motors) {
        if (kill ? !armed : (transition_ns != 0 && ts >= transition_ns)) return ts;
      }
      return 0;
    };
    violation_ts = 0;
    stamp_violation = true;
    (kill ? tilt_deg : swing_deg) = kill ? 80.0 : 40.0;
    const int want = kill ? msg::MIXER_KILLED : msg::MIXER_FAILSAFE;
    const bool reached = pump(
        [&] {
          if (transition_ns == 0 && mixer_state() == want) transition_ns = mixer_sub.latest().timestamp_sample();
          return transition_ns != 0 && motors_in_state() != 0;
        },
        10s);
    const std::uint64_t motors_ns = motors_in_state();
    ASSERT_TRUE(reached) << "trial " << trial << "\n" << mixer.stderr_text() << monitor.stderr_text();
    EXPECT_EQ(safety_state(), kill ? msg::SAFETY_KILL : msg::SAFETY_FAILSAFE);
    EXPECT_EQ(safety_sub.latest().worst_rule(), kill ? msg::SAFETY_RULE_TILT : msg::SAFETY_RULE_SWING_ANGLE);
    ASSERT_GT(motors_ns, violation_ts);
    (kill ? kill_ms : failsafe_ms).push_back(static_cast<double>(motors_ns - violation_ts) * 1e-6);
    on_motors = nullptr;
    tilt_deg = 0.0;
    swing_deg = 0.0;
  }
  report("swing_angle violation -> motors in FAILSAFE", failsafe_ms);
  report("tilt violation -> motors KILLED", kill_ms);
  // A sanity bound, far above what is measured: the monitor must act within a few loop periods.
  EXPECT_LT(*std::max_element(failsafe_ms.begin(), failsafe_ms.end()), 500.0);
  EXPECT_LT(*std::max_element(kill_ms.begin(), kill_ms.end()), 500.0);

  monitor.terminate();
  mixer.terminate();
  EXPECT_EQ(monitor.wait_for_exit(10s), 0) << monitor.stderr_text();
  EXPECT_EQ(mixer.wait_for_exit(10s), 0) << mixer.stderr_text();
}

}  // namespace
