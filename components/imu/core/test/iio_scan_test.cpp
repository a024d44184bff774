// Unit tests of the IIO scan-element parser, record layout, value extraction (endianness,
// sign, shift, bits, repeat) and the raw-to-SI conversion with the body axis map.
#include "antiswing/imu/iio_scan.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "antiswing/imu/imu_conversion.hpp"

namespace antiswing::imu {
namespace {

TEST(ScanType, ParsesEveryFieldExactly) {
  auto t = parse_scan_type("le:s16/16>>0\n");
  ASSERT_TRUE(t);
  EXPECT_EQ(
      *t, (ScanType{.big_endian = false, .is_signed = true, .bits = 16, .storage_bits = 16, .shift = 0, .repeat = 1}));
  t = parse_scan_type("be:u12/16>>4");
  ASSERT_TRUE(t);
  EXPECT_EQ(
      *t, (ScanType{.big_endian = true, .is_signed = false, .bits = 12, .storage_bits = 16, .shift = 4, .repeat = 1}));
  t = parse_scan_type("le:s20/32X3>>2");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->repeat, 3);
  EXPECT_EQ(t->shift, 2);
  EXPECT_EQ(format_scan_type(*t), "le:s20/32X3>>2");
  EXPECT_EQ(format_scan_type(*parse_scan_type("le:s64/64>>0")), "le:s64/64>>0");
  for (const char* bad :
       {"", "le:s16/16", "xx:s16/16>>0", "le:q16/16>>0", "le:s16/12>>0", "le:s17/16>>0", "le:s12/16>>5", "le:s16/24>>0",
        "le:s0/16>>0", "le:s16/16X0>>0", "le:s16/16>>0junk", "le:s-3/16>>0"}) {
    EXPECT_FALSE(parse_scan_type(bad)) << bad;
  }
}

TEST(ScanType, ExtractHandlesEndiannessSignShiftAndBits) {
  const std::uint8_t le[2] = {0x34, 0x12};
  EXPECT_EQ(extract(le, *parse_scan_type("le:u16/16>>0")), 0x1234);
  EXPECT_EQ(extract(le, *parse_scan_type("be:u16/16>>0")), 0x3412);
  const std::uint8_t neg[2] = {0xff, 0xff};
  EXPECT_EQ(extract(neg, *parse_scan_type("le:s16/16>>0")), -1);
  EXPECT_EQ(extract(neg, *parse_scan_type("le:u16/16>>0")), 65535);
  // 12 significant bits stored left-justified in 16 (shift 4), big endian: 0x800 -> -2048.
  const std::uint8_t j[2] = {0x80, 0x0f};
  EXPECT_EQ(extract(j, *parse_scan_type("be:s12/16>>4")), -2048);
  EXPECT_EQ(extract(j, *parse_scan_type("be:u12/16>>4")), 2048);
  std::uint8_t buf[24] = {};
  for (const char* type : {"le:s16/16>>0", "be:s16/16>>0", "be:s12/16>>4", "le:s24/32>>8", "be:u20/32>>0",
                           "le:s64/64>>0", "be:s32/32>>0", "le:s8/8>>0"}) {
    const auto t = *parse_scan_type(type);
    const std::int64_t hi =
        t.bits >= 63 ? 1'000'000'000'000LL : (std::int64_t{1} << (t.bits - (t.is_signed ? 1 : 0))) - 1;
    const std::int64_t lo = t.is_signed ? -hi - 1 : hi / 2;
    const std::int64_t small = t.is_signed ? -5 : 5;
    for (std::int64_t v : std::vector<std::int64_t>{0, 1, hi, lo, small}) {
      insert(buf, t, v, 1);
      EXPECT_EQ(extract(buf, t, 1), v) << type << " " << v;
    }
  }
}

TEST(ScanLayout, AlignsEachElementToItsSizeAndPadsTheRecord) {
  // gyro x y z (s16), accel x y z (s16), timestamp (s64): 12 bytes, timestamp at 16, size 24.
  const char* names[] = {"in_accel_x", "in_accel_y", "in_accel_z", "in_anglvel_x", "in_anglvel_y", "in_anglvel_z"};
  std::vector<ScanChannel> ch;
  ch.reserve(7);
  for (int i = 0; i < 6; ++i) ch.push_back({names[i], i, *parse_scan_type("be:s16/16>>0")});
  ch.push_back({"in_timestamp", 7, *parse_scan_type("le:s64/64>>0")});
  std::swap(ch[0], ch[6]);  // any order in, index order out
  const auto l = compute_layout(ch);
  ASSERT_TRUE(l);
  EXPECT_EQ(l->record_size, 24u);
  EXPECT_EQ(l->find("in_accel_x")->offset, 0u);
  EXPECT_EQ(l->find("in_anglvel_z")->offset, 10u);
  EXPECT_EQ(l->find("in_timestamp")->offset, 16u);
  // A u8, a s32, a 3 x s16 repeat (one 6-byte element): offsets 0, 4, 12 (8 aligned to 6), size 18.
  const auto m = compute_layout({{"a", 0, *parse_scan_type("le:u8/8>>0")},
                                 {"b", 1, *parse_scan_type("le:s32/32>>0")},
                                 {"c", 2, *parse_scan_type("le:s16/16X3>>0")}});
  ASSERT_TRUE(m);
  EXPECT_EQ(m->find("b")->offset, 4u);
  EXPECT_EQ(m->find("c")->offset, 12u) << "8 rounded up to a multiple of 6";
  EXPECT_EQ(m->record_size, 18u);
  EXPECT_FALSE(compute_layout({{"a", 0, ScanType{}}, {"b", 0, ScanType{}}})) << "duplicate index";
}

TEST(Conversion, ScaleOffsetAndAxisMap) {
  const auto R = axis_map({"+y", "-x", "+z"});
  ASSERT_TRUE(R);
  EXPECT_FALSE(axis_map({"+x", "+y", "-z"})) << "a mirror image";
  EXPECT_FALSE(axis_map({"+x", "+x", "+z"}));
  EXPECT_FALSE(axis_map({"+x", "y", "+z"}));
  ImuScales s;
  s.anglvel = {ChannelScale{0.001, 0.0}, ChannelScale{0.001, 10.0}, ChannelScale{0.002, -4.0}};
  s.accel = {ChannelScale{0.01, 0.0}, ChannelScale{0.01, 0.0}, ChannelScale{0.01, 0.0}};
  const auto si = convert({100, 190, 504}, {0, 0, 981}, s, *R);
  // Sensor gyro = (0.1, 0.2, 1.0); X_B = +Y_S, Y_B = -X_S, Z_B = Z_S.
  EXPECT_NEAR(si.gyro_B.x(), 0.2, 1e-12);
  EXPECT_NEAR(si.gyro_B.y(), -0.1, 1e-12);
  EXPECT_NEAR(si.gyro_B.z(), 1.0, 1e-12);
  EXPECT_NEAR(si.accel_B.z(), 9.81, 1e-12);
}

}  // namespace
}  // namespace antiswing::imu
