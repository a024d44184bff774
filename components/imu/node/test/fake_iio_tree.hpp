#pragma once
/// A temporary IIO device tree for tests: <root>/sys/iio:device0 with name, per-channel or
/// shared _scale/_offset, sampling_frequency, scan_elements (_en/_index/_type), buffer/ and
/// current_timestamp_clock; <root>/dev/iio:device0 a regular file the test appends records
/// to (the reader sees them as the character device's data).
#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "antiswing/imu/iio_scan.hpp"

namespace antiswing::imu_node::testing {

class FakeIioTree {
 public:
  /// Channels: gyro x y z big-endian s16, accel x y z little-endian s12 in 16 bits >> 4,
  /// timestamp le:s64 (mixed endianness on purpose). Indices: accel 0-2, gyro 3-5, ts 6.
  explicit FakeIioTree(std::filesystem::path root) : root_(std::move(root)) {
    namespace fs = std::filesystem;
    dir_ = root_ / "sys" / "iio:device0";
    fs::create_directories(dir_ / "scan_elements");
    fs::create_directories(dir_ / "buffer");
    fs::create_directories(root_ / "dev");
    put(dir_ / "name", "icm20602");
    put(dir_ / "in_anglvel_scale", "0.001065264");  // shared form: 61 deg/s per 1000 counts
    put(dir_ / "in_accel_x_scale", "0.009576807");  // per-channel form
    put(dir_ / "in_accel_y_scale", "0.009576807");
    put(dir_ / "in_accel_z_scale", "0.009576807");
    put(dir_ / "in_accel_z_offset", "-10");
    put(dir_ / "sampling_frequency", "1000");
    put(dir_ / "current_timestamp_clock", "realtime");
    put(dir_ / "buffer" / "enable", "0");
    put(dir_ / "buffer" / "length", "2");
    channel("in_accel_x", 0, "le:s12/16>>4");
    channel("in_accel_y", 1, "le:s12/16>>4");
    channel("in_accel_z", 2, "le:s12/16>>4");
    channel("in_anglvel_x", 3, "be:s16/16>>0");
    channel("in_anglvel_y", 4, "be:s16/16>>0");
    channel("in_anglvel_z", 5, "be:s16/16>>0");
    channel("in_timestamp", 6, "le:s64/64>>0");
    channel("in_temp", 7, "le:s16/16>>0");  // not wanted, disabled
    std::ofstream(dev_path(), std::ios::binary);
  }

  void channel(const std::string& name, int index, const std::string& type) {
    put(dir_ / "scan_elements" / (name + "_en"), "0");
    put(dir_ / "scan_elements" / (name + "_index"), std::to_string(index));
    put(dir_ / "scan_elements" / (name + "_type"), type);
  }
  static void put(const std::filesystem::path& p, const std::string& v) { std::ofstream(p) << v << "\n"; }
  static std::string get(const std::filesystem::path& p) {
    std::ifstream f(p);
    std::string s;
    std::getline(f, s);
    return s;
  }

  /// One record for the layout with gyro, accel, timestamp enabled (24 bytes).
  static std::vector<std::uint8_t> record(const std::array<std::int64_t, 3>& gyro,
                                          const std::array<std::int64_t, 3>& accel, std::int64_t t_ns) {
    std::vector<std::uint8_t> r(24, 0);
    const auto a = *imu::parse_scan_type("le:s12/16>>4");
    const auto g = *imu::parse_scan_type("be:s16/16>>0");
    const auto ts = *imu::parse_scan_type("le:s64/64>>0");
    for (int i = 0; i < 3; ++i) {
      imu::insert(r.data() + 2 * i, a, accel[static_cast<std::size_t>(i)]);
      imu::insert(r.data() + 6 + 2 * i, g, gyro[static_cast<std::size_t>(i)]);
    }
    imu::insert(r.data() + 16, ts, t_ns);
    return r;
  }
  void append(const std::vector<std::uint8_t>& bytes, std::size_t n = static_cast<std::size_t>(-1)) const {
    std::ofstream f(dev_path(), std::ios::binary | std::ios::app);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(std::min(n, bytes.size())));
  }

  [[nodiscard]] std::filesystem::path sysfs_root() const { return root_ / "sys"; }
  [[nodiscard]] std::filesystem::path dev_root() const { return root_ / "dev"; }
  [[nodiscard]] std::filesystem::path dir() const { return dir_; }
  [[nodiscard]] std::filesystem::path dev_path() const { return root_ / "dev" / "iio:device0"; }

 private:
  std::filesystem::path root_;
  std::filesystem::path dir_;
};

}  // namespace antiswing::imu_node::testing
