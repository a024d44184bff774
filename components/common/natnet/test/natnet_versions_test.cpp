// Decoder tests per NatNet version on packets built here, byte by byte, from the documented
// layout (docs/natnet.md), independently of the encoder; then encoder round trips; then the
// committed corpus of malformed packets, each of which must give its typed error.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "antiswing/natnet/natnet.hpp"

namespace antiswing::natnet {
namespace {

/// Little-endian packet builder for the tests (not the codec's writer).
struct Bytes {
  std::vector<std::uint8_t> b;
  Bytes& i16(std::int64_t v) { return raw(static_cast<std::uint64_t>(v), 2); }
  Bytes& i32(std::int64_t v) { return raw(static_cast<std::uint64_t>(v), 4); }
  Bytes& u64(std::uint64_t v) { return raw(v, 8); }
  Bytes& f32(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    return raw(u, 4);
  }
  Bytes& f64(double d) {
    std::uint64_t u;
    std::memcpy(&u, &d, 8);
    return raw(u, 8);
  }
  Bytes& str(const std::string& s) {
    b.insert(b.end(), s.begin(), s.end());
    b.push_back(0);
    return *this;
  }
  Bytes& fixed(const std::string& s, std::size_t n) {
    b.insert(b.end(), s.begin(), s.end());
    b.insert(b.end(), n - s.size(), 0);
    return *this;
  }
  Bytes& u8(std::uint8_t v) { return raw(v, 1); }
  Bytes& cat(const Bytes& o) {
    b.insert(b.end(), o.b.begin(), o.b.end());
    return *this;
  }
  Bytes& raw(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    return *this;
  }
  std::vector<std::uint8_t> message(std::uint16_t id) const {
    Bytes m;
    m.i16(id).i16(static_cast<std::int64_t>(b.size()));
    m.b.insert(m.b.end(), b.begin(), b.end());
    return m.b;
  }
};

Bytes rigid_body(std::int32_t id, float x, float y, float z, std::int16_t params) {
  Bytes r;
  r.i32(id).f32(x).f32(y).f32(z).f32(0.0f).f32(0.0f).f32(0.38268343f).f32(0.92387953f).f32(0.0007f).i16(params);
  return r;
}

/// count (+ byte count from 4.1) + body.
Bytes section(bool v41, std::int32_t count, const Bytes& body) {
  Bytes s;
  s.i32(count);
  if (v41) s.i32(static_cast<std::int64_t>(body.b.size()));
  return s.cat(body);
}

/// A frame with one marker set, two rigid bodies, one skeleton, one labeled marker, a force
/// plate, (4.1: one asset of opaque bytes), the suffix, in the layout of `v41` or 3.x/4.0.
std::vector<std::uint8_t> hand_frame(bool v41) {
  Bytes p;
  p.i32(4242);
  Bytes ms;
  ms.str("quad").i32(1).f32(0.1f).f32(0.2f).f32(0.3f);
  p.cat(section(v41, 1, ms));
  p.cat(section(v41, 0, {}));
  Bytes rbs = rigid_body(3, 1.0f, 2.0f, 3.0f, 1);
  rbs.cat(rigid_body(9, -1.0f, 0.5f, 0.0f, 0));
  p.cat(section(v41, 2, rbs));
  Bytes sk;
  sk.i32(20).i32(1).cat(rigid_body(21, 0.0f, 0.0f, 0.0f, 1));
  p.cat(section(v41, 1, sk));
  if (v41) {
    Bytes asset;  // opaque to the decoder: skipped by its byte count
    asset.i32(100).i32(0).i32(0).raw(0xDEADBEEF, 4);
    p.cat(section(true, 1, asset));
  }
  Bytes lm;
  lm.i32((1 << 16) | 2).f32(0.5f).f32(0.6f).f32(0.7f).f32(0.014f).i16(0x08).f32(0.25f);
  p.cat(section(v41, 1, lm));
  Bytes fp;
  fp.i32(1).i32(1).i32(2).f32(10.0f).f32(11.0f);
  p.cat(section(v41, 1, fp));
  p.cat(section(v41, 0, {}));
  p.i32(0x01020304).i32(6).f64(3.25).u64(1'000'000).u64(1'500'000).u64(2'000'000);
  if (v41) p.i32(1700000000).i32(0x80000000);
  p.i16(kFrameModelsChanged).i32(0);
  return p.message(kNatFrameOfData);
}

void expect_hand_frame(const FrameOfData& f, bool v41) {
  EXPECT_EQ(f.frame_number, 4242);
  ASSERT_EQ(f.marker_sets.size(), 1u);
  EXPECT_EQ(f.marker_sets[0].name, "quad");
  EXPECT_EQ(f.marker_sets[0].markers[0], (Vec3f{0.1f, 0.2f, 0.3f}));
  ASSERT_EQ(f.rigid_bodies.size(), 2u);
  EXPECT_EQ(f.rigid_bodies[0].id, 3);
  EXPECT_EQ(f.rigid_bodies[0].position, (Vec3f{1.0f, 2.0f, 3.0f}));
  EXPECT_FLOAT_EQ(f.rigid_bodies[0].orientation[3], 0.92387953f);
  EXPECT_TRUE(f.rigid_bodies[0].tracking_valid());
  EXPECT_FALSE(f.rigid_bodies[1].tracking_valid());
  ASSERT_EQ(f.skeletons.size(), 1u);
  EXPECT_EQ(f.skeletons[0].bones[0].id, 21);
  EXPECT_EQ(f.assets_skipped, v41 ? 1u : 0u);
  ASSERT_EQ(f.labeled_markers.size(), 1u);
  EXPECT_FLOAT_EQ(f.labeled_markers[0].residual, 0.25f);
  ASSERT_EQ(f.force_plates.size(), 1u);
  EXPECT_EQ(f.force_plates[0].channels[0], (std::vector<float>{10.0f, 11.0f}));
  EXPECT_EQ(f.timecode, 0x01020304u);
  EXPECT_EQ(f.timestamp, 3.25);
  EXPECT_EQ(f.camera_mid_exposure_ticks, 1'000'000u);
  EXPECT_EQ(f.transmit_ticks, 2'000'000u);
  EXPECT_EQ(f.precision_timestamp_s, v41 ? 1700000000u : 0u);
  EXPECT_EQ(f.params, kFrameModelsChanged);
  EXPECT_EQ(f.sections_skipped, 0u);
}

std::string version_name(const ::testing::TestParamInfo<Version>& p) {
  return "v" + std::to_string(p.param.major) + std::to_string(p.param.minor);
}

class FrameLayout3x40 : public ::testing::TestWithParam<Version> {};

TEST_P(FrameLayout3x40, HandBuiltFrameDecodes) {
  const DecodeResult r = decode_frame(hand_frame(false), GetParam());
  ASSERT_TRUE(r.ok()) << r.error;
  expect_hand_frame(*r.frame, false);
}
INSTANTIATE_TEST_SUITE_P(Versions, FrameLayout3x40, ::testing::Values(kV30, kV31, kV40), version_name);

TEST(NatNet41, HandBuiltFrameWithSectionByteCountsAndAnAssetDecodes) {
  const DecodeResult r = decode_frame(hand_frame(true), kV41);
  ASSERT_TRUE(r.ok()) << r.error;
  expect_hand_frame(*r.frame, true);
}

TEST(NatNet41, AVersionMismatchIsAnErrorNotAMisparse) {
  EXPECT_FALSE(decode_frame(hand_frame(true), kV31).ok());
  EXPECT_FALSE(decode_frame(hand_frame(false), kV41).ok());
}

TEST(NatNet41, SectionByteCountThatDisagreesWithContentIsRejected) {
  Bytes p;
  p.i32(1).cat(section(true, 0, {})).cat(section(true, 0, {}));
  p.i32(1).i32(30).cat(rigid_body(1, 0, 0, 0, 1));  // 38 bytes of rigid body, count says 30
  const DecodeResult r = decode_frame(p.message(kNatFrameOfData), kV41);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.code, Error::kSectionSize) << error_name(r.code) << " " << r.error;
}

TEST(NatNetForward, NewerSectionLayoutIsSkippedByItsByteCountAndNewSuffixFieldsIgnored) {
  // A "4.3" frame: rigid bodies grew by 4 bytes each, the suffix by 8 bytes before params.
  Bytes p;
  p.i32(5).cat(section(true, 0, {})).cat(section(true, 0, {}));
  Bytes rbs = rigid_body(1, 1, 2, 3, 1);
  rbs.i32(0x11111111);
  p.cat(section(true, 1, rbs));
  p.cat(section(true, 0, {})).cat(section(true, 0, {})).cat(section(true, 0, {}));
  p.cat(section(true, 0, {})).cat(section(true, 0, {}));
  p.i32(0).i32(0).f64(1.0).u64(1).u64(2).u64(3).i32(0).i32(0).u64(0xABCDEF).i16(kFrameRecording).i32(0);
  const DecodeResult r = decode_frame(p.message(kNatFrameOfData), Version{4, 3});
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(r.frame->rigid_bodies.empty());
  EXPECT_EQ(r.frame->sections_skipped, 1u);
  EXPECT_EQ(r.frame->params, kFrameRecording);
  EXPECT_EQ(r.frame->transmit_ticks, 3u);
}

TEST(NatNetVersions, SupportedAndParsed) {
  EXPECT_EQ(parse_version("4.1"), kV41);
  EXPECT_FALSE(parse_version("4").has_value());
  EXPECT_FALSE(parse_version("4.x").has_value());
  EXPECT_TRUE(decodable(kV30) && decodable(kV41) && decodable(Version{4, 2}));
  EXPECT_FALSE(decodable(Version{2, 9}));
  EXPECT_FALSE(decodable(Version{5, 0}));
  EXPECT_EQ(decode_frame(hand_frame(false), Version{2, 9}).code, Error::kUnsupportedVersion);
}

TEST(NatNetCommands, HandBuiltServerInfoWithAndWithoutConnectionInfo) {
  Bytes p;
  p.fixed("Motive", 256).u8(3).u8(1).u8(0).u8(0).u8(4).u8(1).u8(0).u8(0);
  const auto short_info = decode_server_info(p.message(kNatServerInfo));
  ASSERT_TRUE(short_info.ok()) << short_info.error;
  EXPECT_FALSE(short_info.value->has_connection_info);
  p.u64(10'000'000).i16(1511).u8(1).u8(239).u8(255).u8(42).u8(99);
  const auto r = decode_server_info(p.message(kNatServerInfo));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->application, "Motive");
  EXPECT_EQ(r.value->version(), kV41);
  EXPECT_EQ(r.value->app_version[0], 3);
  EXPECT_TRUE(r.value->has_connection_info);
  EXPECT_EQ(r.value->clock_frequency_hz, 10'000'000u);
  EXPECT_EQ(r.value->data_port, 1511);
  EXPECT_TRUE(r.value->multicast);
  EXPECT_EQ(r.value->multicast_group, (std::array<std::uint8_t, 4>{239, 255, 42, 99}));
  EXPECT_EQ(encode_server_info(*r.value), p.message(kNatServerInfo));
  // 270 bytes: cut inside the connection info.
  Bytes cut;
  cut.b.assign(p.b.begin(), p.b.begin() + 270);
  EXPECT_EQ(decode_server_info(cut.message(kNatServerInfo)).code, Error::kTruncated);
}

