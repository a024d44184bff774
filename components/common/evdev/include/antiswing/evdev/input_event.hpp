#pragma once
/// Linux evdev `struct input_event` records (<linux/input.h>) as plain values, and the byte
/// stream they travel in (docs/swing_sensor.md, "Device format").
///
/// A device (/dev/input/eventN) or a FIFO delivers a stream of native `struct input_event`
/// records: a time stamp (struct timeval: seconds + microseconds), a type, a code and a
/// value. Axis changes are EV_ABS events; a frame of changes ends with EV_SYN/SYN_REPORT;
/// EV_SYN/SYN_DROPPED says the kernel's buffer overran and events were lost. This header has
/// no Linux include: the constants below are checked against <linux/input.h> in the .cpp.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace antiswing::evdev {

inline constexpr std::uint16_t kEvSyn = 0x00;    ///< EV_SYN
inline constexpr std::uint16_t kEvKey = 0x01;    ///< EV_KEY
inline constexpr std::uint16_t kEvAbs = 0x03;    ///< EV_ABS
inline constexpr std::uint16_t kSynReport = 0;   ///< SYN_REPORT: end of a frame
inline constexpr std::uint16_t kSynDropped = 3;  ///< SYN_DROPPED: the kernel dropped events
inline constexpr std::uint16_t kAbsX = 0x00;     ///< ABS_X
inline constexpr std::uint16_t kAbsY = 0x01;     ///< ABS_Y
inline constexpr std::uint16_t kAbsMax = 0x3f;   ///< ABS_MAX: highest absolute axis code

/// One input event. time_ns = tv_sec * 1e9 + tv_usec * 1e3 of the record (ns; the clock is
/// the device's: CLOCK_MONOTONIC when the reader set it with EVIOCSCLOCKID, or whatever the
/// writer of a FIFO used).
struct InputEvent {
  std::int64_t time_ns = 0;
  std::uint16_t type = 0;
  std::uint16_t code = 0;
  std::int32_t value = 0;
  bool operator==(const InputEvent&) const = default;
};

/// `struct input_absinfo` of one absolute axis (EVIOCGABS): current value and limits, counts.
struct AbsInfo {
  std::int32_t value = 0;
  std::int32_t minimum = 0;
  std::int32_t maximum = 0;
  std::int32_t fuzz = 0;
  std::int32_t flat = 0;
  std::int32_t resolution = 0;
};

/// sizeof(struct input_event) on this platform, bytes (24 on 64-bit Linux).
std::size_t event_size();

/// Appends the native record of `e` to `out` (what a device or a FIFO writer delivers).
/// time_ns must be >= 0.
void append_event(std::vector<std::uint8_t>& out, const InputEvent& e);
/// The native records of `events`, back to back.
std::vector<std::uint8_t> encode_events(std::span<const InputEvent> events);

/// Cuts a byte stream into whole input_event records. A read may end inside a record (a
/// FIFO writer, a short read): the tail is kept until the rest arrives. A record the kernel
/// cannot have written (tv_usec >= 1e6 or type > EV_MAX: garbage, or a stream that lost its
/// alignment) is skipped one byte at a time until records are plausible again.
class EventAssembler {
 public:
  /// Appends every whole record of (kept tail + bytes) to `out`; keeps the new tail.
  /// Returns the number of events appended.
  std::size_t feed(std::span<const std::uint8_t> bytes, std::vector<InputEvent>& out);
  /// Bytes of an incomplete record waiting for the rest.
  [[nodiscard]] std::size_t pending_bytes() const { return tail_.size(); }
  /// Drops the incomplete tail (on close); returns how many bytes were dropped.
  std::size_t clear();
  /// Bytes skipped to resynchronise, since construction.
  [[nodiscard]] std::uint64_t skipped_bytes() const { return skipped_; }

 private:
  std::vector<std::uint8_t> tail_;
  std::uint64_t skipped_ = 0;
};

}  // namespace antiswing::evdev
