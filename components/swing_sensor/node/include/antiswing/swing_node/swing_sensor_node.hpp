#pragma once
/// The swing sensor process's adapter (antiswing-swing-sensor, docs/swing_sensor.md): reads
/// the two-axis joystick potentiometer on the cable through the input-event-stream port
/// (source "evdev": an evdev device or a FIFO) or takes payload/swing_raw from the simulator
/// (source "swing_raw"), runs both through the same calibration, body-to-world step and
/// Kalman filter (antiswing::swing, components/swing_sensor/core), and publishes
/// payload/swing and the component/status heartbeat. No clock, no thread, no descriptor:
/// time is the argument of step(), the device is the port given to the constructor.
///
/// Per step(t_ns):
///   1. The attitude R_WB is taken from attitude_source: mocap/pose (tracking_valid, finite
///      unit quaternion), vehicle/state (pose_valid, finite Euler angles) or "level" (R = I,
///      bench use only). Older than attitude_timeout_s (receive time): not fresh.
///   2. evdev: when closed and the reopen time has come, the port is opened; a failure is
///      logged, counted and retried after a backoff doubling from reconnect_min_s to
///      reconnect_max_s. When open, every event available is read (non-blocking) and cut
///      into frames at EV_SYN/SYN_REPORT (AbsFrameDecoder, SYN_DROPPED handled); a read that
///      says the device went away (ENODEV, EOF of a FIFO) closes it, counts a disconnect
///      and schedules a reopen after reconnect_min_s; the end of a FIFO (its writer closed)
///      counts a disconnect once and waits for a new writer on the open read end, reopening
///      the path every reconnect_max_s meanwhile (it may have been re-created). Axis ranges: EVIOCGABS when the port
///      can tell (a real device) and use_device_range, else range_* from config. A real
///      device reports changes only: while it is open and quiet, its held values are read
///      again at each step (a still pot is not stale).
///      swing_raw: the newest sample whose timestamp_sample is newer than the last one.
///   3. Each reading: counts outside the range or |beta| > max_angle are rejected (counted);
///      else beta -> alpha with the current attitude -> filter at the reading's time
///      (the event stamp when use_event_time and plausible, else the receive time).
///   4. Publishes payload/swing when a reading was accepted, valid = attitude fresh; while
///      stale (no accepted reading for stale_timeout_s) or disconnected, every step publishes
///      valid = false with the last (finite) values. Health DEGRADED while not connected,
///      stale, without fresh attitude or within 1 s of a rejection.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "antiswing/bus/bus.hpp"
#include "antiswing/config/schema.hpp"
#include "antiswing/evdev/abs_frame.hpp"
#include "antiswing/evdev/event_stream.hpp"
#include "antiswing/runtime/heartbeat.hpp"
#include "antiswing/runtime/loop.hpp"
#include "antiswing/swing/calibration.hpp"
#include "antiswing/swing/swing_filter.hpp"

namespace antiswing::swing_node {

/// config/swing_sensor.yaml.
struct SwingSensorNodeConfig {
  std::string source = "evdev";                   ///< "evdev" (device or FIFO) or "swing_raw" (simulator topic)
  std::string device_path = "/dev/input/event0";  ///< evdev device, FIFO or recording
  double rate_hz = 250.0;                         ///< loop rate, Hz
  std::int64_t code_x = 0;                        ///< EV_ABS code of device axis 0 (ABS_X)
  std::int64_t code_y = 1;                        ///< EV_ABS code of device axis 1 (ABS_Y)
  bool use_device_range = true;                   ///< EVIOCGABS limits when the device has them
  std::int64_t range_x_min = 0;                   ///< counts, axis 0 (when the device cannot tell)
  std::int64_t range_x_max = 1023;
  std::int64_t range_y_min = 0;  ///< counts, axis 1
  std::int64_t range_y_max = 1023;
  bool use_event_time = true;               ///< stamp readings with the event time (CLOCK_MONOTONIC)
  double max_event_age_s = 0.5;             ///< older (or > 10 ms in the future): receive time instead, s
  std::int64_t max_events_per_step = 4096;  ///< read at most this many events per step
  swing::SwingCalibration calibration;
  swing::SwingFilterConfig filter;
  std::string attitude_source = "mocap_pose";  ///< "mocap_pose", "vehicle_state" or "level"
  double attitude_timeout_s = 0.3;             ///< attitude older than this is not fresh, s
  double stale_timeout_s = 0.05;               ///< no accepted reading for this long: stale, s
  double reconnect_min_s = 0.1;                ///< first reopen delay, s
  double reconnect_max_s = 2.0;                ///< largest reopen delay (doubling backoff), s
  double status_period_s = 1.0;                ///< component/status period, s
  double log_period_s = 1.0;                   ///< at most one warning of a kind per period, s
};
void visit_config(config::Visitor& v, SwingSensorNodeConfig& c);

/// Cross-key checks the schema cannot express (ranges min < max, distinct codes, calibration
/// axes 0 and 1 both used, reconnect_min_s <= reconnect_max_s). Throws config::ConfigError
/// naming `origin`.
void check_config(const SwingSensorNodeConfig& c, const std::string& origin);

/// Loads `config_file` (empty: the defaults) with check_config: what both runners (the
/// process main and the lockstep runner) construct a SwingSensorNode from. Throws config::ConfigError.
SwingSensorNodeConfig load_swing_sensor_config(const std::string& config_file);

struct SwingSensorNodeStats {
  std::uint64_t readings = 0;        ///< frames / swing_raw samples taken
  std::uint64_t accepted = 0;        ///< readings given to the filter
  std::uint64_t out_of_range = 0;    ///< counts outside the range
  std::uint64_t too_large = 0;       ///< |beta| above max_angle
  std::uint64_t at_rail = 0;         ///< a count at an end of the range: the pot at the end of its travel
  std::uint64_t out_of_order = 0;    ///< reading time not after the previous one
  std::uint64_t clock_mismatch = 0;  ///< event stamp implausible: receive time used
  std::uint64_t held_repeats = 0;    ///< held values of a quiet evdev device re-used
  std::uint64_t open_attempts = 0;
  std::uint64_t open_failures = 0;   ///< device missing or not openable
  std::uint64_t disconnects = 0;     ///< device went away while open (incl. read errors)
  std::uint64_t syn_dropped = 0;     ///< SYN_DROPPED from the kernel
  std::uint64_t ignored_events = 0;  ///< other event types / codes
  std::uint64_t stale_episodes = 0;
  std::uint64_t attitude_rejected = 0;  ///< non-finite or non-unit attitudes
  std::uint64_t no_attitude = 0;        ///< readings converted without a fresh attitude
  std::uint64_t published = 0;
  std::uint64_t published_invalid = 0;
  [[nodiscard]] std::uint64_t rejected_inputs() const {
    return out_of_range + too_large + at_rail + out_of_order + open_failures + disconnects + syn_dropped +
           stale_episodes + attitude_rejected;
  }
};

class SwingSensorNode {
 public:
  /// `stream`: the device port, required when cfg.source == "evdev" (the node does not own
  /// it; it must outlive the node). @throws std::invalid_argument if missing, or on invalid
  /// filter settings.
  SwingSensorNode(bus::Bus& bus, const SwingSensorNodeConfig& cfg, evdev::InputEventStream* stream);

