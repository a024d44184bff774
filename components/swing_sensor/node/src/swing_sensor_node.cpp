#include "antiswing/swing_node/swing_sensor_node.hpp"

#include <spdlog/spdlog.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/math/rotation.hpp"

namespace antiswing::swing_node {
namespace {

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }
constexpr std::int64_t kRejectHoldNs = 1'000'000'000;  // DEGRADED for 1 s after a rejection
constexpr std::int64_t kFutureSlackNs = 10'000'000;    // event stamps up to 10 ms ahead are accepted

enum LogKind : int { kOpen = 0, kDisconnect, kRange, kDropped, kStale, kAttitude, kClock, kOrder };

const std::vector<std::string>& sources() {
  static const std::vector<std::string> k{"evdev", "swing_raw"};
  return k;
}
const std::vector<std::string>& attitude_sources() {
  static const std::vector<std::string> k{"mocap_pose", "vehicle_state", "level"};
  return k;
}

}  // namespace

void visit_config(config::Visitor& v, SwingSensorNodeConfig& c) {
  using config::field;
  v.choice("source", c.source, sources(),
           "evdev: read device_path (evdev device or FIFO); swing_raw: payload/swing_raw from the simulator");
  field(v, "device_path", c.device_path, "evdev character device (/dev/input/eventN), FIFO or recording file");
  field(v, "rate_hz", c.rate_hz, {.unit = "Hz", .min = 10.0, .max = 2000.0, .description = "loop rate"});
  field(v, "code_x", c.code_x,
        {.unit = "-", .min = 0, .max = 63, .description = "EV_ABS code of device axis 0 (ABS_X = 0)"});
  field(v, "code_y", c.code_y,
        {.unit = "-", .min = 0, .max = 63, .description = "EV_ABS code of device axis 1 (ABS_Y = 1)"});
  field(v, "use_device_range", c.use_device_range,
        "take the axis limits from the device (EVIOCGABS) when it has them; else range_*");
  field(v, "range_x_min", c.range_x_min,
        {.unit = "counts", .min = -2147483648.0, .max = 2147483647.0, .description = "lowest valid count of axis 0"});
  field(v, "range_x_max", c.range_x_max,
        {.unit = "counts", .min = -2147483648.0, .max = 2147483647.0, .description = "highest valid count of axis 0"});
  field(v, "range_y_min", c.range_y_min,
        {.unit = "counts", .min = -2147483648.0, .max = 2147483647.0, .description = "lowest valid count of axis 1"});
  field(v, "range_y_max", c.range_y_max,
        {.unit = "counts", .min = -2147483648.0, .max = 2147483647.0, .description = "highest valid count of axis 1"});
  field(v, "use_event_time", c.use_event_time,
        "stamp readings with the input_event time (CLOCK_MONOTONIC) when plausible; else the receive time");
  field(v, "max_event_age_s", c.max_event_age_s,
        {.unit = "s",
         .min = 0.001,
         .max = 10.0,
         .description = "an event stamp older than this (or > 10 ms ahead) is implausible: receive time used"});
  field(v, "max_events_per_step", c.max_events_per_step,
        {.unit = "events", .min = 16, .max = 1000000, .description = "events read per step at most"});
  field(v, "calibration", c.calibration, "pot calibration: counts to body-frame angles");
  field(v, "filter", c.filter, "Kalman filter on swing angle and rate");
  v.choice("attitude_source", c.attitude_source, attitude_sources(),
           "R_WB for the body-to-world step: mocap/pose, vehicle/state (pose_valid) or level (R = I, bench only)");
  field(v, "attitude_timeout_s", c.attitude_timeout_s,
        {.unit = "s",
         .min = 0.001,
         .max = 10.0,
         .description = "an attitude older than this is not fresh (valid = false)"});
  field(v, "stale_timeout_s", c.stale_timeout_s,
        {.unit = "s", .min = 0.001, .max = 10.0, .description = "no accepted reading for this long: stale"});
  field(v, "reconnect_min_s", c.reconnect_min_s,
        {.unit = "s", .min = 0.001, .max = 60.0, .description = "first delay before reopening the device"});
  field(
      v, "reconnect_max_s", c.reconnect_max_s,
      {.unit = "s", .min = 0.001, .max = 600.0, .description = "largest reopen delay (the delay doubles per failure)"});
  field(v, "status_period_s", c.status_period_s,
        {.unit = "s", .min = 0.01, .max = 60.0, .description = "component/status heartbeat period"});
  field(v, "log_period_s", c.log_period_s,
        {.unit = "s", .min = 0.0, .max = 3600.0, .description = "at most one warning of a kind per period"});
}

