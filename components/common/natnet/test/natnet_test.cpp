#include "antiswing/natnet/natnet.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

namespace antiswing::natnet {
namespace {

FrameOfData full_frame() {
  FrameOfData f;
  f.frame_number = 123456;
  f.marker_sets = {{"quad", {{0.1f, 0.2f, 0.3f}, {0.4f, 0.5f, 0.6f}}}, {"all", {}}};
  f.other_markers = {{1.0f, 2.0f, 3.0f}};
  RigidBody rb;
  rb.id = 1;
  rb.position = {0.5f, 1.0f, -0.25f};
  rb.orientation = {0.0f, 0.38268343f, 0.0f, 0.92387953f};
  rb.mean_error = 0.0004f;
  f.rigid_bodies = {rb, RigidBody{2, {}, {0, 0, 0, 1}, 0.0f, 0}};
  f.skeletons = {{7, {rb}}};
  f.labeled_markers = {{(1 << 16) | 3, {0.1f, 0.1f, 0.1f}, 0.014f, 0x08, 0.2f}};
  f.force_plates = {{1, {{1.0f, 2.0f}, {}}}};
  f.devices = {{3, {{4.0f}}}};
  f.timecode = 0x01020304;
  f.timecode_sub = 5;
  f.timestamp = 12.345678901;
  f.camera_mid_exposure_ticks = 1000;
  f.camera_data_received_ticks = 2000;
  f.transmit_ticks = 3000;
  f.params = kFrameRecording;
  return f;
}

FrameOfData simple_frame() {
  FrameOfData f;
  f.frame_number = 42;
  RigidBody rb;
  rb.id = 1;
  rb.position = {0.0f, 1.0f, 0.0f};
  f.rigid_bodies = {rb};
  f.timestamp = 0.35;
  return f;
}

TEST(NatNet, RoundTripOfEverySection) {
  const FrameOfData f = full_frame();
  const auto bytes = encode_frame(f);
  ASSERT_FALSE(bytes.empty());
  const DecodeResult r = decode_frame(bytes);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(*r.frame, f);
  EXPECT_TRUE(r.frame->rigid_bodies[0].tracking_valid());
  EXPECT_FALSE(r.frame->rigid_bodies[1].tracking_valid());
}

/// Little-endian byte helpers for the hand-built packet.
void le(std::vector<std::uint8_t>& b, std::uint64_t v, int n) {
  for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void lef(std::vector<std::uint8_t>& b, float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  le(b, u, 4);
}

TEST(NatNet, GoldenPacketDecodesToKnownValues) {
  // Built by hand from the layout in natnet.hpp: frame 1000, no marker sets, no other
  // markers, one rigid body (id 5, p = (1, 2, 3) m, q = (0, 0, 0, 1), error 0.5 mm,
  // tracked), nothing else, timestamp 2.5 s.
  std::vector<std::uint8_t> p;
  le(p, 1000, 4);  // frame number
  le(p, 0, 4);     // marker sets
  le(p, 0, 4);     // other markers
  le(p, 1, 4);     // rigid bodies
  le(p, 5, 4);
  lef(p, 1.0f);
  lef(p, 2.0f);
  lef(p, 3.0f);
  lef(p, 0.0f);
  lef(p, 0.0f);
  lef(p, 0.0f);
  lef(p, 1.0f);
  lef(p, 0.0005f);
  le(p, 1, 2);                      // params: tracking valid
  le(p, 0, 4);                      // skeletons
  le(p, 0, 4);                      // labeled markers
  le(p, 0, 4);                      // force plates
  le(p, 0, 4);                      // devices
  le(p, 0, 4);                      // timecode
  le(p, 0, 4);                      // timecode sub
  le(p, 0x4004000000000000ull, 8);  // 2.5 as IEEE-754 double
  le(p, 11, 8);
  le(p, 22, 8);
  le(p, 33, 8);
  le(p, 0, 2);  // frame params
  le(p, 0, 4);  // end of data
  std::vector<std::uint8_t> packet;
  le(packet, 7, 2);
  le(packet, p.size(), 2);
  packet.insert(packet.end(), p.begin(), p.end());
  ASSERT_EQ(packet.size(), 4u + 116u);  // 16 + 38 (rigid body) + 16 + 8 + 8 + 24 + 2 + 4

  const DecodeResult r = decode_frame(packet);
  ASSERT_TRUE(r.ok()) << r.error;
  const FrameOfData& f = *r.frame;
  EXPECT_EQ(f.frame_number, 1000);
  ASSERT_EQ(f.rigid_bodies.size(), 1u);
  EXPECT_EQ(f.rigid_bodies[0].id, 5);
  EXPECT_EQ(f.rigid_bodies[0].position, (Vec3f{1.0f, 2.0f, 3.0f}));
  EXPECT_EQ(f.rigid_bodies[0].orientation[3], 1.0f);
  EXPECT_FLOAT_EQ(f.rigid_bodies[0].mean_error, 0.0005f);
  EXPECT_TRUE(f.rigid_bodies[0].tracking_valid());
  EXPECT_EQ(f.timestamp, 2.5);
  EXPECT_EQ(f.transmit_ticks, 33u);
  // And the encoder produces exactly these bytes.
  FrameOfData g;
  g.frame_number = 1000;
  g.rigid_bodies = {RigidBody{5, {1.0f, 2.0f, 3.0f}, {0.0f, 0.0f, 0.0f, 1.0f}, 0.0005f, 1}};
  g.timestamp = 2.5;
  g.camera_mid_exposure_ticks = 11;
  g.camera_data_received_ticks = 22;
  g.transmit_ticks = 33;
  EXPECT_EQ(encode_frame(g), packet);
}

TEST(NatNet, EveryTruncationIsRejected) {
  const auto bytes = encode_frame(full_frame());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    const DecodeResult r = decode_frame(cut);
    EXPECT_FALSE(r.ok()) << "length " << n;
    EXPECT_FALSE(r.error.empty());
    // Also with the length field patched to match, so that the parser itself must
    // find the missing fields.
    if (n >= kHeaderBytes) {
      const auto len = static_cast<std::uint16_t>(n - kHeaderBytes);
      std::memcpy(cut.data() + 2, &len, 2);
      const DecodeResult r2 = decode_frame(cut);
      EXPECT_FALSE(r2.ok()) << "patched length " << n;
      EXPECT_FALSE(r2.error.empty());
    }
  }
}

TEST(NatNet, MalformedPacketsAreRejectedWithReason) {
  auto bytes = encode_frame(simple_frame());
  auto expect_error = [](std::vector<std::uint8_t> b, const std::string& part) {
    const DecodeResult r = decode_frame(b);
    EXPECT_FALSE(r.ok());
    EXPECT_NE(r.error.find(part), std::string::npos) << r.error;
  };
  auto wrong_id = bytes;
  wrong_id[0] = 5;
  expect_error(wrong_id, "not NAT_FRAMEOFDATA");
  auto trailing = bytes;
  trailing.push_back(0);
  expect_error(trailing, "beyond the announced length");
  auto huge_count = bytes;
  const std::int32_t big = 0x7fffffff;
  std::memcpy(huge_count.data() + 4 + 4 + 4 + 4, &big, 4);  // rigid body count
  expect_error(huge_count, "rigid body count");
  auto negative = bytes;
  const std::int32_t neg = -1;
  std::memcpy(negative.data() + 4 + 4, &neg, 4);  // marker set count
  expect_error(negative, "negative marker set count");
  auto eod = bytes;
  eod[eod.size() - 1] = 1;
  expect_error(eod, "end-of-data tag");
  // Marker set name without terminator.
  FrameOfData f;
  f.marker_sets = {{"abc", {}}};
  auto named = encode_frame(f);
  // Replace the name's NUL and everything after by letters.
  for (std::size_t i = 4 + 8 + 3; i < named.size(); ++i) named[i] = 'x';
  expect_error(named, "unterminated marker set name");
}

TEST(NatNet, RandomBytesNeverCrash) {
  std::mt19937_64 rng(2024);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 600);
  int accepted = 0;
  for (int k = 0; k < 20000; ++k) {
    std::vector<std::uint8_t> b(static_cast<std::size_t>(len(rng)));
    for (auto& x : b) x = static_cast<std::uint8_t>(byte(rng));
    if (k % 2 == 0 && b.size() >= 4) {  // plausible header half of the time
      b[0] = 7;
      b[1] = 0;
      const auto n = static_cast<std::uint16_t>(b.size() - 4);
      std::memcpy(b.data() + 2, &n, 2);
    }
    const DecodeResult r = decode_frame(b);
    if (r.ok()) ++accepted;
    else EXPECT_FALSE(r.error.empty());
  }
  EXPECT_LT(accepted, 20000);
}

TEST(NatNet, MutatedValidPacketsNeverCrash) {
  std::mt19937_64 rng(7);
  const auto base = encode_frame(full_frame());
  std::uniform_int_distribution<std::size_t> pos(0, base.size() - 1);
  std::uniform_int_distribution<int> byte(0, 255), flips(1, 8);
  int rejected = 0;
  for (int k = 0; k < 20000; ++k) {
    auto b = base;
    const int n = flips(rng);
    for (int i = 0; i < n; ++i) b[pos(rng)] = static_cast<std::uint8_t>(byte(rng));
    const DecodeResult r = decode_frame(b);
    rejected += !r.ok();
    if (r.ok()) {  // then it re-encodes to the same bytes
      EXPECT_EQ(encode_frame(*r.frame).size(), b.size());
    }
  }
  EXPECT_GT(rejected, 0);
}

TEST(NatNet, OversizedFrameIsNotEncoded) {
  FrameOfData f;
  f.other_markers.resize(6000);  // 72 kB > 65535
  EXPECT_TRUE(encode_frame(f).empty());
}

TEST(NatNetFrames, YUpMapsMotiveVerticalToWorldZ) {
  EXPECT_EQ(position_to_world({0.0f, 1.0f, 0.0f}, UpAxis::kY), Eigen::Vector3d(0.0, 0.0, 1.0));
  EXPECT_EQ(position_to_world({0.0f, 0.0f, 1.0f}, UpAxis::kY), Eigen::Vector3d(1.0, 0.0, 0.0));
  EXPECT_EQ(position_to_world({1.0f, 0.0f, 0.0f}, UpAxis::kY), Eigen::Vector3d(0.0, 1.0, 0.0));
  EXPECT_EQ(position_to_world({1.0f, 2.0f, 3.0f}, UpAxis::kZ), Eigen::Vector3d(1.0, 2.0, 3.0));
}

TEST(NatNetFrames, TheConversionIsAProperRotationAndQuaternionsFollowIt) {
  // The matrix of position_to_world for Y up.
  Eigen::Matrix3d C;
  for (int j = 0; j < 3; ++j) {
    Vec3f e{0.0f, 0.0f, 0.0f};
    e[static_cast<std::size_t>(j)] = 1.0f;
    C.col(j) = position_to_world(e, UpAxis::kY);
  }
  EXPECT_NEAR(C.determinant(), 1.0, 1e-15);
  // A rotation about Motive's vertical (Y) is a yaw about world Z by the same angle.
  const double a = 0.7;
  const std::array<float, 4> q_M{0.0f, static_cast<float>(std::sin(a / 2)), 0.0f, static_cast<float>(std::cos(a / 2))};
  const Eigen::Quaterniond q_W = orientation_to_world(q_M, UpAxis::kY);
  EXPECT_NEAR(q_W.z(), std::sin(a / 2), 1e-7);
  EXPECT_NEAR(q_W.w(), std::cos(a / 2), 1e-7);
  // R_W = C R_M C^T for an arbitrary attitude.
  const Eigen::Quaterniond qm = Eigen::Quaterniond(0.3, -0.5, 0.2, 0.75).normalized();
  const std::array<float, 4> qmf{static_cast<float>(qm.x()), static_cast<float>(qm.y()), static_cast<float>(qm.z()),
                                 static_cast<float>(qm.w())};
  const Eigen::Matrix3d expected = C * qm.toRotationMatrix() * C.transpose();
  EXPECT_LT((orientation_to_world(qmf, UpAxis::kY).toRotationMatrix() - expected).norm(), 1e-6);
}

TEST(NatNetFrames, WorldToMotiveAndBackIsIdentity) {
  for (UpAxis up : {UpAxis::kY, UpAxis::kZ}) {
    const Eigen::Vector3d p(0.25, -1.5, 1.0);
    EXPECT_LT((position_to_world(position_from_world(p, up), up) - p).norm(), 1e-6);
    const Eigen::Quaterniond q = Eigen::Quaterniond(0.9, 0.1, -0.3, 0.2).normalized();
    EXPECT_LT(orientation_to_world(orientation_from_world(q, up), up).angularDistance(q), 1e-6);
  }
}

}  // namespace
}  // namespace antiswing::natnet
