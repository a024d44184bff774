#pragma once
/// The component/status heartbeat every node publishes (docs/runtime.md): name, nominal
/// rate, loop statistics, health, rejected inputs; at `period_s` (default 1 Hz) and once more
/// with HEALTH_STOPPING when the node shuts down.
#include <cstdint>
#include <string>

#include "antiswing/bus/bus.hpp"
#include "antiswing/runtime/loop.hpp"

namespace antiswing::runtime {

/// Health values (same as antiswing::msg::HEALTH_*).
enum class Health : std::uint8_t { kOk = 0, kDegraded = 1, kError = 2, kStopping = 3 };

class Heartbeat {
 public:
  /// `name`: component name (at most 31 characters are sent); `rate_hz`: nominal loop rate;
  /// `period_s`: heartbeat period, s (> 0).
  Heartbeat(bus::Bus& bus, std::string name, double rate_hz, double period_s = 1.0);

  /// Publishes a heartbeat if `period_s` has passed since the last one (or none was sent).
  /// Returns true if it published.
  bool update(std::int64_t now_ns, const LoopStats& stats, Health health, std::uint64_t rejected_inputs);
  /// Publishes the final heartbeat with Health::kStopping and waits (at most 0.5 s) until
  /// reliable readers acknowledged it.
  void publish_stopping(std::int64_t now_ns, const LoopStats& stats, std::uint64_t rejected_inputs);

  /// The message that update() would publish now (for tests and logs).
  msg::ComponentStatus make(std::int64_t now_ns, const LoopStats& stats, Health health,
                            std::uint64_t rejected_inputs) const;

 private:
  bus::Publisher<msg::ComponentStatus> pub_;
  std::string name_;
  double rate_hz_;            // Hz
  std::int64_t period_ns_;    // ns
  std::int64_t last_ns_ = 0;  // ns
  bool sent_ = false;
};

}  // namespace antiswing::runtime
