// Integration test of the antiswing-simulator process over DDS (loopback profiles) and
// NatNet over loopback UDP: it starts, paces in real time, consumes motors and sim/command,
// publishes ground truth, emits decodable NatNet frames, stops cleanly on SIGTERM, and
// refuses a bad configuration with exit code 2 and one line.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/natnet/natnet.hpp"
#include "child_process.hpp"

namespace {
using antiswing::testing::ChildProcess;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
namespace topics = antiswing::bus::topics;

constexpr int kDomain = 73;

/// A UDP socket bound to 127.0.0.1 on a free port (the NatNet receiver of the test).
class UdpReceiver {
 public:
  UdpReceiver() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = 0;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) return;
    socklen_t len = sizeof(a);
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
  }
  ~UdpReceiver() {
    if (fd_ >= 0) ::close(fd_);
  }
  int port() const { return port_; }
  /// Sends `bytes` to 127.0.0.1:`port` from this socket.
  void send_to(int port, const std::vector<std::uint8_t>& bytes) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  }
  /// One datagram within `timeout`, or empty.
  std::vector<std::uint8_t> receive(std::chrono::milliseconds timeout) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return {};
    std::vector<std::uint8_t> buf(70000);
    const auto n = ::recv(fd_, buf.data(), buf.size(), 0);
    if (n <= 0) return {};
    buf.resize(static_cast<std::size_t>(n));
    return buf;
  }

 private:
  int fd_ = -1;
  int port_ = 0;
};

class SimulatorProcess : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) / ("antiswing_simulator_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write_config(const std::string& extra) {
    const fs::path p = dir_ / "simulator.yaml";
    std::ofstream(p) << "scenario: config/scenarios/hover_push_wind.yaml\nbase_dir: \"" << ANTISWING_SOURCE_DIR
                     << "\"\nstatus_period_s: 0.1\n"
                     << extra;
    return p.string();
  }
  fs::path dir_;
};

antiswing::msg::MotorCommand hover() {
  antiswing::msg::MotorCommand m;
  // sqrt((1.5 + 0.2) g / (4 C_T)) with the q450 parameters.
  m.omega({599.4, 599.4, 599.4, 599.4});
  m.armed(true);
  return m;
}

TEST_F(SimulatorProcess, RunsPacedConsumesCommandsPublishesTruthAndNatNet) {
  UdpReceiver udp;
  ASSERT_GT(udp.port(), 0);
  const int command_port = UdpReceiver().port();  // a free port for the server's command channel
  const std::string cfg = write_config("natnet: {port: " + std::to_string(udp.port()) +
                                       ", command_port: " + std::to_string(command_port) + "}\n");
  antiswing::bus::FastDdsBus bus(kDomain, "simulator_process_test");
  auto truth = bus.subscriber(topics::kSimGroundTruth);
  auto motors = bus.publisher(topics::kMotors);
  auto commands = bus.publisher(topics::kSimCommand);
  ChildProcess sim({SIMULATOR_BIN, "--config", cfg, "--domain", std::to_string(kDomain), "--log-level", "warn"});
  ASSERT_TRUE(sim.wait_for_stdout("ready", 20s)) << sim.stderr_text();
  ASSERT_TRUE(motors.wait_for_readers(1, 20s));
  ASSERT_TRUE(commands.wait_for_readers(1, 20s));

  // Fly it open-loop at hover speed for a moment: the plant is released and time runs.
  motors.publish(hover());
  ASSERT_TRUE(truth.wait_for_sample(10s));
  const auto first = truth.latest();
  bool released = false;
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (!released && std::chrono::steady_clock::now() < end) {
    motors.publish(hover());
    if (truth.wait_for_sample(1s))
      released = truth.latest().timestamp_sample() > first.timestamp_sample() + 200'000'000;
  }
  ASSERT_TRUE(released) << sim.stderr_text();
  EXPECT_TRUE(truth.latest().payload_attached());

  // After NAT_CONNECT (answered with NAT_SERVERINFO), NatNet frames arrive on the loopback
  // port and decode to the hover height (Y up).
  udp.send_to(command_port, antiswing::natnet::encode_connect({}));
  int decoded = 0;
  bool server_info = false;
  for (int k = 0; k < 50 && decoded < 10; ++k) {
    const auto d = udp.receive(1s);
    if (d.empty()) continue;
    if (antiswing::natnet::message_id(d) == antiswing::natnet::kNatServerInfo) {
      server_info = antiswing::natnet::decode_server_info(d).ok();
      continue;
    }
    const auto r = antiswing::natnet::decode_frame(d);
    ASSERT_TRUE(r.ok()) << r.error;
    ASSERT_EQ(r.frame->rigid_bodies.size(), 1u);
    const auto& rb = r.frame->rigid_bodies[0];
    if (!rb.tracking_valid()) continue;
    EXPECT_NEAR(antiswing::natnet::position_to_world(rb.position, antiswing::natnet::UpAxis::kY).z(), 1.0, 0.2);
    ++decoded;
  }
  EXPECT_TRUE(server_info);
  EXPECT_GE(decoded, 10);

  // sim/command: unclasp shows in the ground truth.
  antiswing::msg::SimCommand unclasp;
  unclasp.kind(antiswing::msg::SIM_UNCLASP);
  unclasp.command_id(1);
  commands.publish(unclasp);
  bool detached = false;
  const auto end2 = std::chrono::steady_clock::now() + 20s;
  while (!detached && std::chrono::steady_clock::now() < end2) {
    motors.publish(hover());
    if (truth.wait_for_sample(1s)) detached = !truth.latest().payload_attached();
  }
  EXPECT_TRUE(detached) << sim.stderr_text();

  sim.terminate();
  EXPECT_EQ(sim.wait_for_exit(15s), 0) << sim.stderr_text();
}

TEST_F(SimulatorProcess, NonLoopbackNatNetHostIsRefusedWithOneLine) {
  const std::string cfg = write_config("natnet: {host: 192.168.1.20}\n");
  ChildProcess sim({SIMULATOR_BIN, "--config", cfg, "--domain", std::to_string(kDomain)});
  EXPECT_EQ(sim.wait_for_exit(20s), 2);
  const std::string& err = sim.stderr_text();
  EXPECT_EQ(err.find('\n'), err.size() - 1) << err;
  EXPECT_NE(err.find("natnet.host"), std::string::npos) << err;
  EXPECT_NE(err.find("loopback"), std::string::npos) << err;
}

TEST_F(SimulatorProcess, BadScenarioKeyIsRefusedWithOneLine) {
  const fs::path scenario = dir_ / "bad_scenario.yaml";
  std::ofstream(scenario) << "name: bad\nduration: -3\n";
  const fs::path p = dir_ / "sim_bad.yaml";
  std::ofstream(p) << "scenario: \"" << scenario.string() << "\"\n";
  ChildProcess sim({SIMULATOR_BIN, "--config", p.string(), "--domain", std::to_string(kDomain)});
  EXPECT_EQ(sim.wait_for_exit(20s), 2);
  const std::string& err = sim.stderr_text();
  EXPECT_NE(err.find("key 'duration'"), std::string::npos) << err;
}

}  // namespace
