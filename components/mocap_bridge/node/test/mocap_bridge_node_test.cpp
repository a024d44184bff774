// The bridge node on the FakeBus with in-memory datagram ports and a scripted NatNet server
// built from the codec (the simulator's server is exercised by the process test).
#include "antiswing/mocap_bridge_node/mocap_bridge_node.hpp"

#include <gtest/gtest.h>

#include "antiswing/bus/fake_bus.hpp"
#include "antiswing/bus/text.hpp"
#include "antiswing/bus/topics.hpp"

namespace antiswing::mocap_bridge_node {
namespace {

namespace nn = antiswing::natnet;
constexpr std::uint32_t kLo = 0x7F000001u;
constexpr std::int64_t kMs = 1'000'000;

class BridgeNodeTest : public ::testing::Test {
 protected:
  void make(const MocapBridgeConfig& cfg) {
    cfg_ = cfg;
    command_ = net_.open({kLo, 0});
    data_ = net_.open({kLo, static_cast<std::uint16_t>(cfg.data_port)});
    node_ = std::make_unique<MocapBridgeNode>(bus_, cfg_, *command_, *data_);
  }
  /// The scripted server: answers connect and model-definition requests.
  void serve(nn::Version v, bool answer = true) {
    while (auto d = server_->receive()) {
      ++requests_[nn::message_id(d->bytes).value_or(999)];
      if (!answer) continue;
      if (nn::message_id(d->bytes) == nn::kNatConnect) {
        nn::ServerInfo s;
        s.natnet_version = {v.major, v.minor, 0, 0};
        s.clock_frequency_hz = 1'000'000'000;
        s.multicast = false;
        server_->send_to(d->from, nn::encode_server_info(s));
      } else if (nn::message_id(d->bytes) == nn::kNatRequestModelDef) {
        nn::ModelDefinitions m;
        m.rigid_bodies = {{"payload", 2, -1, {}, {}}, {"quad", 5, -1, {}, {}}};
        server_->send_to(d->from, nn::encode_model_definitions(m, v));
      }
    }
  }
  void send_frame(std::int32_t n, nn::Version v, std::int32_t id = 5) {
    nn::FrameOfData f;
    f.frame_number = n;
    nn::RigidBody rb;
    rb.id = id;
    rb.position = {0.0f, 1.0f, 0.0f};  // Y up: 1 m above the floor
    f.rigid_bodies = {rb};
    f.camera_mid_exposure_ticks = 100'000'000;
    f.transmit_ticks = 103'000'000;
    server_->send_to({kLo, static_cast<std::uint16_t>(cfg_.data_port)}, nn::encode_frame(f, v));
  }

  bus::FakeBus bus_;
  udp::MemoryNetwork net_;
  std::unique_ptr<udp::DatagramPort> server_ = net_.open({kLo, 1510});
  std::unique_ptr<udp::DatagramPort> command_, data_;
  std::unique_ptr<MocapBridgeNode> node_;
  MocapBridgeConfig cfg_;
  std::map<std::uint16_t, int> requests_;
};

TEST_F(BridgeNodeTest, ConnectsResolvesTheBodyByNameAndPublishesPosesInEveryVersion) {
  for (const nn::Version v : nn::kSupportedVersions) {
    SCOPED_TRACE(v.str());
    bus_.clear_history();
    make(MocapBridgeConfig{});
    std::int64_t t = 0;
    for (int i = 0; i < 5; ++i, t += 2 * kMs) {
      node_->step(t);
      serve(v);
    }
    EXPECT_EQ(requests_[nn::kNatConnect], 1);
    EXPECT_GE(requests_[nn::kNatRequestModelDef], 1);
    EXPECT_GE(requests_[nn::kNatKeepAlive], 1);
    ASSERT_EQ(node_->core().body_id(), 5);
    for (int n = 1; n <= 3; ++n, t += 8 * kMs) {
      send_frame(n, v);
      send_frame(n, v, 2);  // another body in its own frame: not ours (and out of order)
      node_->step(t);
    }
    const auto poses = bus_.published(bus::topics::kMocapPose);
    ASSERT_EQ(poses.size(), 3u);
    EXPECT_NEAR(poses.back().p_WB()[2], 1.0, 1e-6);
    EXPECT_EQ(poses.back().rigid_body_id(), 5u);
    EXPECT_EQ(poses.back().timestamp() - poses.back().timestamp_sample(), 3'000'000u);
    const auto st = bus_.last_published(bus::topics::kMocapStatus);
    ASSERT_TRUE(st.has_value());
    EXPECT_EQ(st->state(), msg::MOCAP_STREAMING) << bus::get_text(st->diagnosis());
    EXPECT_EQ(st->natnet_major(), v.major);
    EXPECT_EQ(st->natnet_minor(), v.minor);
    requests_.clear();
    node_.reset();
    command_.reset();
    data_.reset();
  }
}

/// A data port that stamps every datagram it passes on with a scripted arrival time, as a
/// UdpPort does with the kernel's receive stamp.
class ArrivalStampedPort final : public udp::DatagramPort {
 public:
  explicit ArrivalStampedPort(udp::DatagramPort& inner) : inner_(inner) {}
  std::optional<udp::Datagram> receive() override {
    auto d = inner_.receive();
    if (d) d->received_ns = arrival_ns;
    return d;
  }
  bool send_to(const udp::Endpoint& to, std::span<const std::uint8_t> bytes) override {
    return inner_.send_to(to, bytes);
  }
  udp::Endpoint local_endpoint() const override { return inner_.local_endpoint(); }
  std::optional<std::int64_t> arrival_ns;

