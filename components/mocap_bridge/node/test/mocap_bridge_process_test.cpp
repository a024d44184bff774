// The bridge process against the simulator process over loopback: command channel (connect,
// server info, model definitions with the body's name), data channel unicast and multicast,
// every NatNet version; the diagnoses (version mismatch, renamed body, missing server),
// garbage bytes and bad config files.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>

#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/bus/text.hpp"
#include "antiswing/bus/topics.hpp"
#include "antiswing/natnet/natnet.hpp"
#include "antiswing/udp/datagram_port.hpp"
#include "child_process.hpp"
#include "process_fixture.hpp"

namespace {

using namespace std::chrono_literals;
using antiswing::testing::ChildProcess;
namespace topics = antiswing::bus::topics;
namespace udp = antiswing::udp;

/// A free loopback UDP port (bound and released at once).
int free_port() {
  udp::UdpOptions o;
  o.bind_address = "127.0.0.1";
  return udp::UdpPort(o).local_endpoint().port;
}

/// Why multicast on loopback cannot be used here, or empty if it can.
std::string multicast_unavailable() {
  (void)std::system("ip link set lo multicast on 2>/dev/null");
  try {
    udp::UdpOptions rx;
    rx.bind_address = "239.255.42.99";
    rx.multicast_group = "239.255.42.99";
    rx.reuse_address = true;
    rx.port = static_cast<std::uint16_t>(free_port());
    udp::UdpPort r(rx);
    udp::UdpOptions txo;
    txo.bind_address = "127.0.0.1";
    udp::UdpPort tx(txo);
    const std::vector<std::uint8_t> probe{1, 2, 3};
    tx.send_to({0xEFFF2A63u, rx.port}, probe);
    const auto until = std::chrono::steady_clock::now() + 1s;
    while (std::chrono::steady_clock::now() < until) {
      if (r.receive()) return {};
    }
    return "a datagram sent to 239.255.42.99 on lo was not delivered (lo has no multicast here)";
  } catch (const std::exception& e) {
    return std::string("cannot join 239.255.42.99 on 127.0.0.1: ") + e.what();
  }
}

class BridgeProcess : public antiswing::testing::ProcessFixture {
 protected:
  struct Run {
    std::string transport = "unicast";
    std::string sim_version = "4.1";
    std::string bridge_version = "auto";
    std::string body = "quad";
    bool with_simulator = true;
  };

  void start(const Run& r, int domain) {
    data_port_ = free_port();
    command_port_ = free_port();
    if (r.with_simulator) {
      const std::string sim_cfg = write_file(
          "simulator.yaml", "scenario: config/scenarios/hover_push_wind.yaml\nbase_dir: \"" +
                                std::string(ANTISWING_REPO_DIR) + "\"\nnatnet: {port: " + std::to_string(data_port_) +
                                ", command_port: " + std::to_string(command_port_) + ", version: \"" + r.sim_version +
                                "\", transport: " + r.transport + ", rigid_body_name: quad, rigid_body_id: 3}\n");
      sim_ = std::make_unique<ChildProcess>(std::vector<std::string>{SIMULATOR_BIN, "--config", sim_cfg, "--domain",
                                                                     std::to_string(domain), "--log-level", "warn"});
      ASSERT_TRUE(sim_->wait_for_stdout("ready", 20s)) << sim_->stderr_text();
    }
    const std::string bridge_cfg =
        write_file("bridge.yaml", "command_port: " + std::to_string(command_port_) +
                                      "\ndata_port: " + std::to_string(data_port_) + "\ntransport: " + r.transport +
                                      "\nnatnet_version: \"" + r.bridge_version + "\"\nrigid_body_name: " + r.body +
                                      "\nconnect_timeout_s: 0.5\nframe_timeout_s: 0.5\nrequest_period_s: 0.2\n"
                                      "status_period_s: 0.2\n");
    bridge_ = std::make_unique<ChildProcess>(std::vector<std::string>{BRIDGE_BIN, "--config", bridge_cfg, "--domain",
                                                                      std::to_string(domain), "--log-level", "info"});
    ASSERT_TRUE(bridge_->wait_for_stdout("ready", 20s)) << bridge_->stderr_text();
  }

  /// Waits for a mocap/status in `state` whose diagnosis contains `needle`; returns the
  /// diagnosis (or fails).
  std::string wait_for_state(antiswing::bus::Subscriber<antiswing::msg::MocapStatus>& sub, std::uint8_t state,
                             const std::string& needle = "", std::chrono::seconds timeout = 10s) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    std::string last = "(no status)";
    while (std::chrono::steady_clock::now() < until) {
      if (!sub.wait_for_sample(500ms)) continue;
      const auto& s = sub.latest();
      last = std::to_string(s.state()) + ": " + std::string(antiswing::bus::get_text(s.diagnosis()));
      std::string diag(antiswing::bus::get_text(s.diagnosis()));
      if (s.state() == state && diag.find(needle) != std::string::npos) return diag;
    }
    ADD_FAILURE() << "state " << int(state) << " not reached; last " << last << "\n" << bridge_->stderr_text();
    return {};
  }

  void expect_poses(antiswing::bus::Subscriber<antiswing::msg::MocapPose>& poses) {
    int valid = 0;
    const auto until = std::chrono::steady_clock::now() + 10s;
    while (valid < 20 && std::chrono::steady_clock::now() < until) {
      if (!poses.wait_for_sample(500ms)) continue;
      const auto& p = poses.latest();
      EXPECT_EQ(p.rigid_body_id(), 3u);
      EXPECT_LE(p.timestamp_sample(), p.timestamp());
      if (!p.tracking_valid()) continue;  // a modelled dropout: flagged, position meaningless
      EXPECT_GT(p.p_WB()[2], 0.5);        // held on the stand at its start height (Z up in W)
      EXPECT_LT(p.p_WB()[2], 3.0);
      ++valid;
    }
    EXPECT_GE(valid, 20) << bridge_->stderr_text();
  }

