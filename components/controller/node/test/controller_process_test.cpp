// Process-level tests of antiswing-controller over Fast DDS on loopback (the runtime applies
// the project's loopback profiles): vehicle/state in, control/wrench and control/status out;
// bad configuration -> exit code 2 with one line; SIGTERM -> exit 0. Domains 110-119.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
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
namespace fs = std::filesystem;
namespace topics = antiswing::bus::topics;

constexpr char kBin[] = CONTROLLER_BIN;
using ControllerProcess = antiswing::testing::ProcessFixtureFor<kBin>;

TEST_F(ControllerProcess, OutOfRangeKeyExitsWith2) {
  const std::string f = write_file("range.yaml", "failsafe_descent_rate: 9\n");
  expect_bad_input({"--config", f}, {f, "key 'failsafe_descent_rate'", "value '9'", "expected a number in"});
}

TEST_F(ControllerProcess, UnknownControllerNameExitsWith2) {
  const std::string f = write_file("name.yaml", "controller: lqr\n");
  expect_bad_input({"--config", f}, {f, "key 'controller'", "value 'lqr'"});
}

TEST_F(ControllerProcess, MissingGainsFileExitsWith2) {
  const std::string f = write_file("missing.yaml", "controller_file: no/such/gains.yaml\n");
  expect_bad_input({"--config", f}, {f, "key 'controller_file'", "value 'no/such/gains.yaml'"});
}

TEST_F(ControllerProcess, GainsOfAnotherLawExitWith2) {
  const std::string f = write_file("law.yaml", "controller: pid\ncontroller_file: config/controller/anti_swing.yaml\n");
  expect_bad_input({"--config", f}, {"anti_swing.yaml", "key 'type'", "value 'anti_swing'", "expected 'pid'"});
}

TEST_F(ControllerProcess, StateInWrenchOutRejectionsReportedAndSigtermStopsCleanly) {
  constexpr int kDomain = 111;
  antiswing::bus::FastDdsBus bus(kDomain, "controller_process_test");
  auto state_pub = bus.publisher(topics::kVehicleState);
  auto wrench_sub = bus.subscriber(topics::kControlWrench);
  auto status_sub = bus.subscriber(topics::kControlStatus);
  const std::string f = write_file("ok.yaml", "rate_hz: 200\nstate_timeout_s: 5.0\nlog_period_s: 0\n");
  ChildProcess node({CONTROLLER_BIN, "--config", f, "--domain", std::to_string(kDomain), "--log-level", "warn"});
  ASSERT_TRUE(node.wait_for_stdout("ready", 20s)) << node.stderr_text();
  ASSERT_TRUE(state_pub.wait_for_readers(1, 20s)) << node.stderr_text();
  ASSERT_TRUE(wrench_sub.wait_for_writers(1, 20s)) << node.stderr_text();

  // vehicle/state is best effort: publish fresh samples until a wrench computed from one returns.
  std::uint64_t first_ts = 0;
  bool got = false;
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (!got && std::chrono::steady_clock::now() < end) {
    const std::uint64_t ts = steady_now_ns();
    if (first_ts == 0) first_ts = ts;
    state_pub.publish(hover_state(ts));
    if (wrench_sub.wait_for_sample(20ms)) got = wrench_sub.latest().timestamp_sample() >= first_ts;
  }
  ASSERT_TRUE(got) << node.stderr_text();
  const auto& w = wrench_sub.latest();
  EXPECT_TRUE(std::isfinite(w.u1()));
  EXPECT_GT(w.u1(), 5.0) << "about the hover thrust";
  EXPECT_EQ(antiswing::bus::get_text(w.controller_id()), "anti_swing");

  // A NaN state: counted on control/status (more than before), no wrench carries its stamp.
  ASSERT_TRUE(status_sub.has_sample() || status_sub.wait_for_sample(10s));
  status_sub.poll();
  const std::uint32_t before = status_sub.latest().rejected_inputs();
  auto bad = hover_state(steady_now_ns());
  auto q = bad.q();
  q[0] = std::numeric_limits<double>::quiet_NaN();
  const std::uint64_t bad_ts = bad.timestamp_sample();
  bad.q(q);
  bool counted = false;
  const auto end2 = std::chrono::steady_clock::now() + 20s;
  while (!counted && std::chrono::steady_clock::now() < end2) {
    state_pub.publish(bad);  // the same sample again until one arrives (best effort)
    if (status_sub.wait_for_sample(20ms)) counted = status_sub.latest().rejected_inputs() > before;
    while (wrench_sub.poll() > 0) EXPECT_NE(wrench_sub.latest().timestamp_sample(), bad_ts);
  }
  EXPECT_TRUE(counted) << node.stderr_text();
  EXPECT_NE(node.stderr_text().find("NaN/inf"), std::string::npos) << node.stderr_text();

  node.terminate();
  EXPECT_EQ(node.wait_for_exit(10s), 0) << node.stderr_text();
}

}  // namespace
