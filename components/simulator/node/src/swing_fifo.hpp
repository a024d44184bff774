#pragma once
/// The simulator's pot as an evdev stream (docs/swing_sensor.md, "Simulation"): every
/// payload/swing_raw sample is also written, when `swing_fifo.path` is set, as one frame of
/// native `struct input_event` records (EV_ABS ABS_X, EV_ABS ABS_Y, EV_SYN SYN_REPORT,
/// stamped with the sample's CLOCK_MONOTONIC time) into a FIFO, so antiswing-swing-sensor runs
/// its evdev path (source evdev, device_path = the FIFO) in simulation.
#include <cstdint>
#include <string>

#include "antiswing/config/schema.hpp"

namespace antiswing::sim {

struct SwingFifoConfig {
  std::string path;  ///< FIFO to write pot frames to (created if missing); empty: off
};
void visit_config(config::Visitor& v, SwingFifoConfig& c);

/// Where the node hands each pot sample (counts of ABS_X / ABS_Y at t_ns).
class SwingEventSink {
 public:
  virtual ~SwingEventSink() = default;
  virtual void write(std::int64_t t_ns, std::int32_t x, std::int32_t y) = 0;
};

/// Non-blocking FIFO writer. Without a reader, or with a full pipe, a frame is dropped and
/// counted (a frame of 72 bytes is below PIPE_BUF, so it is written whole or not at all);
/// the FIFO is (re)opened at the next frame. SIGPIPE is ignored by the process from the
/// first open on (a reader that closes gives EPIPE, handled here).
class SwingFifoWriter final : public SwingEventSink {
 public:
  /// Creates the FIFO at `path` if nothing is there. Throws std::runtime_error if that fails
  /// or the path is something else than a FIFO.
  explicit SwingFifoWriter(std::string path);
  ~SwingFifoWriter() override;
  SwingFifoWriter(const SwingFifoWriter&) = delete;
  SwingFifoWriter& operator=(const SwingFifoWriter&) = delete;

  void write(std::int64_t t_ns, std::int32_t x, std::int32_t y) override;
  [[nodiscard]] std::uint64_t frames_written() const { return written_; }
  [[nodiscard]] std::uint64_t frames_dropped() const { return dropped_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t written_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace antiswing::sim
