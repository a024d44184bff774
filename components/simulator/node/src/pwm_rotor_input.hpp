#pragma once
/// The simulator's optional PWM rotor input (docs/mixer.md, "PWM in simulation"): instead of
/// actuators/motors, the rotor commands are read from a sysfs-shaped PWM directory that the
/// mixer writes (output pwm or both, pwm.create_dirs true), so the PWM path itself runs in
/// simulation. Each channel's pulse is turned back into a rotor speed through the vehicle's
/// ESC curve: omega = omega_max sqrt(T(u)) (antiswing/pwm/esc_curve.hpp); a disabled channel
/// or a stop pulse is a stopped rotor. Like real PWM hardware, the last pulses stay in force
/// when the mixer stops writing.
#include <cstdint>
#include <optional>

#include "antiswing/bus/topics.hpp"
#include "antiswing/config/schema.hpp"
#include "antiswing/pwm/esc_curve.hpp"
#include "antiswing/pwm/pwm_port.hpp"
#include "antiswing/pwm/sysfs_pwm.hpp"

namespace antiswing::sim {

/// `rotor_pwm` section of config/simulator.yaml.
struct PwmInConfig {
  bool enabled = false;     ///< read rotor commands from `pwm` instead of actuators/motors
  pwm::SysfsPwmConfig pwm;  ///< the directory the mixer writes (same keys as the mixer's `pwm`)
};
void visit_config(config::Visitor& v, PwmInConfig& c);

/// The motor command a PWM frame stands for, stamped t_ns: armed if any rotor turns.
msg::MotorCommand motor_command_from_pwm(const pwm::PwmFrame& f, const pwm::EscCurve& esc, double omega_max,
                                         std::int64_t t_ns);

/// Reads the PWM port once per call.
class PwmRotorInput {
 public:
  PwmRotorInput(pwm::PwmInput& in, const pwm::EscCurve& esc, double omega_max)
      : in_(in), esc_(esc), omega_max_(omega_max) {}
  /// The current command, or std::nullopt if the channels cannot be read (counted in failures()).
  std::optional<msg::MotorCommand> read(std::int64_t t_ns);
  [[nodiscard]] std::uint64_t failures() const { return failures_; }

 private:
  pwm::PwmInput& in_;
  pwm::EscCurve esc_;
  double omega_max_;  // rad/s
  std::uint64_t failures_ = 0;
};

}  // namespace antiswing::sim
