#include "antiswing/imu_node/imu_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace antiswing::imu_node {
namespace {

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }
constexpr std::int64_t kRejectHoldNs = 1'000'000'000;
constexpr std::int64_t kFutureSlackNs = 10'000'000;
enum LogKind : int { kOpen = 0, kDisconnect, kValue, kStale };

const std::vector<std::string>& modes() {
  static const std::vector<std::string> k{"buffered", "sysfs"};
  return k;
}

}  // namespace

void visit_config(config::Visitor& v, ImuNodeConfig& c) {
  using config::field;
  v.choice("mode", c.mode, modes(),
           "buffered: read /dev/iio:deviceN records; sysfs: poll the in_*_raw files each step");
  field(v, "sysfs_root", c.sysfs_root, "directory holding the iio:deviceN directories");
  field(v, "dev_root", c.dev_root, "directory holding the iio:deviceN character devices");
  field(v, "device", c.device, "IIO device directory, e.g. iio:device0 (empty: find it by device_name)");
  field(v, "device_name", c.device_name, "the device's name file (e.g. icm20602), used when device is empty");
  field(v, "configure", c.configure,
        "write the scan elements' _en, buffer/length, buffer/enable, current_timestamp_clock and sampling_frequency");
  field(v, "sampling_frequency_hz", c.sampling_frequency_hz,
        {.unit = "Hz", .min = 0.0, .max = 100000.0, .description = "written to sampling_frequency (0: leave as is)"});
  field(v, "buffer_length", c.buffer_length,
        {.unit = "samples", .min = 2, .max = 65536, .description = "buffer/length of the kernel buffer"});
  v.choice("body_x", c.body_x, imu::axis_names(), "sensor axis along X_B (forward)");
  v.choice("body_y", c.body_y, imu::axis_names(), "sensor axis along Y_B (left)");
  v.choice("body_z", c.body_z, imu::axis_names(), "sensor axis along Z_B (up)");
  field(v, "rate_hz", c.rate_hz, {.unit = "Hz", .min = 10.0, .max = 4000.0, .description = "loop rate"});
  field(v, "use_sample_time", c.use_sample_time,
        "stamp samples with the IIO timestamp channel (CLOCK_MONOTONIC) when plausible; else the receive time");
  field(v, "max_sample_age_s", c.max_sample_age_s,
        {.unit = "s", .min = 0.001, .max = 10.0, .description = "an older (or > 10 ms ahead) stamp is implausible"});
  field(v, "max_gyro", c.max_gyro,
        {.unit = "rad/s", .min = 0.1, .max = 1000.0, .description = "larger rates are rejected"});
  field(v, "max_accel", c.max_accel,
        {.unit = "m/s^2", .min = 1.0, .max = 10000.0, .description = "larger specific forces are rejected"});
  field(v, "stale_timeout_s", c.stale_timeout_s,
        {.unit = "s", .min = 0.001, .max = 10.0, .description = "no sample for this long: stale"});
  field(v, "reconnect_min_s", c.reconnect_min_s,
        {.unit = "s", .min = 0.001, .max = 60.0, .description = "first delay before reopening the device"});
  field(v, "reconnect_max_s", c.reconnect_max_s,
        {.unit = "s", .min = 0.001, .max = 600.0, .description = "largest reopen delay (doubling per failure)"});
  field(v, "status_period_s", c.status_period_s,
        {.unit = "s", .min = 0.01, .max = 60.0, .description = "component/status heartbeat period"});
  field(v, "log_period_s", c.log_period_s,
        {.unit = "s", .min = 0.0, .max = 3600.0, .description = "at most one warning of a kind per period"});
}

void check_config(const ImuNodeConfig& c, const std::string& origin) {
  auto fail = [&](const std::string& key, const std::string& value, const std::string& expected) {
    throw config::ConfigError(origin + ": key '" + key + "': value '" + value + "': expected " + expected);
  };
  if (!imu::axis_map({c.body_x, c.body_y, c.body_z}))
    fail("body_z", c.body_z,
         "body_x, body_y, body_z (" + c.body_x + ", " + c.body_y + ", " + c.body_z +
             ") to name three different sensor axes forming a right-handed frame");
  if (c.device.empty() && c.device_name.empty()) fail("device_name", "", "a name when device is empty");
  if (c.reconnect_min_s > c.reconnect_max_s)
    fail("reconnect_max_s", std::to_string(c.reconnect_max_s), "at least reconnect_min_s");
}

SysfsIioConfig sysfs_config(const ImuNodeConfig& c) {
  SysfsIioConfig s;
  s.sysfs_root = c.sysfs_root;
  s.dev_root = c.dev_root;
  s.device = c.device;
  s.device_name = c.device_name;
  s.buffered = c.mode == "buffered";
  s.configure = c.configure;
  s.sampling_frequency_hz = c.sampling_frequency_hz;
  s.buffer_length = c.buffer_length;
  return s;
}

ImuNode::ImuNode(bus::Bus& bus, const ImuNodeConfig& cfg, IioSource* source)
    : cfg_(cfg),
      source_(source),
      pub_(bus.publisher(bus::topics::kImu)),
      heartbeat_(bus, "imu", cfg.rate_hz, cfg.status_period_s),
      backoff_s_(cfg.reconnect_min_s) {
  if (source_ == nullptr) throw std::invalid_argument("ImuNode: no IIO source");
  const auto R = imu::axis_map({cfg.body_x, cfg.body_y, cfg.body_z});
  if (!R) throw std::invalid_argument("ImuNode: body_x/y/z are not a proper rotation");
  R_BS_ = *R;
  if (source_->is_open()) source_->close();
}

