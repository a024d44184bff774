#include "antiswing/mocap_bridge/bridge_core.hpp"

#include <gtest/gtest.h>

namespace antiswing::mocap {
namespace {

namespace nn = antiswing::natnet;
constexpr std::int64_t kMs = 1'000'000;

nn::ServerInfo server(bool multicast = false) {
  nn::ServerInfo s;
  s.natnet_version = {4, 1, 0, 0};
  s.clock_frequency_hz = 1'000'000'000;
  s.multicast = multicast;
  return s;
}

nn::ModelDefinitions models() {
  nn::ModelDefinitions m;
  m.rigid_bodies = {{"payload", 2, -1, {}, {}}, {"quad", 7, -1, {}, {}}};
  return m;
}

std::vector<std::uint8_t> frame(std::int32_t number, std::int32_t body_id, bool tracked = true,
                                nn::Version v = nn::kV41) {
  nn::FrameOfData f;
  f.frame_number = number;
  nn::RigidBody rb;
  rb.id = body_id;
  rb.position = {0.5f, 1.5f, 2.0f};  // Motive Y up: x_W = 2.0, y_W = 0.5, z_W = 1.5
  rb.params = tracked ? nn::kRigidBodyTrackingValid : 0;
  f.rigid_bodies = {rb};
  f.camera_mid_exposure_ticks = 1'000'000'000;
  f.transmit_ticks = 1'004'000'000;  // 4 ms after exposure
  return nn::encode_frame(f, v);
}

CoreConfig by_id(std::int32_t id) {
  CoreConfig c;
  c.body_id = id;
  return c;
}

CoreConfig by_name() {
  CoreConfig c;
  c.body_name = "quad";
  return c;
}

TEST(BridgeCore, BodyByNameFromModelDefinitionsConvertedToWorldAndStampedAtExposure) {
  BridgeCore core(by_name());
  core.start(0);
  EXPECT_TRUE(core.want_model_definitions());
  core.on_server_info(server(), 1 * kMs);
  EXPECT_FALSE(core.on_data(frame(1, 7), false, 2 * kMs).has_value());  // not resolved yet
  EXPECT_EQ(core.counters().body_missing, 1u);
  core.update(3 * kMs);
  EXPECT_EQ(core.state(), State::kNoBody);
  EXPECT_NE(core.diagnosis().find("waiting for the model definitions"), std::string::npos) << core.diagnosis();
  core.on_model_definitions(models(), 4 * kMs);
  EXPECT_EQ(core.body_id(), 7);
  const auto p = core.on_data(frame(2, 7), false, 100 * kMs);
  ASSERT_TRUE(p.has_value());
  EXPECT_TRUE(p->tracking_valid);
  EXPECT_NEAR(p->p_WB.x(), 2.0, 1e-6);
  EXPECT_NEAR(p->p_WB.y(), 0.5, 1e-6);
  EXPECT_NEAR(p->p_WB.z(), 1.5, 1e-6);
  EXPECT_NEAR(p->latency_s, 0.004, 1e-9);
  EXPECT_EQ(p->t_sample_ns, 96 * kMs);
  core.update(101 * kMs);
  EXPECT_EQ(core.state(), State::kStreaming);
}

TEST(BridgeCore, RenamedBodyAndBodyNotStreamedAreDiagnosed) {
  CoreConfig c = by_name();
  c.body_name = "vehicle";
  BridgeCore core(c);
  core.start(0);
  core.on_server_info(server(), 0);
  core.on_model_definitions(models(), 0);
  core.on_data(frame(1, 7), false, kMs);
  core.update(2 * kMs);
  EXPECT_EQ(core.state(), State::kNoBody);
  EXPECT_NE(core.diagnosis().find("no rigid body named 'vehicle'"), std::string::npos) << core.diagnosis();
  EXPECT_NE(core.diagnosis().find("'quad'"), std::string::npos) << core.diagnosis();

  BridgeCore other(by_name());
  other.start(0);
  other.on_server_info(server(), 0);
  other.on_model_definitions(models(), 0);
  other.on_data(frame(1, 2), false, kMs);  // only the payload is streamed
  other.update(2 * kMs);
  EXPECT_EQ(other.state(), State::kNoBody);
  EXPECT_NE(other.diagnosis().find("defined but not streamed"), std::string::npos) << other.diagnosis();
}

TEST(BridgeCore, OutOfOrderDroppedGapsCountedStaleDetectedAndRestartAccepted) {
  CoreConfig c;
  c.body_id = 7;
  BridgeCore core(c);
  core.start(0);
  core.on_server_info(server(), 0);
  EXPECT_TRUE(core.on_data(frame(10, 7), false, 10 * kMs).has_value());
  EXPECT_FALSE(core.on_data(frame(10, 7), false, 11 * kMs).has_value());
  EXPECT_FALSE(core.on_data(frame(9, 7), false, 12 * kMs).has_value());
  EXPECT_EQ(core.counters().out_of_order, 2u);
  EXPECT_TRUE(core.on_data(frame(14, 7), false, 13 * kMs).has_value());
  EXPECT_EQ(core.counters().frames_missed, 3u);
  EXPECT_TRUE(core.update(14 * kMs));
  EXPECT_EQ(core.state(), State::kStreaming);
  EXPECT_TRUE(core.update(500 * kMs));
  EXPECT_EQ(core.state(), State::kStale);
  EXPECT_EQ(core.counters().stale_episodes, 1u);
  EXPECT_TRUE(core.on_data(frame(1, 7), false, 600 * kMs).has_value());  // server restarted
  core.update(601 * kMs);
  EXPECT_EQ(core.state(), State::kStreaming);
}

TEST(BridgeCore, UntrackedBodyIsFlaggedNotDropped) {
  BridgeCore core(by_id(7));
  core.start(0);
  core.on_server_info(server(), 0);
  const auto p = core.on_data(frame(1, 7, false), false, kMs);
  ASSERT_TRUE(p.has_value());
  EXPECT_FALSE(p->tracking_valid);
  core.update(2 * kMs);
  EXPECT_EQ(core.state(), State::kTrackingLost);  // never tracked yet
  ASSERT_TRUE(core.on_data(frame(2, 7), false, 3 * kMs).has_value());
  ASSERT_TRUE(core.on_data(frame(3, 7, false), false, 4 * kMs).has_value());
  core.update(5 * kMs);
  EXPECT_EQ(core.state(), State::kStreaming);  // one occluded frame: counted, flagged, still streaming
  EXPECT_EQ(core.counters().untracked, 2u);
  ASSERT_TRUE(core.on_data(frame(4, 7, false), false, 200 * kMs).has_value());
  core.update(201 * kMs);
  EXPECT_EQ(core.state(), State::kTrackingLost);  // untracked for longer than stale_timeout_s
}

TEST(BridgeCore, GarbageAndVersionMismatchAreDecodeErrorsWithTheLikelyCause) {
  BridgeCore core(by_id(7));
  core.start(0);
  core.on_server_info(server(), 0);  // says 4.1
  const std::vector<std::uint8_t> garbage{7, 0, 200, 0, 1, 2, 3};
  EXPECT_FALSE(core.on_data(garbage, false, kMs).has_value());
  EXPECT_FALSE(core.on_data(frame(1, 7, true, nn::kV31), false, 2 * kMs).has_value());  // 3.1 bytes
  EXPECT_FALSE(core.on_data(frame(2, 7), true, 3 * kMs).has_value());                   // truncated by the port
  EXPECT_EQ(core.counters().decode_errors, 3u);
  core.update(4 * kMs);
  EXPECT_EQ(core.state(), State::kDecodeErrors);
  EXPECT_NE(core.diagnosis().find("version mismatch"), std::string::npos) << core.diagnosis();
}

TEST(BridgeCore, NoServerThenNoFramesWithTransportMismatch) {
  CoreConfig c;
  c.multicast = false;
  c.connect_timeout_s = 1.0;
  c.frame_timeout_s = 1.0;
  BridgeCore core(c);
  core.start(0);
  core.update(500 * kMs);
  EXPECT_EQ(core.state(), State::kConnecting);
  core.update(1500 * kMs);
  EXPECT_EQ(core.state(), State::kNoServer);
  EXPECT_NE(core.diagnosis().find("server_address"), std::string::npos);
  core.on_server_info(server(true), 1600 * kMs);
  core.update(1700 * kMs);
  EXPECT_EQ(core.state(), State::kConnecting);
  core.update(2700 * kMs);
  EXPECT_EQ(core.state(), State::kNoFrames);
  EXPECT_NE(core.diagnosis().find("unicast/multicast mismatch"), std::string::npos) << core.diagnosis();

  CoreConfig m = c;
  m.multicast = true;
  m.multicast_group = "239.255.42.98";
  BridgeCore wrong_group(m);
  wrong_group.start(0);
  wrong_group.on_server_info(server(true), 0);
  wrong_group.update(2000 * kMs);
  EXPECT_NE(wrong_group.diagnosis().find("wrong multicast group"), std::string::npos) << wrong_group.diagnosis();
}

TEST(BridgeCore, NonFiniteOrNonUnitPosesAreRejected) {
  BridgeCore core(by_id(7));
  core.start(0);
  core.on_server_info(server(), 0);
  nn::FrameOfData f;
  f.frame_number = 1;
  nn::RigidBody rb;
  rb.id = 7;
  rb.position = {std::nanf(""), 0, 0};
  f.rigid_bodies = {rb};
  EXPECT_FALSE(core.on_data(nn::encode_frame(f, nn::kV41), false, kMs).has_value());
  f.frame_number = 2;
  f.rigid_bodies[0].position = {0, 0, 0};
  f.rigid_bodies[0].orientation = {0, 0, 0, 3.0f};
  EXPECT_FALSE(core.on_data(nn::encode_frame(f, nn::kV41), false, 2 * kMs).has_value());
  EXPECT_EQ(core.counters().rejected, 2u);
}

}  // namespace
}  // namespace antiswing::mocap
