// Process-level tests of antiswing-mixer over Fast DDS on loopback: bad configuration -> exit
// code 2 with one line; ARM on command/arming with a nominal safety/status and a wrench;
// the wrench stops -> FAILSAFE (command timeout) with the descent thrust on actuators/motors;
// SIGTERM -> exit 0. Domains 170-179.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "antiswing/bus/fastdds_bus.hpp"
#include "child_process.hpp"
#include "process_fixture.hpp"

namespace {
using antiswing::testing::ChildProcess;
using namespace std::chrono_literals;
namespace topics = antiswing::bus::topics;
namespace msg = antiswing::msg;

class MixerProcess : public antiswing::testing::ProcessFixture {
 protected:
  static void expect_bad_input(const std::vector<std::string>& args, const std::vector<std::string>& parts) {
    ProcessFixture::expect_bad_input(MIXER_BIN, args, parts);
  }
};

TEST_F(MixerProcess, OutOfRangeKeyExitsWith2) {
  const std::string f = write_file("range.yaml", "command_timeout_s: 99\n");
  expect_bad_input({"--config", f}, {f, "key 'command_timeout_s'", "value '99'", "expected a number in"});
}

TEST_F(MixerProcess, UnknownOutputExitsWith2) {
  const std::string f = write_file("out.yaml", "output: can\n");
  expect_bad_input({"--config", f}, {f, "key 'output'", "value 'can'"});
}

TEST_F(MixerProcess, MissingVehicleFileExitsWith2) {
  const std::string f = write_file("veh.yaml", "vehicle_file: no/such/vehicle.yaml\n");
  expect_bad_input({"--config", f}, {f, "key 'vehicle_file'", "value 'no/such/vehicle.yaml'"});
}

TEST_F(MixerProcess, ArmsOnCommandAndTimesOutIntoFailsafe) {
  constexpr int kDomain = 173;
  antiswing::bus::FastDdsBus bus(kDomain, "mixer_process_test");
  auto safety_pub = bus.publisher(topics::kSafetyStatus);
  auto wrench_pub = bus.publisher(topics::kControlWrench);
  auto arming_pub = bus.publisher(topics::kArming);
  auto status_sub = bus.subscriber(topics::kMixerStatus);
  auto motors_sub = bus.subscriber(topics::kMotors);
  const std::string f = write_file("ok.yaml",
                                   "command_timeout_s: 0.2\nmonitor_timeout_s: 10\nfailsafe_hold_s: 30\n"
                                   "status_period_s: 0.1\n");
  ChildProcess node({MIXER_BIN, "--config", f, "--domain", std::to_string(kDomain), "--log-level", "info"});
  ASSERT_TRUE(node.wait_for_stdout("ready", 20s)) << node.stderr_text();
  ASSERT_TRUE(arming_pub.wait_for_readers(1, 20s)) << node.stderr_text();
  ASSERT_TRUE(wrench_pub.wait_for_readers(1, 20s)) << node.stderr_text();
  ASSERT_TRUE(safety_pub.wait_for_readers(1, 20s)) << node.stderr_text();
  ASSERT_TRUE(status_sub.wait_for_writers(1, 20s)) << node.stderr_text();

  msg::SafetyStatus s;
  s.state(msg::SAFETY_NOMINAL);
  safety_pub.publish(s);
  msg::ControlWrench w;
  w.u1(1.7 * 9.81);
  w.tau_B({0.0, 0.0, 0.0});
  msg::ArmingCommand c;
  c.kind(msg::ARM_ARM);
  c.command_id(1);
  antiswing::bus::set_text(c.source(), "mixer_process_test");

  // Wrenches keep coming; ARM until the mixer reports ARMED (a refusal before the first wrench
  // arrived is possible and is retried).
  bool armed = false;
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (!armed && std::chrono::steady_clock::now() < end) {
    wrench_pub.publish(w);
    arming_pub.publish(c);
    c.command_id(c.command_id() + 1);
    for (int i = 0; i < 5 && !armed; ++i) {
      wrench_pub.publish(w);
      if (status_sub.wait_for_sample(20ms)) armed = status_sub.latest().state() == msg::MIXER_ARMED;
    }
  }
  ASSERT_TRUE(armed) << node.stderr_text();
  ASSERT_TRUE(motors_sub.wait_for_sample(5s));
  bool motors_armed = false;
  const auto end2 = std::chrono::steady_clock::now() + 5s;
  while (!motors_armed && std::chrono::steady_clock::now() < end2) {
    wrench_pub.publish(w);
    if (motors_sub.wait_for_sample(20ms)) motors_armed = motors_sub.latest().armed();
  }
  EXPECT_TRUE(motors_armed);

  // No more wrenches: FAILSAFE by command timeout, rotors at the hold thrust (0.95 hover).
  bool failsafe = false;
  const auto end3 = std::chrono::steady_clock::now() + 10s;
  while (!failsafe && std::chrono::steady_clock::now() < end3) {
    if (status_sub.wait_for_sample(50ms)) failsafe = status_sub.latest().state() == msg::MIXER_FAILSAFE;
  }
  ASSERT_TRUE(failsafe) << node.stderr_text();
  EXPECT_NE(antiswing::bus::get_text(status_sub.latest().reason()).find("command timeout"), std::string::npos);
  motors_sub.poll();
  ASSERT_TRUE(motors_sub.wait_for_sample(5s));
  const auto& m = motors_sub.latest();
  EXPECT_TRUE(m.armed());
  double f_sum = 0.0;
  for (double o : m.omega()) f_sum += 1.16e-5 * o * o;  // C_T of config/vehicle/q450.yaml
  EXPECT_NEAR(f_sum, 0.95 * 1.7 * 9.81, 1e-6);
  EXPECT_NE(node.stderr_text().find("ARMED -> FAILSAFE"), std::string::npos) << node.stderr_text();

  node.terminate();
  EXPECT_EQ(node.wait_for_exit(10s), 0) << node.stderr_text();
}

}  // namespace
