// Process-level tests of the common runtime through the smallest node, antiswing-heartbeat:
// bad input of every kind -> exit code 2 and one line naming file, key, value, expectation;
// SIGTERM -> clean exit 0; the component/status heartbeat arrives over DDS.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "antiswing/bus/fastdds_bus.hpp"
#include "child_process.hpp"
#include "process_fixture.hpp"

namespace {
using antiswing::testing::ChildProcess;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

class RuntimeProcess : public antiswing::testing::ProcessFixture {
 protected:
  static void expect_bad_input(const std::vector<std::string>& args, const std::vector<std::string>& parts) {
    ProcessFixture::expect_bad_input(HEARTBEAT_BIN, args, parts);
  }
};

TEST_F(RuntimeProcess, MissingFile) {
  const std::string f = (dir_ / "absent.yaml").string();
  expect_bad_input({"--config", f}, {f, "key '<file>'", "value '" + f + "'", "expected a readable YAML file"});
}

TEST_F(RuntimeProcess, YamlSyntaxError) {
  const std::string f = write_file("syntax.yaml", "rate_hz: [1, 2\nname: x\n");
  expect_bad_input({"--config", f}, {f, "value 'line", "expected valid YAML"});
}

TEST_F(RuntimeProcess, UnknownKey) {
  const std::string f = write_file("unknown.yaml", "rate_hz: 10\nrate_hzz: 3\n");
  expect_bad_input({"--config", f}, {f, "key 'rate_hzz'", "value '3'", "expected a known key", "rate_hz"});
}

TEST_F(RuntimeProcess, WrongType) {
  const std::string f = write_file("type.yaml", "rate_hz: fast\n");
  expect_bad_input({"--config", f}, {f, "key 'rate_hz'", "value 'fast'", "expected a number"});
}

TEST_F(RuntimeProcess, OutOfRange) {
  const std::string f = write_file("range.yaml", "status_period_s: 0.001\n");
  expect_bad_input({"--config", f}, {f, "key 'status_period_s'", "value '0.001'", "expected a number in [0.01, 60] s"});
}

TEST_F(RuntimeProcess, BadCommandLine) {
  expect_bad_input({"--domain", "999"}, {"--domain", "999"});
  expect_bad_input({"--log-level", "loud"}, {"--log-level", "loud"});
  expect_bad_input({"--no-such-flag"}, {"--no-such-flag"});
}

TEST_F(RuntimeProcess, SigtermStopsTheNodeCleanlyAndItsHeartbeatArrives) {
  constexpr int kDomain = 60;
  antiswing::bus::FastDdsBus bus(kDomain, "runtime_process_test");
  auto status = bus.subscriber(antiswing::bus::topics::kComponentStatus);
  const std::string f = write_file("ok.yaml", "name: probe\nrate_hz: 100\nstatus_period_s: 0.05\n");
  ChildProcess node({HEARTBEAT_BIN, "--config", f, "--domain", std::to_string(kDomain), "--log-level", "warn"});
  ASSERT_TRUE(node.wait_for_stdout("ready", 20s)) << node.stderr_text();
  // Heartbeats of the node (not only the transient-local first one): wait for a later one.
  bool got_running = false;
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (!got_running && std::chrono::steady_clock::now() < end) {
    if (status.wait_for_sample(1s)) {
      const auto& s = status.latest();
      got_running = antiswing::bus::get_text(s.name()) == "probe" && s.iterations() > 1 &&
                    s.health() == antiswing::msg::HEALTH_OK;
    }
  }
  ASSERT_TRUE(got_running) << node.stderr_text();
  EXPECT_EQ(status.latest().rate_hz(), 100.0);
  node.terminate();
  EXPECT_EQ(node.wait_for_exit(10s), 0) << node.stderr_text();
  // The last heartbeat says it stopped.
  bool got_stopping = status.latest().health() == antiswing::msg::HEALTH_STOPPING;
  const auto end2 = std::chrono::steady_clock::now() + 10s;
  while (!got_stopping && std::chrono::steady_clock::now() < end2) {
    if (status.wait_for_sample(1s)) got_stopping = status.latest().health() == antiswing::msg::HEALTH_STOPPING;
  }
  EXPECT_TRUE(got_stopping);
}

}  // namespace