 private:
  udp::DatagramPort& inner_;
};

// The sample time is the frame's arrival minus the server's latency, not the poll's time
// minus it: a frame that waited 4 ms in the socket buffer for the node's next tick is 4 ms
// older than the tick says. An arrival stamp after the tick (a clock-conversion error) is
// taken as the tick.
TEST_F(BridgeNodeTest, TheSampleTimeIsTheFramesArrivalNotThePollMinusTheServersLatency) {
  const nn::Version v{3, 1};
  cfg_ = MocapBridgeConfig{};
  command_ = net_.open({kLo, 0});
  data_ = net_.open({kLo, static_cast<std::uint16_t>(cfg_.data_port)});
  ArrivalStampedPort stamped(*data_);
  node_ = std::make_unique<MocapBridgeNode>(bus_, cfg_, *command_, stamped);
  std::int64_t t = 0;
  for (int i = 0; i < 5; ++i, t += 2 * kMs) {
    node_->step(t);
    serve(v);
  }
  ASSERT_EQ(node_->core().body_id(), 5);
  send_frame(1, v);  // the server's latency: 3 ms
  stamped.arrival_ns = t - 4 * kMs;
  node_->step(t);
  auto pose = bus_.last_published(bus::topics::kMocapPose);
  ASSERT_TRUE(pose.has_value());
  EXPECT_EQ(pose->timestamp(), static_cast<std::uint64_t>(t));
  EXPECT_EQ(pose->timestamp_sample(), static_cast<std::uint64_t>(t - 7 * kMs));
  t += 8 * kMs;
  send_frame(2, v);
  stamped.arrival_ns = t + 1 * kMs;
  node_->step(t);
  pose = bus_.last_published(bus::topics::kMocapPose);
  ASSERT_TRUE(pose.has_value());
  EXPECT_EQ(pose->timestamp_sample(), static_cast<std::uint64_t>(t - 3 * kMs));
}

TEST_F(BridgeNodeTest, SilentServerIsReportedOnStatusWithTheLikelyCause) {
  MocapBridgeConfig c;
  c.connect_timeout_s = 0.05;
  make(c);
  for (std::int64_t t = 0; t <= 100 * kMs; t += 10 * kMs) {
    node_->step(t);
    serve(nn::kV41, false);
  }
  const auto st = bus_.last_published(bus::topics::kMocapStatus);
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->state(), msg::MOCAP_NO_SERVER);
  EXPECT_NE(std::string(bus::get_text(st->diagnosis())).find("server_address"), std::string::npos);
  EXPECT_TRUE(bus_.published(bus::topics::kMocapPose).empty());
}

TEST_F(BridgeNodeTest, GarbageOnTheDataPortIsCountedAndNothingIsPublished) {
  make(MocapBridgeConfig{});
  std::int64_t t = 0;
  for (int i = 0; i < 3; ++i, t += 2 * kMs) {
    node_->step(t);
    serve(nn::kV41);
  }
  const std::vector<std::uint8_t> junk{7, 0, 50, 0, 0xFF, 0xFF, 0xFF, 0xFF};
  for (int i = 0; i < 5; ++i) server_->send_to({kLo, 1511}, junk);
  server_->send_to({kLo, 1511}, std::vector<std::uint8_t>(70000, 1));
  node_->step(t + 10 * kMs);
  EXPECT_EQ(node_->core().counters().decode_errors, 6u);
  EXPECT_TRUE(bus_.published(bus::topics::kMocapPose).empty());
}

TEST(BridgeConfig, AddressesAreChecked) {
  MocapBridgeConfig c;
  EXPECT_NO_THROW(check_addresses(c, "f"));
  c.local_address = "0.0.0.0";
  EXPECT_THROW(check_addresses(c, "f"), config::ConfigError);
  c = {};
  c.multicast_group = "10.0.0.1";
  EXPECT_THROW(check_addresses(c, "f"), config::ConfigError);
  c = {};
  c.server_address = "motive.local";
  try {
    check_addresses(c, "f.yaml");
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).find("f.yaml: key 'server_address': value 'motive.local'"), 0u) << e.what();
  }
}

}  // namespace
}  // namespace antiswing::mocap_bridge_node
