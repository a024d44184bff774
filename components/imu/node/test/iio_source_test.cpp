// Tests of SysfsIioSource on a temporary sysfs tree: device lookup, shared and per-channel
// scale/offset, configuration writes, buffered records with mixed endianness and a
// timestamp, partial and truncated records, sysfs polling, a device that goes away.
#include "antiswing/imu_node/iio_source.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "fake_iio_tree.hpp"

namespace antiswing::imu_node {
namespace {

namespace fs = std::filesystem;
using testing::FakeIioTree;

class IioSourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::path(::testing::TempDir()) / ("antiswing_iio_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    tree_ = std::make_unique<FakeIioTree>(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  SysfsIioConfig cfg() const {
    SysfsIioConfig c;
    c.sysfs_root = tree_->sysfs_root().string();
    c.dev_root = tree_->dev_root().string();
    c.device = "iio:device0";
    c.sampling_frequency_hz = 500.0;
    return c;
  }
  fs::path root_;
  std::unique_ptr<FakeIioTree> tree_;
};

TEST_F(IioSourceTest, OpensConfiguresAndReadsScalesInBothForms) {
  SysfsIioSource s(cfg());
  const auto r = s.open();
  ASSERT_EQ(r.status, IioStatus::kOk) << r.message;
  const auto& i = s.info();
  EXPECT_EQ(i.name, "icm20602");
  EXPECT_DOUBLE_EQ(i.scales.anglvel[1].scale, 0.001065264) << "shared in_anglvel_scale";
  EXPECT_DOUBLE_EQ(i.scales.accel[2].scale, 0.009576807);
  EXPECT_DOUBLE_EQ(i.scales.accel[2].offset, -10.0);
  EXPECT_DOUBLE_EQ(i.scales.accel[0].offset, 0.0) << "no _offset: 0";
  EXPECT_DOUBLE_EQ(i.sampling_frequency_hz, 500.0) << "written, then read back";
  EXPECT_EQ(FakeIioTree::get(tree_->dir() / "scan_elements" / "in_anglvel_z_en"), "1");
  EXPECT_EQ(FakeIioTree::get(tree_->dir() / "scan_elements" / "in_timestamp_en"), "1");
  EXPECT_EQ(FakeIioTree::get(tree_->dir() / "scan_elements" / "in_temp_en"), "0") << "not wanted";
  EXPECT_EQ(FakeIioTree::get(tree_->dir() / "buffer" / "enable"), "1");
  EXPECT_EQ(FakeIioTree::get(tree_->dir() / "buffer" / "length"), "64");
  EXPECT_EQ(FakeIioTree::get(tree_->dir() / "current_timestamp_clock"), "monotonic");
  EXPECT_EQ(i.layout.record_size, 24u);
}

TEST_F(IioSourceTest, FindsTheDeviceByNameAndReportsAMissingOne) {
  auto c = cfg();
  c.device = "";
  c.device_name = "icm20602";
  SysfsIioSource s(c);
  EXPECT_EQ(s.open().status, IioStatus::kOk);
  c.device_name = "bmi088";
  SysfsIioSource m(c);
  const auto r = m.open();
  EXPECT_EQ(r.status, IioStatus::kMissing);
  EXPECT_NE(r.message.find("bmi088"), std::string::npos);
  c.device = "iio:device7";
  EXPECT_EQ(SysfsIioSource(c).open().status, IioStatus::kMissing);
}

TEST_F(IioSourceTest, BufferedRecordsMixedEndiannessPartialAndTruncated) {
  SysfsIioSource s(cfg());
  ASSERT_EQ(s.open().status, IioStatus::kOk);
  const auto r1 = FakeIioTree::record({1000, -2000, 300}, {-5, 2047, -2048}, 123'456'789'000LL);
  const auto r2 = FakeIioTree::record({-32768, 32767, 0}, {1, 2, 3}, 123'457'789'000LL);
  tree_->append(r1);
  tree_->append(r2, 10);  // the second record arrives in two parts
  std::vector<IioRawSample> out;
  ASSERT_EQ(s.read(out).status, IioStatus::kOk);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].anglvel, (std::array<std::int64_t, 3>{1000, -2000, 300}));
  EXPECT_EQ(out[0].accel, (std::array<std::int64_t, 3>{-5, 2047, -2048}));
  ASSERT_TRUE(out[0].timestamp_ns);
  EXPECT_EQ(*out[0].timestamp_ns, 123'456'789'000LL);
  tree_->append(std::vector<std::uint8_t>(r2.begin() + 10, r2.end()));
  ASSERT_EQ(s.read(out).status, IioStatus::kOk);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].anglvel, (std::array<std::int64_t, 3>{-32768, 32767, 0}));
  // A truncated record at the end of the stream: dropped and counted at close.
  tree_->append(r1, 7);
  ASSERT_EQ(s.read(out).status, IioStatus::kOk);
  EXPECT_EQ(out.size(), 2u);
  s.close();
  EXPECT_EQ(s.truncated_records(), 1u);
}

TEST_F(IioSourceTest, BadScanTypeAndMissingScaleAreErrors) {
  FakeIioTree::put(tree_->dir() / "scan_elements" / "in_accel_y_type", "le:s12/8>>0");
  SysfsIioSource s(cfg());
  auto r = s.open();
  EXPECT_EQ(r.status, IioStatus::kError);
  EXPECT_NE(r.message.find("in_accel_y"), std::string::npos) << r.message;
  fs::remove(tree_->dir() / "in_anglvel_scale");
  r = SysfsIioSource(cfg()).open();
  EXPECT_EQ(r.status, IioStatus::kError);
  EXPECT_NE(r.message.find("in_anglvel_x_scale"), std::string::npos) << r.message;
}

TEST_F(IioSourceTest, SysfsModePollsRawFilesAndNoticesTheDeviceGoing) {
  auto c = cfg();
  c.buffered = false;
  for (const char* a : {"x", "y", "z"}) {
    FakeIioTree::put(tree_->dir() / (std::string("in_anglvel_") + a + "_raw"), "12");
    FakeIioTree::put(tree_->dir() / (std::string("in_accel_") + a + "_raw"), "-34");
  }
  SysfsIioSource s(c);
  ASSERT_EQ(s.open().status, IioStatus::kOk);
  std::vector<IioRawSample> out;
  ASSERT_EQ(s.read(out).status, IioStatus::kOk);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].anglvel[2], 12);
  EXPECT_EQ(out[0].accel[0], -34);
  EXPECT_FALSE(out[0].timestamp_ns);
  FakeIioTree::put(tree_->dir() / "in_accel_y_raw", "garbage");
  EXPECT_EQ(s.read(out).status, IioStatus::kError);
  fs::remove_all(tree_->dir());
  EXPECT_EQ(s.read(out).status, IioStatus::kDisconnected);
}

TEST_F(IioSourceTest, BufferedDeviceGoingAwayIsADisconnect) {
  SysfsIioSource s(cfg());
  ASSERT_EQ(s.open().status, IioStatus::kOk);
  fs::remove_all(tree_->dir());
  std::vector<IioRawSample> out;
  EXPECT_EQ(s.read(out).status, IioStatus::kDisconnected);
}

}  // namespace
}  // namespace antiswing::imu_node