SwingSensorNodeConfig load_swing_sensor_config(const std::string& config_file) {
  struct {
    SwingSensorNodeConfig cfg;
  } s;
  if (config_file.empty()) {
    config::validate(s.cfg, "<defaults>");
  } else {
    s.cfg = config::load_file<SwingSensorNodeConfig>(config_file);
  }
  check_config(s.cfg, config_file.empty() ? std::string("<defaults>") : config_file);
  return s.cfg;
}

void check_config(const SwingSensorNodeConfig& c, const std::string& origin) {
  auto fail = [&](const std::string& key, const std::string& value, const std::string& expected) {
    throw config::ConfigError(origin + ": key '" + key + "': value '" + value + "': expected " + expected);
  };
  if (c.range_x_min >= c.range_x_max)
    fail("range_x_max", std::to_string(c.range_x_max), "more than range_x_min (" + std::to_string(c.range_x_min) + ")");
  if (c.range_y_min >= c.range_y_max)
    fail("range_y_max", std::to_string(c.range_y_max), "more than range_y_min (" + std::to_string(c.range_y_min) + ")");
  if (c.code_x == c.code_y) fail("code_y", std::to_string(c.code_y), "a code different from code_x");
  if (c.calibration.beta_x.axis == c.calibration.beta_y.axis)
    fail("calibration.beta_y.axis", std::to_string(c.calibration.beta_y.axis),
         "the other device axis than calibration.beta_x.axis");
  if (c.reconnect_min_s > c.reconnect_max_s)
    fail("reconnect_max_s", std::to_string(c.reconnect_max_s), "at least reconnect_min_s");
  if (c.source == "evdev" && c.device_path.empty()) fail("device_path", "", "a path (source is evdev)");
}

SwingSensorNode::SwingSensorNode(bus::Bus& bus, const SwingSensorNodeConfig& cfg, evdev::InputEventStream* stream)
    : cfg_(cfg),
      stream_(stream),
      use_evdev_(cfg.source == "evdev"),
      filter_(cfg.filter),
      decoder_({static_cast<std::uint16_t>(cfg.code_x), static_cast<std::uint16_t>(cfg.code_y)}),
      raw_sub_(bus.subscriber(bus::topics::kSwingRaw)),
      mocap_sub_(bus.subscriber(bus::topics::kMocapPose)),
      state_sub_(bus.subscriber(bus::topics::kVehicleState)),
      pub_(bus.publisher(bus::topics::kSwing)),
      heartbeat_(bus, "swing_sensor", cfg.rate_hz, cfg.status_period_s),
      backoff_s_(cfg.reconnect_min_s) {
  if (use_evdev_ && stream_ == nullptr) throw std::invalid_argument("SwingSensorNode: source evdev needs a stream");
  range_.min = {cfg.range_x_min, cfg.range_y_min};
  range_.max = {cfg.range_x_max, cfg.range_y_max};
  events_.reserve(static_cast<std::size_t>(cfg.max_events_per_step) + 64);
  if (stream_ != nullptr && stream_->is_open()) stream_->close();  // start from a known state: open at step 1
}

bool SwingSensorNode::connected() const { return !use_evdev_ || (stream_->is_open() && have_writer_); }

bool SwingSensorNode::attitude_fresh() const {
  if (cfg_.attitude_source == "level") return true;
  return attitude_ns_ && now_ns_ - *attitude_ns_ <= to_ns(cfg_.attitude_timeout_s);
}

runtime::Health SwingSensorNode::health() const {
  const bool recent_reject = last_reject_ns_ && now_ns_ - *last_reject_ns_ < kRejectHoldNs;
  return (!connected() || stale_ || !attitude_fresh() || recent_reject) ? runtime::Health::kDegraded
                                                                        : runtime::Health::kOk;
}