TEST(NatNetCommands, ConnectRequestAndEmptyMessages) {
  Bytes p;
  p.fixed("client", 256).u8(1).u8(2).u8(3).u8(4).u8(4).u8(0).u8(0).u8(0);
  const auto r = decode_connect(p.message(kNatConnect));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->client_name, "client");
  EXPECT_EQ(r.value->natnet_version, (std::array<std::uint8_t, 4>{4, 0, 0, 0}));
  EXPECT_EQ(encode_connect(*r.value), p.message(kNatConnect));
  EXPECT_TRUE(decode_connect(Bytes{}.message(kNatConnect)).ok());  // old clients: empty
  EXPECT_EQ(decode_connect(Bytes{}.i32(1).message(kNatConnect)).code, Error::kTruncated);
  EXPECT_EQ(encode_empty(kNatRequestModelDef), (std::vector<std::uint8_t>{4, 0, 0, 0}));
  EXPECT_EQ(message_id(encode_empty(kNatKeepAlive)), kNatKeepAlive);
  EXPECT_FALSE(message_id(std::vector<std::uint8_t>{1}).has_value());
}

/// Rigid-body description: name, id, parent, offset, n, n offsets, n labels, (4.0+) n names.
Bytes rb_description(const std::string& name, std::int32_t id, bool names) {
  Bytes d;
  d.str(name).i32(id).i32(-1).f32(0).f32(0).f32(0).i32(2);
  d.f32(0.1f).f32(0).f32(0).f32(-0.1f).f32(0).f32(0);
  d.i32(11).i32(12);
  if (names) d.str("m1").str("m2");
  return d;
}

