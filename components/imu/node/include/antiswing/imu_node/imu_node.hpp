#pragma once
/// The IMU process's adapter (antiswing-imu, docs/imu.md): reads a Linux IIO IMU through
/// the IioSource port, converts counts to SI ((raw + offset) * scale), maps the sensor axes
/// to the body frame B (X forward, Y left, Z up) and publishes sensors/imu and the
/// component/status heartbeat. No clock, thread or descriptor of its own.
///
/// Per step(t_ns):
///   1. When the device is closed and the reopen time has come, it is opened (a failure is
///      logged, counted and retried with a backoff doubling from reconnect_min_s to
///      reconnect_max_s); a read that says it went away closes it and counts a disconnect.
///   2. Every sample available is converted and published: timestamp_sample = the IIO
///      timestamp channel when present, use_sample_time and within max_sample_age_s of t_ns
///      (CLOCK_MONOTONIC, set through current_timestamp_clock), else t_ns. A sample with a
///      non-finite value or |gyro| > max_gyro, |accel| > max_accel is rejected (counted,
///      not published); a sample not newer than the previous one is rejected too.
///   3. No sample for stale_timeout_s: stale (counted once per episode). Health DEGRADED
///      while closed, stale or within 1 s of a rejection.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "antiswing/bus/bus.hpp"
#include "antiswing/config/schema.hpp"
#include "antiswing/imu_node/iio_source.hpp"
#include "antiswing/runtime/heartbeat.hpp"
#include "antiswing/runtime/loop.hpp"

namespace antiswing::imu_node {

/// config/imu.yaml.
struct ImuNodeConfig {
  std::string mode = "buffered";  ///< "buffered" (/dev/iio:deviceN) or "sysfs" (poll _raw files)
  std::string sysfs_root = "/sys/bus/iio/devices";
  std::string dev_root = "/dev";
  std::string device = "iio:device0";    ///< directory under sysfs_root (empty: find by device_name)
  std::string device_name;               ///< the device's `name`, used when device is empty
  bool configure = true;                 ///< enable scan elements, buffer, monotonic clock, frequency
  double sampling_frequency_hz = 500.0;  ///< written to sampling_frequency (0: leave), Hz
  std::int64_t buffer_length = 64;       ///< buffer/length, samples
  std::string body_x = "+x";             ///< sensor axis along X_B
  std::string body_y = "+y";             ///< sensor axis along Y_B
  std::string body_z = "+z";             ///< sensor axis along Z_B
  double rate_hz = 500.0;                ///< loop rate, Hz
  bool use_sample_time = true;           ///< stamp with the IIO timestamp channel when plausible
  double max_sample_age_s = 0.5;         ///< older (or > 10 ms ahead): receive time, s
  double max_gyro = 35.0;                ///< rad/s, larger is rejected (2000 deg/s)
  double max_accel = 160.0;              ///< m/s^2, larger is rejected (16 g)
  double stale_timeout_s = 0.05;         ///< no sample for this long: stale, s
  double reconnect_min_s = 0.1;          ///< s
  double reconnect_max_s = 2.0;          ///< s
  double status_period_s = 1.0;          ///< s
  double log_period_s = 1.0;             ///< s
};
void visit_config(config::Visitor& v, ImuNodeConfig& c);

/// Cross-key checks (a proper-rotation axis map, device or device_name set, reconnect
/// delays ordered). Throws config::ConfigError naming `origin`.
void check_config(const ImuNodeConfig& c, const std::string& origin);

/// The port settings of `c`.
SysfsIioConfig sysfs_config(const ImuNodeConfig& c);

struct ImuNodeStats {
  std::uint64_t samples = 0;
  std::uint64_t published = 0;
  std::uint64_t rejected_values = 0;  ///< non-finite or beyond max_gyro / max_accel
  std::uint64_t out_of_order = 0;
  std::uint64_t clock_mismatch = 0;  ///< timestamp channel implausible: receive time used
  std::uint64_t open_attempts = 0;
  std::uint64_t open_failures = 0;
  std::uint64_t disconnects = 0;
  std::uint64_t stale_episodes = 0;
  [[nodiscard]] std::uint64_t rejected_inputs() const {
    return rejected_values + out_of_order + open_failures + disconnects + stale_episodes;
  }
};

class ImuNode {
 public:
  /// `source` must outlive the node. @throws std::invalid_argument on a null source or a bad axis map.
  ImuNode(bus::Bus& bus, const ImuNodeConfig& cfg, IioSource* source);
  void step(std::int64_t t_ns, const runtime::LoopStats& loop = {});
  void stop(std::int64_t t_ns, const runtime::LoopStats& loop = {});

  [[nodiscard]] const ImuNodeStats& stats() const { return stats_; }
  [[nodiscard]] runtime::Health health() const;
  [[nodiscard]] bool stale() const { return stale_; }
  [[nodiscard]] bool connected() const { return source_->is_open(); }

 private:
  void open_device(std::int64_t t_ns);
  void warn(std::int64_t t_ns, int kind, const std::string& text);

  ImuNodeConfig cfg_;
  IioSource* source_;
  Matrix3d R_BS_;
  bus::Publisher<msg::ImuSample> pub_;
  runtime::Heartbeat heartbeat_;
  ImuNodeStats stats_;
  std::vector<IioRawSample> samples_;
  std::int64_t now_ns_ = 0;
  std::optional<std::int64_t> start_ns_;
  std::int64_t next_open_ns_ = 0;
  double backoff_s_ = 0.0;
  std::optional<std::int64_t> last_sample_ns_;  // ns, receive time of the last published sample
  std::optional<std::int64_t> last_stamp_;      // ns, timestamp_sample of the last published sample
  bool stale_ = false;
  std::optional<std::int64_t> last_reject_ns_;
  std::array<std::optional<std::int64_t>, 4> last_log_ns_{};
  std::array<std::uint64_t, 4> suppressed_{};
};

}  // namespace antiswing::imu_node