void SwingSensorNode::warn(std::int64_t t_ns, int kind, const std::string& text) {
  auto& last = last_log_ns_[static_cast<std::size_t>(kind)];
  auto& sup = suppressed_[static_cast<std::size_t>(kind)];
  if (!last || t_ns - *last >= to_ns(cfg_.log_period_s)) {
    if (sup > 0) {
      spdlog::warn("{} ({} similar suppressed; {} rejected inputs in total)", text, sup, stats_.rejected_inputs());
    } else {
      spdlog::warn("{} ({} rejected inputs in total)", text, stats_.rejected_inputs());
    }
    last = t_ns;
    sup = 0;
  } else {
    ++sup;
  }
}

void SwingSensorNode::poll_attitude(std::int64_t t_ns) {
  if (cfg_.attitude_source == "mocap_pose") {
    if (mocap_sub_.poll() == 0) return;
    const msg::MocapPose& m = mocap_sub_.latest();
    if (!m.tracking_valid()) return;  // a dropout: keep the previous attitude until it times out
    const auto& q = m.q_WB();
    const Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
    const double n = quat.norm();
    if (!std::isfinite(n) || std::abs(n - 1.0) > 0.1) {
      ++stats_.attitude_rejected;
      mark_rejected(t_ns);
      warn(t_ns, kAttitude, "rejected mocap/pose attitude (non-finite or not a unit quaternion)");
      return;
    }
    R_WB_ = quat.normalized().toRotationMatrix();
    attitude_ns_ = t_ns;
  } else if (cfg_.attitude_source == "vehicle_state") {
    if (state_sub_.poll() == 0) return;
    const msg::VehicleState& s = state_sub_.latest();
    if (!s.pose_valid()) return;
    const double phi = s.q()[3], theta = s.q()[4], psi = s.q()[5];
    if (!std::isfinite(phi) || !std::isfinite(theta) || !std::isfinite(psi)) {
      ++stats_.attitude_rejected;
      mark_rejected(t_ns);
      warn(t_ns, kAttitude, "rejected vehicle/state attitude (NaN/inf)");
      return;
    }
    R_WB_ = math::R_WB(phi, theta, psi);
    attitude_ns_ = t_ns;
  }
}

void SwingSensorNode::read_device_ranges() {
  const std::array<std::uint16_t, 2> codes{static_cast<std::uint16_t>(cfg_.code_x),
                                           static_cast<std::uint16_t>(cfg_.code_y)};
  device_has_abs_ = true;
  std::array<std::int64_t, 2> values{0, 0};
  for (int i = 0; i < 2; ++i) {
    const auto a = stream_->abs_info(codes[static_cast<std::size_t>(i)]);
    if (!a) {
      device_has_abs_ = false;
      continue;
    }
    decoder_.set_value(i, a->value);
    values[static_cast<std::size_t>(i)] = a->value;
    if (cfg_.use_device_range && a->minimum < a->maximum) {
      range_.min[static_cast<std::size_t>(i)] = a->minimum;
      range_.max[static_cast<std::size_t>(i)] = a->maximum;
    }
  }
  if (device_has_abs_) {
    held_ = values;  // the device's current position, before any event
    have_writer_ = true;
  }
}

void SwingSensorNode::open_device(std::int64_t t_ns) {
  ++stats_.open_attempts;
  const auto r = stream_->open();
  if (r.status != evdev::OpenStatus::kOk) {
    ++stats_.open_failures;
    mark_rejected(t_ns);
    const char* why = r.status == evdev::OpenStatus::kMissing ? "device missing" : "cannot open the device";
    warn(t_ns, kOpen, fmt::format("swing pot: {} ({}); retrying in {:.2f} s", why, r.message, backoff_s_));
    next_open_ns_ = t_ns + to_ns(backoff_s_);
    backoff_s_ = std::min(2.0 * backoff_s_, cfg_.reconnect_max_s);
    return;
  }
  backoff_s_ = cfg_.reconnect_min_s;
  decoder_.reset();
  held_.reset();
  device_has_abs_ = false;
  have_writer_ = false;
  range_.min = {cfg_.range_x_min, cfg_.range_y_min};
  range_.max = {cfg_.range_x_max, cfg_.range_y_max};
  read_device_ranges();
  spdlog::info("swing pot: opened {} ({}); axis 0 range [{}, {}], axis 1 range [{}, {}] counts", stream_->describe(),
               device_has_abs_ ? "evdev device, ranges from EVIOCGABS" : "stream without EVIOCGABS, ranges from config",
               range_.min[0], range_.max[0], range_.min[1], range_.max[1]);
}