std::vector<std::uint8_t> hand_modeldef(Version v) {
  const bool sized = v >= kV41;
  const bool names = v >= kV40;
  Bytes p;
  p.i32(sized ? 6 : 5);
  const auto dataset = [&](std::int32_t type, const Bytes& body) {
    p.i32(type);
    if (sized) p.i32(static_cast<std::int64_t>(body.b.size()));
    p.cat(body);
  };
  Bytes ms;
  ms.str("all").i32(2).str("a").str("b");
  dataset(kDatasetMarkerSet, ms);
  dataset(kDatasetRigidBody, rb_description("payload", 2, names));
  dataset(kDatasetRigidBody, rb_description("quad", 7, names));
  Bytes fp;  // force plate: id, serial, width, length, origin, 12x12 calibration, 4 corners, type, data type, channels
  fp.i32(1).str("FP-1").f32(0.5f).f32(0.6f).f32(0).f32(0).f32(0);
  for (int i = 0; i < 144 + 12; ++i) fp.f32(0.0f);
  fp.i32(1).i32(0).i32(2).str("Fx").str("Fy");
  dataset(kDatasetForcePlate, fp);
  Bytes cam;
  cam.str("cam1").f32(1).f32(2).f32(3).f32(0).f32(0).f32(0).f32(1);
  dataset(kDatasetCamera, cam);
  if (sized) {
    Bytes asset;
    asset.str("wand").i32(0).i32(1).i32(0).i32(0);
    dataset(kDatasetAsset, asset);
  }
  return p.message(kNatModelDef);
}

