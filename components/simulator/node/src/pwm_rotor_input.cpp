#include "pwm_rotor_input.hpp"

#include <cmath>

namespace antiswing::sim {

void visit_config(config::Visitor& v, PwmInConfig& c) {
  config::field(v, "enabled", c.enabled,
                "read rotor commands from the PWM directory below instead of actuators/motors");
  config::field(v, "pwm", c.pwm, "the sysfs-shaped PWM directory the mixer writes");
}

msg::MotorCommand motor_command_from_pwm(const pwm::PwmFrame& f, const pwm::EscCurve& esc, double omega_max,
                                         std::int64_t t_ns) {
  msg::MotorCommand m;
  m.timestamp_sample(static_cast<std::uint64_t>(t_ns));
  m.timestamp(static_cast<std::uint64_t>(t_ns));
  bool any = false;
  std::array<double, 4> omega{};
  for (std::size_t i = 0; i < 4; ++i) {
    const double pulse_us = static_cast<double>(f[i].duty_ns) * 1e-3;
    if (!f[i].enabled || f[i].duty_ns > f[i].period_ns || pwm::is_stop_pulse(esc, pulse_us)) continue;
    omega[i] = omega_max * std::sqrt(pwm::thrust_fraction(esc, pulse_us));
    any = true;
  }
  m.omega(omega);
  m.armed(any);
  return m;
}

std::optional<msg::MotorCommand> PwmRotorInput::read(std::int64_t t_ns) {
  const auto f = in_.read();
  if (!f) {
    ++failures_;
    return std::nullopt;
  }
  return motor_command_from_pwm(*f, esc_, omega_max_, t_ns);
}

}  // namespace antiswing::sim
