#pragma once
/// The PWM port: what the mixer writes to the ESCs and what a simulated vehicle reads back.
/// Implementations: SysfsPwmOutput / SysfsPwmInput (Linux /sys/class/pwm, sysfs_pwm.hpp) and
/// MemoryPwm (in memory, memory_pwm.hpp) for tests and the lockstep runner.
/// Times in ns, as the Linux PWM sysfs interface takes them (period, duty_cycle).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>

namespace antiswing::pwm {

/// Channels of a quadrotor: one per rotor, in rotor order (math/rotor_geometry.hpp).
inline constexpr std::size_t kChannels = 4;

/// One PWM channel.
struct PwmChannel {
  std::uint64_t period_ns = 0;  ///< ns
  std::uint64_t duty_ns = 0;    ///< high time, ns (<= period_ns)
  bool enabled = false;         ///< the output toggles
};
using PwmFrame = std::array<PwmChannel, kChannels>;
using DutyNs = std::array<std::uint64_t, kChannels>;

/// A PWM device could not be set up or written (message: path and reason).
class PwmError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Output side (the mixer).
class PwmOutput {
 public:
  virtual ~PwmOutput() = default;
  /// Prepares every channel: export, period, duty cycle `duty_ns`, enable. Throws PwmError.
  virtual void start(std::uint64_t period_ns, std::uint64_t duty_ns) = 0;
  /// Sets the duty cycle of every channel, ns (each <= the period). Throws PwmError.
  virtual void write(const DutyNs& duty_ns) = 0;
};

/// Input side (a simulator reading what an ESC would see).
class PwmInput {
 public:
  virtual ~PwmInput() = default;
  /// The channels now, or std::nullopt if they cannot be read (not exported yet, unparsable).
  virtual std::optional<PwmFrame> read() = 0;
};

}  // namespace antiswing::pwm