class ModelDefLayout : public ::testing::TestWithParam<Version> {};

TEST_P(ModelDefLayout, HandBuiltModelDefinitionsDecode) {
  const Version v = GetParam();
  const auto r = decode_model_definitions(hand_modeldef(v), v);
  ASSERT_TRUE(r.ok()) << r.error;
  const ModelDefinitions& m = *r.value;
  ASSERT_EQ(m.marker_sets.size(), 1u);
  EXPECT_EQ(m.marker_sets[0].markers, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(m.rigid_bodies.size(), 2u);
  ASSERT_NE(m.find("quad"), nullptr);
  EXPECT_EQ(m.find("quad")->id, 7);
  EXPECT_EQ(m.find(2)->name, "payload");
  EXPECT_EQ(m.find("nope"), nullptr);
  ASSERT_EQ(m.rigid_bodies[1].markers.size(), 2u);
  EXPECT_EQ(m.rigid_bodies[1].markers[1].active_label, 12);
  EXPECT_EQ(m.rigid_bodies[1].markers[0].name, v >= kV40 ? "m1" : "");
  EXPECT_EQ(m.cameras.size(), 1u);
  EXPECT_EQ(m.datasets_skipped, v >= kV41 ? 2u : 1u);  // force plate (+ asset)
  // Encoder round trip in the same version.
  ModelDefinitions kept = m;
  kept.datasets_skipped = 0;
  const auto again = decode_model_definitions(encode_model_definitions(kept, v), v);
  ASSERT_TRUE(again.ok()) << again.error;
  EXPECT_EQ(*again.value, kept);
}
INSTANTIATE_TEST_SUITE_P(Versions, ModelDefLayout, ::testing::Values(kV30, kV31, kV40, kV41), version_name);

TEST(ModelDef, UnknownDatasetIsSkippedIn41AndAnErrorBefore) {
  Bytes p41;
  p41.i32(2).i32(99).i32(3).raw(0x010203, 3).i32(kDatasetRigidBody);
  const Bytes rb = rb_description("quad", 1, true);
  p41.i32(static_cast<std::int64_t>(rb.b.size())).cat(rb);
  const auto r = decode_model_definitions(p41.message(kNatModelDef), kV41);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.value->datasets_skipped, 1u);
  EXPECT_EQ(r.value->rigid_bodies.size(), 1u);
  Bytes p31;
  p31.i32(1).i32(99).raw(0x010203, 3);
  EXPECT_EQ(decode_model_definitions(p31.message(kNatModelDef), kV31).code, Error::kUnknownDataset);
}

