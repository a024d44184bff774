#include "antiswing/pwm/sysfs_pwm.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>

namespace antiswing::pwm {
namespace {

namespace fs = std::filesystem;

void write_attr(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::out | std::ios::trunc);  // as `echo v > attr`
  if (!f) throw PwmError(p.string() + ": cannot open for writing (" + std::strerror(errno) + ")");
  f << text << '\n';
  f.flush();
  if (!f) throw PwmError(p.string() + ": write of '" + text + "' failed (" + std::strerror(errno) + ")");
}

/// The value of an attribute file (one decimal line). A file caught between truncation and
/// write (a plain directory in simulation) reads as empty: std::nullopt.
std::optional<std::uint64_t> read_attr(const fs::path& p) {
  std::ifstream f(p);
  if (!f) return std::nullopt;
  std::string line, last;
  while (std::getline(f, line)) {
    if (!line.empty()) last = line;
  }
  if (last.empty()) return std::nullopt;
  try {
    std::size_t pos = 0;
    const unsigned long long v = std::stoull(last, &pos, 10);
    if (pos != last.size() || last[0] == '-') return std::nullopt;
    return static_cast<std::uint64_t>(v);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

void SysfsPwmConfig::check() const {
  std::set<int> seen;
  for (double c : channels) {
    if (!(c >= 0.0 && c <= 63.0 && std::floor(c) == c))
      throw std::invalid_argument("pwm: channels must be integers in [0, 63]");
    if (!seen.insert(static_cast<int>(c)).second) throw std::invalid_argument("pwm: channels must be distinct");
  }
  if (root.empty()) throw std::invalid_argument("pwm: root must not be empty");
}

fs::path SysfsPwmConfig::chip_dir() const { return fs::path(root) / ("pwmchip" + std::to_string(chip)); }

fs::path SysfsPwmConfig::channel_dir(std::size_t i) const {
  return chip_dir() / ("pwm" + std::to_string(static_cast<int>(channels[i])));
}

void visit_config(config::Visitor& v, SysfsPwmConfig& c) {
  using config::field;
  field(v, "root", c.root, "directory holding pwmchipN (/sys/class/pwm on the vehicle; any directory in simulation)");
  field(v, "chip", c.chip, {.unit = "-", .min = 0, .max = 255, .description = "N of pwmchipN"});
  field(v, "channels", c.channels,
        {.unit = "-", .min = 0.0, .max = 63.0, .description = "M of pwmM for rotors 1..4 (distinct integers)"});
  field(v, "create_dirs", c.create_dirs,
        "create pwmchipN/pwmM when writing export does not (a plain directory standing in for sysfs; never on the "
        "vehicle)");
}

SysfsPwmOutput::SysfsPwmOutput(SysfsPwmConfig cfg) : cfg_(std::move(cfg)) { cfg_.check(); }

void SysfsPwmOutput::start(std::uint64_t period_ns, std::uint64_t duty_ns) {
  if (duty_ns > period_ns) throw PwmError("pwm: duty cycle above the period");
  const fs::path chip = cfg_.chip_dir();
  std::error_code ec;
  if (cfg_.create_dirs) fs::create_directories(chip, ec);
  if (!fs::is_directory(chip, ec)) throw PwmError(chip.string() + ": no such PWM chip");
  for (std::size_t i = 0; i < kChannels; ++i) {
    const fs::path dir = cfg_.channel_dir(i);
    if (!fs::is_directory(dir, ec)) {
      write_attr(chip / "export", std::to_string(static_cast<int>(cfg_.channels[i])));
      if (!fs::is_directory(dir, ec) && cfg_.create_dirs) fs::create_directories(dir, ec);
      if (!fs::is_directory(dir, ec)) throw PwmError(dir.string() + ": not created by export");
    }
    // duty 0 first: the kernel refuses a period below the current duty cycle.
    write_attr(dir / "duty_cycle", "0");
    write_attr(dir / "period", std::to_string(period_ns));
    write_attr(dir / "duty_cycle", std::to_string(duty_ns));
    write_attr(dir / "enable", "1");
    last_[i] = duty_ns;
  }
  started_ = true;
}

void SysfsPwmOutput::write(const DutyNs& duty_ns) {
  if (!started_) throw PwmError("pwm: write before start");
  for (std::size_t i = 0; i < kChannels; ++i) {
    if (duty_ns[i] == last_[i]) continue;
    write_attr(cfg_.channel_dir(i) / "duty_cycle", std::to_string(duty_ns[i]));
    last_[i] = duty_ns[i];
  }
}

SysfsPwmInput::SysfsPwmInput(SysfsPwmConfig cfg) : cfg_(std::move(cfg)) { cfg_.check(); }

std::optional<PwmFrame> SysfsPwmInput::read() {
  PwmFrame f{};
  for (std::size_t i = 0; i < kChannels; ++i) {
    const fs::path dir = cfg_.channel_dir(i);
    const auto period = read_attr(dir / "period");
    const auto duty = read_attr(dir / "duty_cycle");
    const auto enable = read_attr(dir / "enable");
    if (!period || !duty || !enable) return std::nullopt;
    f[i] = PwmChannel{*period, *duty, *enable != 0};
  }
  return f;
}

}  // namespace antiswing::pwm
