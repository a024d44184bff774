#pragma once
/// The IIO reader port of the IMU node (docs/imu.md): how the node reaches a Linux IIO
/// device without owning a file descriptor. Implementations:
///  - SysfsIioSource: the device directory <sysfs_root>/iio:deviceN (found by directory or
///    by its `name` file) and, in buffered mode, the character device <dev_root>/iio:deviceN;
///    both roots are configurable so tests run it on a temporary tree;
///  - MemoryIioSource: samples queued in memory (tests, lockstep runner).
#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "antiswing/imu/iio_scan.hpp"
#include "antiswing/imu/imu_conversion.hpp"

namespace antiswing::imu_node {

/// One raw sample of the six channels (sensor axes, counts).
struct IioRawSample {
  std::optional<std::int64_t> timestamp_ns;  ///< the timestamp channel (buffered mode), ns
  std::array<std::int64_t, 3> anglvel{0, 0, 0};
  std::array<std::int64_t, 3> accel{0, 0, 0};
};

/// What open() learnt about the device.
struct IioDeviceInfo {
  std::string name;                    ///< the device's `name` file
  std::string path;                    ///< sysfs directory
  imu::ImuScales scales;               ///< per channel (`_scale`/`_offset`, shared forms resolved)
  double sampling_frequency_hz = 0.0;  ///< read back, 0 if the device has no such file
  imu::ScanLayout layout;              ///< buffered mode
  bool buffered = false;
};

enum class IioStatus : std::uint8_t { kOk = 0, kMissing = 1, kError = 2, kDisconnected = 3 };
struct IioResult {
  IioStatus status = IioStatus::kOk;
  std::string message;
};

class IioSource {
 public:
  virtual ~IioSource() = default;
  virtual IioResult open() = 0;
  virtual void close() = 0;
  [[nodiscard]] virtual bool is_open() const = 0;
  /// Appends the samples available now (never blocks). Precondition: is_open().
  virtual IioResult read(std::vector<IioRawSample>& out) = 0;
  [[nodiscard]] virtual const IioDeviceInfo& info() const = 0;
  /// Incomplete records dropped (a stream that ended or was closed inside a record).
  [[nodiscard]] virtual std::uint64_t truncated_records() const = 0;
  [[nodiscard]] virtual std::string describe() const = 0;
};

struct SysfsIioConfig {
  std::string sysfs_root = "/sys/bus/iio/devices";
  std::string dev_root = "/dev";
  std::string device;                  ///< directory name, e.g. "iio:device0" (empty: find by device_name)
  std::string device_name;             ///< the `name` file to look for when `device` is empty
  bool buffered = true;                ///< buffered character device; false: poll the _raw files
  bool configure = true;               ///< write scan_elements/*_en, buffer/length, buffer/enable, clock, frequency
  double sampling_frequency_hz = 0.0;  ///< written to sampling_frequency when > 0
  std::int64_t buffer_length = 64;     ///< samples, buffer/length
};

class SysfsIioSource final : public IioSource {
 public:
  explicit SysfsIioSource(SysfsIioConfig c);
  ~SysfsIioSource() override;
  SysfsIioSource(const SysfsIioSource&) = delete;
  SysfsIioSource& operator=(const SysfsIioSource&) = delete;

  IioResult open() override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return open_; }
  IioResult read(std::vector<IioRawSample>& out) override;
  [[nodiscard]] const IioDeviceInfo& info() const override { return info_; }
  [[nodiscard]] std::uint64_t truncated_records() const override { return truncated_; }
  [[nodiscard]] std::string describe() const override;

 private:
  IioResult read_sysfs(std::vector<IioRawSample>& out);
  IioResult read_buffer(std::vector<IioRawSample>& out);
  SysfsIioConfig c_;
  IioDeviceInfo info_;
  std::string dir_;  // sysfs device directory
  bool open_ = false;
  int fd_ = -1;
  std::vector<std::uint8_t> tail_;
  std::uint64_t truncated_ = 0;
  std::array<const imu::ScanLayout::Slot*, 7> slots_{};  // gyro xyz, accel xyz, timestamp
};

class MemoryIioSource final : public IioSource {
 public:
  explicit MemoryIioSource(IioDeviceInfo info = {}) : info_(std::move(info)) {}
  void push(const IioRawSample& s) { queue_.push_back(s); }
  /// Present / gone; gone while open: the next read() is kDisconnected.
  void set_present(bool p);
  [[nodiscard]] std::size_t opens() const { return opens_; }

  IioResult open() override;
  void close() override { open_ = false; }
  [[nodiscard]] bool is_open() const override { return open_; }
  IioResult read(std::vector<IioRawSample>& out) override;
  [[nodiscard]] const IioDeviceInfo& info() const override { return info_; }
  [[nodiscard]] std::uint64_t truncated_records() const override { return 0; }
  [[nodiscard]] std::string describe() const override { return "memory-imu"; }

 private:
  IioDeviceInfo info_;
  std::deque<IioRawSample> queue_;
  bool present_ = true;
  bool open_ = false;
  bool lost_ = false;
  std::size_t opens_ = 0;
};

}  // namespace antiswing::imu_node