runtime::Health ImuNode::health() const {
  const bool recent = last_reject_ns_ && now_ns_ - *last_reject_ns_ < kRejectHoldNs;
  return (!connected() || stale_ || recent) ? runtime::Health::kDegraded : runtime::Health::kOk;
}

void ImuNode::warn(std::int64_t t_ns, int kind, const std::string& text) {
  auto& last = last_log_ns_[static_cast<std::size_t>(kind)];
  auto& sup = suppressed_[static_cast<std::size_t>(kind)];
  if (!last || t_ns - *last >= to_ns(cfg_.log_period_s)) {
    spdlog::warn("{} ({} similar suppressed; {} rejected inputs in total)", text, sup, stats_.rejected_inputs());
    last = t_ns;
    sup = 0;
  } else {
    ++sup;
  }
}

void ImuNode::open_device(std::int64_t t_ns) {
  ++stats_.open_attempts;
  const auto r = source_->open();
  if (r.status != IioStatus::kOk) {
    source_->close();
    ++stats_.open_failures;
    last_reject_ns_ = t_ns;
    warn(t_ns, kOpen,
         fmt::format("imu: {} ({}); retrying in {:.2f} s",
                     r.status == IioStatus::kMissing ? "device missing" : "cannot use the device", r.message,
                     backoff_s_));
    next_open_ns_ = t_ns + to_ns(backoff_s_);
    backoff_s_ = std::min(2.0 * backoff_s_, cfg_.reconnect_max_s);
    return;
  }
  backoff_s_ = cfg_.reconnect_min_s;
  const auto& i = source_->info();
  spdlog::info("imu: opened {} ('{}', {} mode, {} Hz, record {} bytes); gyro scale {} rad/s, accel scale {} m/s^2",
               source_->describe(), i.name, i.buffered ? "buffered" : "sysfs", i.sampling_frequency_hz,
               i.layout.record_size, i.scales.anglvel[0].scale, i.scales.accel[0].scale);
}

void ImuNode::step(std::int64_t t_ns, const runtime::LoopStats& loop) {
  now_ns_ = t_ns;
  if (!start_ns_) start_ns_ = t_ns;
  if (!source_->is_open() && t_ns >= next_open_ns_) open_device(t_ns);
  bool got = false;
  if (source_->is_open()) {
    samples_.clear();
    const auto r = source_->read(samples_);
    for (const auto& raw : samples_) {
      ++stats_.samples;
      const auto si = imu::convert(raw.anglvel, raw.accel, source_->info().scales, R_BS_);
      if (!si.gyro_B.allFinite() || !si.accel_B.allFinite() || si.gyro_B.cwiseAbs().maxCoeff() > cfg_.max_gyro ||
          si.accel_B.cwiseAbs().maxCoeff() > cfg_.max_accel) {
        ++stats_.rejected_values;
        last_reject_ns_ = t_ns;
        warn(t_ns, kValue, "imu: sample rejected (non-finite or beyond max_gyro / max_accel)");
        continue;
      }
      std::int64_t ts = t_ns;
      if (cfg_.use_sample_time && raw.timestamp_ns) {
        if (*raw.timestamp_ns <= t_ns + kFutureSlackNs && *raw.timestamp_ns >= t_ns - to_ns(cfg_.max_sample_age_s)) {
          ts = *raw.timestamp_ns;
        } else {
          ++stats_.clock_mismatch;
        }
      }
      if (last_stamp_ && ts <= *last_stamp_) {
        ++stats_.out_of_order;
        last_reject_ns_ = t_ns;
        warn(t_ns, kValue, fmt::format("imu: sample stamped {} ns not after the previous one: rejected", ts));
        continue;
      }
      msg::ImuSample out;
      out.timestamp_sample(static_cast<std::uint64_t>(ts));
      out.timestamp(static_cast<std::uint64_t>(t_ns));
      out.gyro_B({si.gyro_B.x(), si.gyro_B.y(), si.gyro_B.z()});
      out.accel_B({si.accel_B.x(), si.accel_B.y(), si.accel_B.z()});
      out.valid(true);
      pub_.publish(out);
      ++stats_.published;
      last_stamp_ = ts;
      got = true;
    }
    if (r.status != IioStatus::kOk) {
      ++stats_.disconnects;
      last_reject_ns_ = t_ns;
      source_->close();
      next_open_ns_ = t_ns + to_ns(cfg_.reconnect_min_s);
      backoff_s_ = cfg_.reconnect_min_s;
      warn(t_ns, kDisconnect, fmt::format("imu: disconnected ({}); reopening in {:.2f} s", r.message, backoff_s_));
    }
  }
  if (got) {
    last_sample_ns_ = t_ns;
    if (stale_) spdlog::info("imu: samples fresh again");
    stale_ = false;
  } else {
    const std::int64_t ref = last_sample_ns_ ? *last_sample_ns_ : *start_ns_;
    if (!stale_ && t_ns - ref > to_ns(cfg_.stale_timeout_s)) {
      stale_ = true;
      ++stats_.stale_episodes;
      last_reject_ns_ = t_ns;
      warn(t_ns, kStale,
           fmt::format("imu: stale, no sample for {:.3f} s ({})", static_cast<double>(t_ns - ref) * 1e-9,
                       source_->is_open() ? "device open but silent" : "device not connected"));
    }
  }
  heartbeat_.update(t_ns, loop, health(), stats_.rejected_inputs());
}

void ImuNode::stop(std::int64_t t_ns, const runtime::LoopStats& loop) {
  source_->close();
  heartbeat_.publish_stopping(t_ns, loop, stats_.rejected_inputs());
}

}  // namespace antiswing::imu_node