  int data_port_ = 0;
  int command_port_ = 0;
  std::unique_ptr<ChildProcess> sim_, bridge_;
};

TEST_F(BridgeProcess, UnicastAgainstTheSimulatorInEveryVersion) {
  int domain = 181;
  for (const char* v : {"3.0", "3.1", "4.0", "4.1"}) {
    SCOPED_TRACE(v);
    antiswing::bus::FastDdsBus bus(domain, "bridge_process_test");
    auto poses = bus.subscriber(topics::kMocapPose);
    auto status = bus.subscriber(topics::kMocapStatus);
    Run r;
    r.sim_version = v;
    start(r, domain);
    const std::string diag = wait_for_state(status, antiswing::msg::MOCAP_STREAMING);
    EXPECT_NE(diag.find(std::string("NatNet ") + v), std::string::npos) << diag;
    expect_poses(poses);
    EXPECT_TRUE(bridge_->wait_for_stderr("antiswing-simulator", 1s)) << bridge_->stderr_text();
    bridge_->terminate();
    sim_->terminate();
    ++domain;
  }
}

TEST_F(BridgeProcess, MulticastOnLoopbackAgainstTheSimulator) {
  const std::string why = multicast_unavailable();
  if (!why.empty()) GTEST_SKIP() << "multicast cannot run here: " << why;
  antiswing::bus::FastDdsBus bus(186, "bridge_process_test");
  auto poses = bus.subscriber(topics::kMocapPose);
  auto status = bus.subscriber(topics::kMocapStatus);
  Run r;
  r.transport = "multicast";
  start(r, 186);
  wait_for_state(status, antiswing::msg::MOCAP_STREAMING);
  expect_poses(poses);
}

TEST_F(BridgeProcess, VersionMismatchAndRenamedBodyAreDiagnosed) {
  {
    antiswing::bus::FastDdsBus bus(187, "bridge_process_test");
    auto status = bus.subscriber(topics::kMocapStatus);
    Run r;
    r.bridge_version = "3.1";  // forced, while the simulator speaks 4.1
    start(r, 187);
    const std::string d = wait_for_state(status, antiswing::msg::MOCAP_DECODE_ERRORS);
    EXPECT_NE(d.find("version mismatch"), std::string::npos) << d;
    EXPECT_TRUE(bridge_->wait_for_stderr("DECODE_ERRORS", 2s)) << bridge_->stderr_text();
    bridge_->terminate();
    sim_->terminate();
  }
  antiswing::bus::FastDdsBus bus(188, "bridge_process_test");
  auto status = bus.subscriber(topics::kMocapStatus);
  Run r;
  r.body = "vehicle";
  start(r, 188);
  // First "waiting for the model definitions" (frames come before the answer), then:
  const std::string d = wait_for_state(status, antiswing::msg::MOCAP_NO_BODY, "no rigid body named 'vehicle'");
  EXPECT_NE(d.find("'quad'"), std::string::npos) << d;
}

TEST_F(BridgeProcess, MissingServerAndGarbageBytesAreReportedWithoutACrash) {
  antiswing::bus::FastDdsBus bus(189, "bridge_process_test");
  auto status = bus.subscriber(topics::kMocapStatus);
  auto poses = bus.subscriber(topics::kMocapPose);
  Run r;
  r.with_simulator = false;
  r.bridge_version = "4.1";
  start(r, 189);
  const std::string d = wait_for_state(status, antiswing::msg::MOCAP_NO_SERVER);
  EXPECT_NE(d.find("server_address"), std::string::npos) << d;
  udp::UdpOptions o;
  o.bind_address = "127.0.0.1";
  udp::UdpPort tx(o);
  std::vector<std::uint8_t> junk(300);
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<std::uint8_t>(i * 37 + 11);
  junk[0] = 7;
  junk[1] = 0;
  for (int i = 0; i < 50; ++i) tx.send_to({0x7F000001u, static_cast<std::uint16_t>(data_port_)}, junk);
  const std::string e = wait_for_state(status, antiswing::msg::MOCAP_DECODE_ERRORS);
  EXPECT_GT(status.latest().decode_errors(), 0u) << e;
  EXPECT_TRUE(bridge_->running());
  EXPECT_FALSE(poses.poll() > 0);
  bridge_->terminate();
  EXPECT_EQ(bridge_->wait_for_exit(10s), 0) << bridge_->stderr_text();
}

TEST_F(BridgeProcess, BadConfigExitsTwoWithOneLine) {
  expect_bad_input(BRIDGE_BIN, {"--config", write_file("a.yaml", "transport: tcp\n")}, {"transport", "tcp"});
  expect_bad_input(BRIDGE_BIN, {"--config", write_file("b.yaml", "server_address: motive.local\n")},
                   {"server_address", "motive.local"});
  expect_bad_input(BRIDGE_BIN, {"--config", write_file("c.yaml", "data_port: 70000\n")}, {"data_port", "70000"});
  expect_bad_input(BRIDGE_BIN, {"--config", write_file("d.yaml", "natnet_version: \"2.9\"\n")},
                   {"natnet_version", "2.9"});
}

}  // namespace