  void step(std::int64_t t_ns, const runtime::LoopStats& loop = {});
  /// Final STOPPING heartbeat; closes the device.
  void stop(std::int64_t t_ns, const runtime::LoopStats& loop = {});

  [[nodiscard]] const SwingSensorNodeStats& stats() const { return stats_; }
  [[nodiscard]] runtime::Health health() const;
  [[nodiscard]] bool connected() const;
  [[nodiscard]] bool stale() const { return stale_; }
  [[nodiscard]] bool attitude_fresh() const;
  /// The count range in use (device or config).
  [[nodiscard]] const swing::CountRange& range() const { return range_; }
  /// Delay before the next reopen attempt, s (the backoff).
  [[nodiscard]] double backoff_s() const { return backoff_s_; }

 private:
  struct Reading {
    std::int64_t t_ns;
    std::array<std::int64_t, 2> counts;
  };
  void poll_attitude(std::int64_t t_ns);
  void service_device(std::int64_t t_ns, std::vector<Reading>& out);
  void open_device(std::int64_t t_ns);
  void read_device_ranges();
  std::int64_t reading_time(std::int64_t t_ns, std::int64_t event_ns);
  bool process(std::int64_t t_ns, const Reading& r);
  void publish(std::int64_t t_ns, bool valid);
  void warn(std::int64_t t_ns, int kind, const std::string& text);
  void mark_rejected(std::int64_t t_ns) { last_reject_ns_ = t_ns; }

  SwingSensorNodeConfig cfg_;
  evdev::InputEventStream* stream_;
  bool use_evdev_;
  swing::SwingFilter filter_;
  evdev::AbsFrameDecoder decoder_;
  swing::CountRange range_;
  bus::Subscriber<msg::SwingRaw> raw_sub_;
  bus::Subscriber<msg::MocapPose> mocap_sub_;
  bus::Subscriber<msg::VehicleState> state_sub_;
  bus::Publisher<msg::SwingState> pub_;
  runtime::Heartbeat heartbeat_;
  SwingSensorNodeStats stats_;
  std::vector<evdev::InputEvent> events_;

  Matrix3d R_WB_ = Matrix3d::Identity();
  std::optional<std::int64_t> attitude_ns_;          // ns, receive time of the attitude in use
  std::optional<std::int64_t> start_ns_;             // ns, first step
  std::int64_t now_ns_ = 0;                          // ns
  std::int64_t next_open_ns_ = 0;                    // ns
  double backoff_s_ = 0.0;                           // s
  bool device_has_abs_ = false;                      // the open device answers EVIOCGABS
  bool have_writer_ = false;                         // a real device, or a FIFO whose writer sends
  std::optional<std::int64_t> last_frame_ns_;        // ns, receive time of the last device frame
  std::optional<std::array<std::int64_t, 2>> held_;  // counts of the last device frame
  std::optional<std::int64_t> last_accept_ns_;       // ns, receive time of the last accepted reading
  std::optional<std::int64_t> last_reading_t_;       // ns, time stamp of the last accepted reading
  std::uint64_t last_raw_ts_ = 0;                    // ns, last swing_raw timestamp_sample taken
  bool stale_ = false;
  std::optional<std::int64_t> last_reject_ns_;
  std::array<std::optional<std::int64_t>, 8> last_log_ns_{};
  std::array<std::uint64_t, 8> suppressed_{};
};

}  // namespace antiswing::swing_node
