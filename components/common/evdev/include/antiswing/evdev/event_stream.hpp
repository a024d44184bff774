#pragma once
/// The input-event-stream port (ARCHITECTURE.md, "One graph, two runners"): how a node
/// reaches an evdev device without owning a file descriptor. Implementations:
///  - DeviceEventStream: a path that is an evdev character device (/dev/input/eventN), a FIFO
///    (the simulator's pot stream) or a regular file (a recording); non-blocking reads,
///    records cut by EventAssembler (partial reads kept), EVIOCGABS on a real device;
///  - MemoryEventStream: bytes and events queued in memory (tests, lockstep runner), with
///    the same open/read/disconnect behaviour.
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "antiswing/evdev/input_event.hpp"

namespace antiswing::evdev {

enum class OpenStatus : std::uint8_t {
  kOk = 0,
  kMissing = 1,  ///< nothing at the path (ENOENT) / device absent
  kError = 2,    ///< present but cannot be opened (permissions, not a device, ...)
};
struct OpenResult {
  OpenStatus status = OpenStatus::kOk;
  std::string message;  ///< why, for the log ("" when kOk)
};

enum class ReadStatus : std::uint8_t {
  kOk = 0,            ///< zero or more events read; the stream stays open
  kDisconnected = 1,  ///< the device went away (ENODEV): close it and reopen later
  kError = 2,         ///< a read error; the stream should be closed
  kNoWriter = 3,      ///< FIFO or file: end of stream (EOF), no writer now; a new writer can
                      ///< still connect to the open read end
};
struct ReadResult {
  ReadStatus status = ReadStatus::kOk;
  std::size_t events = 0;  ///< events appended to `out`
  std::string message;     ///< why, when not kOk
};

class InputEventStream {
 public:
  virtual ~InputEventStream() = default;
  /// Opens the device (non-blocking). Closes a previous one first.
  virtual OpenResult open() = 0;
  virtual void close() = 0;
  [[nodiscard]] virtual bool is_open() const = 0;
  /// Appends the whole events available now to `out` (at most about `max_events`); never
  /// blocks. Precondition: is_open().
  virtual ReadResult read(std::vector<InputEvent>& out, std::size_t max_events) = 0;
  /// Limits and current value of absolute axis `code` from the device (EVIOCGABS), or
  /// nullopt when the stream cannot tell (a FIFO, a file, memory without info).
  virtual std::optional<AbsInfo> abs_info(std::uint16_t code) = 0;
  /// True when the event stamps are CLOCK_MONOTONIC ns (set with EVIOCSCLOCKID), or the
  /// writer is trusted to write them so (FIFO, memory).
  [[nodiscard]] virtual bool monotonic_stamps() const = 0;
  /// Bytes dropped since construction: incomplete records at close, disconnect or EOF, and
  /// bytes skipped to resynchronise (EventAssembler).
  [[nodiscard]] virtual std::uint64_t dropped_bytes() const = 0;
  /// The path or a name, for logs.
  [[nodiscard]] virtual std::string describe() const = 0;
};

/// The real port: a path opened O_RDONLY | O_NONBLOCK.
/// - character device: evdev; EVIOCSCLOCKID(CLOCK_MONOTONIC) is requested, EVIOCGABS answers
///   abs_info(); read() == -1 with ENODEV means unplugged;
/// - FIFO or regular file: read() == 0 (EOF: no writer has the FIFO open, or the end of a
///   recording) is kNoWriter; abs_info() is nullopt (ranges come from config). A FIFO opened
///   for reading without a writer opens at once (non-blocking) and reads EOF until one comes.
class DeviceEventStream final : public InputEventStream {
 public:
  explicit DeviceEventStream(std::string path);
  ~DeviceEventStream() override;
  DeviceEventStream(const DeviceEventStream&) = delete;
  DeviceEventStream& operator=(const DeviceEventStream&) = delete;

  OpenResult open() override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return fd_ >= 0; }
  ReadResult read(std::vector<InputEvent>& out, std::size_t max_events) override;
  std::optional<AbsInfo> abs_info(std::uint16_t code) override;
  [[nodiscard]] bool monotonic_stamps() const override { return monotonic_; }
  [[nodiscard]] std::uint64_t dropped_bytes() const override { return dropped_bytes_ + assembler_.skipped_bytes(); }
  [[nodiscard]] std::string describe() const override { return path_; }
  /// True when the open path is a character device (evdev).
  [[nodiscard]] bool is_char_device() const { return char_device_; }

 private:
  std::string path_;
  int fd_ = -1;
  bool char_device_ = false;
  bool monotonic_ = true;
  EventAssembler assembler_;
  std::uint64_t dropped_bytes_ = 0;
};

/// The in-memory port. The "device" is present or not; queued bytes are delivered by
/// read() in the order queued (so tests can split a record across reads or queue garbage).
class MemoryEventStream final : public InputEventStream {
 public:
  explicit MemoryEventStream(std::string name = "memory") : name_(std::move(name)) {}

  /// Queues the native records of `events` / raw bytes.
  void push(std::span<const InputEvent> events);
  void push(const InputEvent& e);
  void push_bytes(std::span<const std::uint8_t> bytes);
  /// Limits one read() to `n` bytes (0: no limit), to exercise partial reads.
  void set_read_chunk(std::size_t n) { chunk_ = n; }
  /// The device appears / goes away. Going away: an open stream returns kDisconnected at
  /// the next read (after nothing: queued bytes are lost, as with an unplugged device).
  void set_present(bool present);
  /// A FIFO-like writer is connected or not: without one, read() delivers what is queued and
  /// then returns kNoWriter (EOF).
  void set_writer(bool connected) { writer_ = connected; }
  /// What abs_info() answers for `code` (a stream without it behaves like a FIFO).
  void set_abs_info(std::uint16_t code, const AbsInfo& info) { abs_[code] = info; }
  [[nodiscard]] std::size_t opens() const { return opens_; }

  OpenResult open() override;
  void close() override;
  [[nodiscard]] bool is_open() const override { return open_; }
  ReadResult read(std::vector<InputEvent>& out, std::size_t max_events) override;
  std::optional<AbsInfo> abs_info(std::uint16_t code) override;
  [[nodiscard]] bool monotonic_stamps() const override { return true; }
  [[nodiscard]] std::uint64_t dropped_bytes() const override { return dropped_bytes_ + assembler_.skipped_bytes(); }
  [[nodiscard]] std::string describe() const override { return name_; }

 private:
  std::string name_;
  bool present_ = true;
  bool open_ = false;
  bool lost_ = false;  // went away while open
  bool writer_ = true;
  std::size_t chunk_ = 0;
  std::size_t opens_ = 0;
  std::deque<std::uint8_t> bytes_;
  std::map<std::uint16_t, AbsInfo> abs_;
  EventAssembler assembler_;
  std::uint64_t dropped_bytes_ = 0;
};

}  // namespace antiswing::evdev
