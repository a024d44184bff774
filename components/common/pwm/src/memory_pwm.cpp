#include "antiswing/pwm/memory_pwm.hpp"

namespace antiswing::pwm {

void MemoryPwm::start(std::uint64_t period_ns, std::uint64_t duty_ns) {
  for (auto& c : frame_) c = PwmChannel{period_ns, duty_ns, true};
  started_ = true;
}

void MemoryPwm::write(const DutyNs& duty_ns) {
  if (!started_) throw PwmError("memory pwm: write before start");
  for (std::size_t i = 0; i < kChannels; ++i) {
    if (duty_ns[i] > frame_[i].period_ns) throw PwmError("memory pwm: duty cycle above the period");
  }
  for (std::size_t i = 0; i < kChannels; ++i) frame_[i].duty_ns = duty_ns[i];
  ++writes_;
}

std::optional<PwmFrame> MemoryPwm::read() {
  if (!started_) return std::nullopt;
  return frame_;
}

}  // namespace antiswing::pwm
