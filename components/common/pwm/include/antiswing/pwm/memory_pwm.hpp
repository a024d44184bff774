#pragma once
/// In-memory PWM: the output and the input of one set of channels (tests, lockstep runner).
#include <cstdint>

#include "antiswing/pwm/pwm_port.hpp"

namespace antiswing::pwm {

class MemoryPwm final : public PwmOutput, public PwmInput {
 public:
  void start(std::uint64_t period_ns, std::uint64_t duty_ns) override;
  /// Throws PwmError if not started or a duty exceeds the period (as sysfs refuses it).
  void write(const DutyNs& duty_ns) override;
  /// std::nullopt until start().
  std::optional<PwmFrame> read() override;

  [[nodiscard]] const PwmFrame& frame() const { return frame_; }
  [[nodiscard]] std::uint64_t writes() const { return writes_; }

 private:
  PwmFrame frame_{};
  bool started_ = false;
  std::uint64_t writes_ = 0;
};

}  // namespace antiswing::pwm
