#pragma once
/// Frames of two absolute axes from an input_event stream (pure: no I/O).
///
/// evdev semantics (kernel Documentation/input/event-codes.rst): EV_ABS events carry the new
/// value of an axis that changed; EV_SYN/SYN_REPORT ends a frame, and the values hold from
/// the report's time on (an axis absent from a frame kept its value). EV_SYN/SYN_DROPPED
/// means events were lost: every event up to and including the next SYN_REPORT is discarded
/// and the client re-reads the device state (EVIOCGABS) before trusting the values again.
#include <array>
#include <cstdint>
#include <optional>

#include "antiswing/evdev/input_event.hpp"

namespace antiswing::evdev {

/// The state of both axes at a SYN_REPORT.
struct AbsFrame {
  std::int64_t time_ns = 0;                   ///< stamp of the SYN_REPORT, ns
  std::array<std::int32_t, 2> value{0, 0};    ///< counts of axis 0 and axis 1
  std::array<bool, 2> changed{false, false};  ///< the frame carried a new value of the axis
};

struct AbsFrameCounters {
  std::uint64_t frames = 0;            ///< frames returned
  std::uint64_t syn_dropped = 0;       ///< SYN_DROPPED markers seen
  std::uint64_t discarded_events = 0;  ///< events discarded after a SYN_DROPPED
  std::uint64_t incomplete = 0;        ///< SYN_REPORTs before both axes had a known value
  std::uint64_t ignored = 0;           ///< events of other types or codes (keys, other axes, ...)
};

class AbsFrameDecoder {
 public:
  /// `codes`: the EV_ABS codes of axis 0 and axis 1 (e.g. ABS_X, ABS_Y).
  explicit AbsFrameDecoder(std::array<std::uint16_t, 2> codes) : codes_(codes) {}

  /// Forgets every value (after opening a device): frames start once both axes are known.
  void reset();
  /// Sets axis `i`'s current value (from EVIOCGABS after opening or a SYN_DROPPED).
  void set_value(int i, std::int32_t v);
  /// Feeds one event; returns the frame it completes (a SYN_REPORT with both axes known).
  std::optional<AbsFrame> feed(const InputEvent& e);
  /// True after a SYN_DROPPED window closed: the values are unknown until re-read
  /// (set_value) or seen again in the stream; clear with resync_done().
  [[nodiscard]] bool resync_needed() const { return resync_needed_; }
  void resync_done() { resync_needed_ = false; }
  [[nodiscard]] const AbsFrameCounters& counters() const { return counters_; }

 private:
  std::array<std::uint16_t, 2> codes_;
  std::array<std::optional<std::int32_t>, 2> value_;    // committed values
  std::array<std::optional<std::int32_t>, 2> pending_;  // values of the open frame
  bool dropping_ = false;
  bool resync_needed_ = false;
  AbsFrameCounters counters_;
};

}  // namespace antiswing::evdev