std::int64_t SwingSensorNode::reading_time(std::int64_t t_ns, std::int64_t event_ns) {
  if (!cfg_.use_event_time || !stream_->monotonic_stamps()) return t_ns;
  if (event_ns > t_ns + kFutureSlackNs || event_ns < t_ns - to_ns(cfg_.max_event_age_s)) {
    ++stats_.clock_mismatch;
    warn(t_ns, kClock,
         fmt::format("swing pot: event stamp {} ns is {:.3f} s from now: receive time used", event_ns,
                     static_cast<double>(t_ns - event_ns) * 1e-9));
    return t_ns;
  }
  return event_ns;
}

void SwingSensorNode::service_device(std::int64_t t_ns, std::vector<Reading>& out) {
  if (!stream_->is_open()) {
    if (t_ns < next_open_ns_) return;
    open_device(t_ns);
    if (!stream_->is_open()) return;
  }
  events_.clear();
  const auto r = stream_->read(events_, static_cast<std::size_t>(cfg_.max_events_per_step));
  const auto dropped_before = decoder_.counters().syn_dropped;
  for (const auto& e : events_) {
    if (const auto f = decoder_.feed(e)) {
      const std::array<std::int64_t, 2> counts{f->value[0], f->value[1]};
      out.push_back({reading_time(t_ns, f->time_ns), counts});
      held_ = counts;
      last_frame_ns_ = t_ns;
    }
  }
  const auto dropped = decoder_.counters().syn_dropped - dropped_before;
  if (dropped > 0) {
    stats_.syn_dropped += dropped;
    mark_rejected(t_ns);
    warn(t_ns, kDropped, "swing pot: SYN_DROPPED (the kernel's event buffer overran): frame discarded, state re-read");
  }
  if (decoder_.resync_needed()) {
    held_.reset();
    if (device_has_abs_) read_device_ranges();  // EVIOCGABS gives the current values again
    decoder_.resync_done();
  }
  stats_.ignored_events = decoder_.counters().ignored;
  if (!events_.empty() && !have_writer_) {
    have_writer_ = true;
    spdlog::info("swing pot: {}: data flowing", stream_->describe());
  }
  if (r.status == evdev::ReadStatus::kNoWriter) {
    if (have_writer_) {
      have_writer_ = false;
      ++stats_.disconnects;
      mark_rejected(t_ns);
      warn(t_ns, kDisconnect, fmt::format("swing pot: disconnected ({}); waiting for a writer", r.message));
      next_open_ns_ = t_ns + to_ns(cfg_.reconnect_max_s);
    } else if (t_ns >= next_open_ns_) {
      // No writer for a while: reopen, the FIFO may have been re-created at the same path.
      stream_->close();
      open_device(t_ns);
      next_open_ns_ = t_ns + to_ns(cfg_.reconnect_max_s);
    }
    return;
  }
  if (r.status != evdev::ReadStatus::kOk) {
    ++stats_.disconnects;
    mark_rejected(t_ns);
    stream_->close();
    held_.reset();
    have_writer_ = false;
    next_open_ns_ = t_ns + to_ns(cfg_.reconnect_min_s);
    backoff_s_ = cfg_.reconnect_min_s;
    warn(t_ns, kDisconnect, fmt::format("swing pot: disconnected ({}); reopening in {:.2f} s", r.message, backoff_s_));
    return;
  }
  // A real evdev device reports changes only: a quiet one still holds its values.
  if (out.empty() && device_has_abs_ && held_) {
    ++stats_.held_repeats;
    out.push_back({t_ns, *held_});
  }
}

