#pragma once
/// Linux sysfs PWM (Documentation/driver-api/pwm.rst): <root>/pwmchipN/export takes a channel
/// number and creates <root>/pwmchipN/pwmM/{period,duty_cycle,enable} (ns, ns, 0/1).
/// `root` is /sys/class/pwm on a vehicle, a temporary or shared directory in tests and in
/// simulation (`create_dirs`: make pwmM when writing export did not, as on a plain filesystem).
#include <filesystem>
#include <string>

#include "antiswing/config/schema.hpp"
#include "antiswing/pwm/pwm_port.hpp"

namespace antiswing::pwm {

/// Where the four ESC channels are.
struct SysfsPwmConfig {
  std::string root = "/sys/class/pwm";                         ///< directory holding pwmchipN
  std::int64_t chip = 0;                                       ///< N of pwmchipN
  std::array<double, kChannels> channels{0.0, 1.0, 2.0, 3.0};  ///< M of pwmM per rotor 1..4
  bool create_dirs = false;                                    ///< create pwmchipN/pwmM if export does not (not sysfs)
  /// Throws std::invalid_argument unless the channels are distinct integers in [0, 63].
  void check() const;
  /// <root>/pwmchip<chip>
  [[nodiscard]] std::filesystem::path chip_dir() const;
  /// <root>/pwmchip<chip>/pwm<channels[i]>
  [[nodiscard]] std::filesystem::path channel_dir(std::size_t i) const;
};
void visit_config(config::Visitor& v, SysfsPwmConfig& c);

/// Writes the ESC pulses through sysfs. Each write opens, writes and closes the attribute
/// file; only changed duty cycles are written after start().
class SysfsPwmOutput final : public PwmOutput {
 public:
  /// @throws std::invalid_argument on a bad config.
  explicit SysfsPwmOutput(SysfsPwmConfig cfg);
  /// For each channel: export (if pwmM is missing), duty_cycle 0, period, duty_cycle
  /// `duty_ns`, enable 1. Throws PwmError naming the file.
  void start(std::uint64_t period_ns, std::uint64_t duty_ns) override;
  void write(const DutyNs& duty_ns) override;

 private:
  SysfsPwmConfig cfg_;
  DutyNs last_{};
  bool started_ = false;
};

/// Reads the channels back (the simulator's PWM rotor input).
class SysfsPwmInput final : public PwmInput {
 public:
  explicit SysfsPwmInput(SysfsPwmConfig cfg);
  std::optional<PwmFrame> read() override;

 private:
  SysfsPwmConfig cfg_;
};

}  // namespace antiswing::pwm