FrameOfData full_frame() {
  FrameOfData f;
  f.frame_number = 99;
  f.marker_sets = {{"quad", {{0.1f, 0.2f, 0.3f}}}};
  f.other_markers = {{1.0f, 2.0f, 3.0f}};
  f.rigid_bodies = {RigidBody{1, {0.5f, 1.0f, -0.25f}, {0, 0, 0, 1}, 0.0004f, 1}};
  f.skeletons = {{7, {RigidBody{}}}};
  f.labeled_markers = {{3, {0.1f, 0.1f, 0.1f}, 0.014f, 0x08, 0.2f}};
  f.force_plates = {{1, {{1.0f, 2.0f}, {}}}};
  f.devices = {{3, {{4.0f}}}};
  f.timestamp = 12.5;
  f.camera_mid_exposure_ticks = 1000;
  f.transmit_ticks = 3000;
  f.params = kFrameRecording;
  return f;
}

class RoundTrip : public ::testing::TestWithParam<Version> {};
TEST_P(RoundTrip, EncodeThenDecodeAndEveryTruncationIsATypedError) {
  FrameOfData f = full_frame();
  if (GetParam() >= kV41) f.precision_timestamp_s = 12;
  const auto bytes = encode_frame(f, GetParam());
  const DecodeResult r = decode_frame(bytes, GetParam());
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(*r.frame, f);
  for (std::size_t n = kHeaderBytes; n < bytes.size(); ++n) {
    std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    const auto len = static_cast<std::uint16_t>(n - kHeaderBytes);
    std::memcpy(cut.data() + 2, &len, 2);
    const DecodeResult c = decode_frame(cut, GetParam());
    ASSERT_FALSE(c.ok()) << n;
    EXPECT_NE(c.code, Error::kNone);
  }
}
INSTANTIATE_TEST_SUITE_P(Versions, RoundTrip, ::testing::Values(kV30, kV31, kV40, kV41), version_name);

// ---- the committed corpus -------------------------------------------------------------

Error error_by_name(const std::string& n) {
  for (int i = 0; i <= static_cast<int>(Error::kUnsupportedVersion); ++i)
    if (n == error_name(static_cast<Error>(i))) return static_cast<Error>(i);
  ADD_FAILURE() << "unknown error name " << n;
  return Error::kNone;
}

TEST(NatNetCorpus, EveryCommittedMalformedPacketGivesItsTypedError) {
  const std::filesystem::path dir = NATNET_CORPUS_DIR;
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().stem().string();  // <message>_<version>__<error>__<what>
    const auto a = name.find('_');
    const auto b = name.find("__");
    const auto c = name.find("__", b + 2);
    ASSERT_TRUE(a != std::string::npos && b != std::string::npos && c != std::string::npos) << name;
    const std::string kind = name.substr(0, a);
    const auto version = parse_version(name.substr(a + 1, b - a - 1));
    ASSERT_TRUE(version.has_value()) << name;
    const Error expected = error_by_name(name.substr(b + 2, c - b - 2));
    std::ifstream in(e.path(), std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    Error got = Error::kNone;
    if (kind == "frame") {
      got = decode_frame(bytes, *version).code;
    } else if (kind == "modeldef") {
      got = decode_model_definitions(bytes, *version).code;
    } else if (kind == "serverinfo") {
      got = decode_server_info(bytes).code;
    } else {
      ADD_FAILURE() << "unknown message kind in " << name;
    }
    EXPECT_EQ(std::string(error_name(got)), error_name(expected)) << name;
    ++files;
  }
  EXPECT_GE(files, 20);
}

}  // namespace
}  // namespace antiswing::natnet