bool SwingSensorNode::process(std::int64_t t_ns, const Reading& r) {
  ++stats_.readings;
  const auto b = swing::counts_to_body(r.counts, cfg_.calibration, range_);
  if (b.check != swing::CountCheck::kOk) {
    const auto range = [this] {
      return fmt::format("[{}, {}] x [{}, {}]", range_.min[0], range_.max[0], range_.min[1], range_.max[1]);
    };
    std::string why;
    switch (b.check) {
      case swing::CountCheck::kOutOfRange:
        ++stats_.out_of_range;
        why = fmt::format("outside the range {} (disconnected or shorted pot?)", range());
        break;
      case swing::CountCheck::kAtRail:
        ++stats_.at_rail;
        why = fmt::format(
            "at an end of the range {}: the pot is at the end of its travel, the swing is at least that large (or "
            "the wiper lost contact)",
            range());
        break;
      default:
        ++stats_.too_large;
        why = "angle beyond calibration.max_angle";
        break;
    }
    mark_rejected(t_ns);
    warn(t_ns, kRange, fmt::format("swing pot: reading ({}, {}) counts rejected: {}", r.counts[0], r.counts[1], why));
    return false;
  }
  if (!attitude_fresh()) ++stats_.no_attitude;
  const Vector2d alpha = swing::body_to_world(b.beta, R_WB_);
  if (!filter_.update(r.t_ns, alpha)) {
    ++stats_.out_of_order;
    mark_rejected(t_ns);
    warn(t_ns, kOrder, fmt::format("swing pot: reading at {} ns is not after the previous one: rejected", r.t_ns));
    return false;
  }
  ++stats_.accepted;
  last_accept_ns_ = t_ns;
  last_reading_t_ = r.t_ns;
  return true;
}

void SwingSensorNode::publish(std::int64_t t_ns, bool valid) {
  msg::SwingState out;
  out.timestamp(static_cast<std::uint64_t>(t_ns));
  if (filter_.initialised()) {
    const auto e = filter_.estimate();
    out.timestamp_sample(static_cast<std::uint64_t>(std::max<std::int64_t>(e.t_ns, 0)));
    out.alpha_x(e.alpha.x());
    out.alpha_y(e.alpha.y());
    out.alpha_x_rate(e.rate.x());
    out.alpha_y_rate(e.rate.y());
  } else {
    out.timestamp_sample(static_cast<std::uint64_t>(t_ns));
    out.alpha_x(0.0);
    out.alpha_y(0.0);
    out.alpha_x_rate(0.0);
    out.alpha_y_rate(0.0);
  }
  out.valid(valid && filter_.initialised());
  pub_.publish(out);
  ++stats_.published;
  if (!out.valid()) ++stats_.published_invalid;
}

void SwingSensorNode::step(std::int64_t t_ns, const runtime::LoopStats& loop) {
  now_ns_ = t_ns;
  if (!start_ns_) start_ns_ = t_ns;
  poll_attitude(t_ns);

  std::vector<Reading> readings;
  if (use_evdev_) {
    service_device(t_ns, readings);
  } else if (raw_sub_.poll() > 0) {
    const msg::SwingRaw& m = raw_sub_.latest();
    if (m.timestamp_sample() != last_raw_ts_) {
      last_raw_ts_ = m.timestamp_sample();
      readings.push_back({static_cast<std::int64_t>(m.timestamp_sample()), {m.adc_x(), m.adc_y()}});
    }
  }
  bool accepted = false;
  for (const auto& r : readings) accepted = process(t_ns, r) || accepted;

  const std::int64_t ref = last_accept_ns_ ? *last_accept_ns_ : *start_ns_;
  if (accepted) {
    if (stale_) spdlog::info("swing pot: readings fresh again");
    stale_ = false;
  } else if (!stale_ && t_ns - ref > to_ns(cfg_.stale_timeout_s)) {
    stale_ = true;
    ++stats_.stale_episodes;
    mark_rejected(t_ns);
    warn(t_ns, kStale,
         fmt::format("swing pot: stale, no accepted reading for {:.3f} s ({}); payload/swing valid = false",
                     static_cast<double>(t_ns - ref) * 1e-9,
                     use_evdev_ ? (stream_->is_open() ? "device open but silent" : "device not connected")
                                : "no payload/swing_raw"));
  }
  if (accepted) {
    publish(t_ns, attitude_fresh());
  } else if (stale_ || !connected()) {
    publish(t_ns, false);
  }
  heartbeat_.update(t_ns, loop, health(), stats_.rejected_inputs());
}

void SwingSensorNode::stop(std::int64_t t_ns, const runtime::LoopStats& loop) {
  if (stream_ != nullptr) stream_->close();
  heartbeat_.publish_stopping(t_ns, loop, stats_.rejected_inputs());
}

}  // namespace antiswing::swing_node
