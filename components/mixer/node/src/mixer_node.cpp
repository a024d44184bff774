#include "antiswing/mixer_node/mixer_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "antiswing/bus/text.hpp"
#include "antiswing/config/yaml_loader.hpp"
#include "antiswing/vehicle/vehicle_params.hpp"

namespace antiswing::mixer_node {
namespace {

namespace fs = std::filesystem;
constexpr double kGravity = 9.81;  // m/s^2, as the simulator core

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

mixer::ArmingParams arming_params(const MixerNodeConfig& c) {
  mixer::ArmingParams p;
  p.command_timeout_s = c.command_timeout_s;
  p.monitor_timeout_s = c.monitor_timeout_s;
  p.require_monitor = c.require_safety_monitor;
  p.arm_on_warning = c.arm_on_warning;
  return p;
}

mixer::DescentProfile descent_profile(const MixerNodeConfig& c, const MixerVehicle& v) {
  mixer::DescentProfile d;
  d.hover_thrust_n = v.hover_thrust_n;
  d.thrust_fraction = c.failsafe_thrust_fraction;
  d.hold_s = c.failsafe_hold_s;
  d.ramp_s = c.failsafe_ramp_s;
  return d;
}

}  // namespace

void visit_config(config::Visitor& v, MixerNodeConfig& c) {
  using config::field;
  field(v, "vehicle_file", c.vehicle_file,
        "vehicle file (rotor geometry and limits, masses, esc curve); relative paths: to this file's directory first, "
        "then to the repository root");
  field(v, "rate_hz", c.rate_hz, {.unit = "Hz", .min = 10.0, .max = 2000.0, .description = "loop rate"});
  field(v, "command_timeout_s", c.command_timeout_s,
        {.unit = "s",
         .min = 0.005,
         .max = 5.0,
         .description = "ARMED without a valid control/wrench this long: FAILSAFE"});
  field(v, "monitor_timeout_s", c.monitor_timeout_s,
        {.unit = "s", .min = 0.01, .max = 10.0, .description = "ARMED without safety/status this long: FAILSAFE"});
  field(v, "require_safety_monitor", c.require_safety_monitor,
        "arming needs a safety/status newer than monitor_timeout_s, and its silence while armed is FAILSAFE");
  field(v, "arm_on_warning", c.arm_on_warning, "safety WARNING allows arming (NOMINAL always does)");
  field(
      v, "failsafe_thrust_fraction", c.failsafe_thrust_fraction,
      {.unit = "1", .min = 0.5, .max = 1.0, .description = "FAILSAFE: hold thrust as a fraction of the hover thrust"});
  field(v, "failsafe_hold_s", c.failsafe_hold_s,
        {.unit = "s", .min = 0.0, .max = 30.0, .description = "FAILSAFE: time at the hold thrust"});
  field(v, "failsafe_ramp_s", c.failsafe_ramp_s,
        {.unit = "s",
         .min = 0.01,
         .max = 30.0,
         .description = "FAILSAFE: linear ramp from the hold thrust to zero, then the rotors stop"});
  field(v, "max_thrust_n", c.max_thrust_n,
        {.unit = "N",
         .min = 1.0,
         .max = 1000.0,
         .description = "a wrench with abs(u1) above this is implausible: rejected"});
  field(v, "max_torque_nm", c.max_torque_nm,
        {.unit = "N m",
         .min = 0.01,
         .max = 100.0,
         .description = "a wrench with any abs(tau_i) above this is implausible: rejected"});
  v.choice("output", c.output, {"dds", "pwm", "both"},
           "rotor command sink: dds (actuators/motors, the simulator), pwm (ESCs through sysfs), both");
  field(v, "pwm_period_us", c.pwm_period_us,
        {.unit = "us",
         .min = 1000.0,
         .max = 50000.0,
         .description = "PWM period (2500 us = 400 Hz); above the longest pulse"});
  field(v, "pwm", c.pwm, "sysfs PWM channels of the ESCs (output pwm or both)");
  field(v, "status_period_s", c.status_period_s,
        {.unit = "s", .min = 0.01, .max = 60.0, .description = "actuators/status and component/status period"});
  field(v, "log_period_s", c.log_period_s,
        {.unit = "s", .min = 0.0, .max = 3600.0, .description = "at most one rejected-wrench warning per period"});
}

std::string resolve_vehicle_file(const std::string& file, const std::string& node_config_file,
                                 const std::string& repo_root) {
  return config::resolve_relative_file("vehicle_file", file, node_config_file, repo_root);
}

MixerVehicle load_vehicle(const std::string& resolved_file) {
  const auto p = config::load_file<vehicle::VehicleParams>(resolved_file);
  try {
    p.check();
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(
        resolved_file + ": key '<vehicle>': value '<parameters>': expected a consistent vehicle (" + e.what() + ")");
  }
  return mixer_vehicle(p);
}

MixerVehicle mixer_vehicle(const vehicle::VehicleParams& p) {
  MixerVehicle v;
  v.mixer.geometry = p.rotor_geometry();
  v.mixer.omega_min = p.omega_min;
  v.mixer.omega_max = p.omega_max;
  v.hover_thrust_n = (p.mass_vehicle + p.mass_payload) * kGravity;
  v.esc = p.esc;
  return v;
}

MixerSetup load_mixer_setup(const std::string& config_file, const std::string& repo_root) {
  MixerSetup s;
  if (config_file.empty()) {
    config::validate(s.cfg, "<defaults>");
  } else {
    s.cfg = config::load_file<MixerNodeConfig>(config_file);
  }
  s.vehicle_file = resolve_vehicle_file(s.cfg.vehicle_file, config_file, repo_root);
  s.vehicle = load_vehicle(s.vehicle_file);
  check_config(s.cfg, s.vehicle, config_file.empty() ? std::string("<defaults>") : config_file);
  return s;
}

void check_config(const MixerNodeConfig& cfg, const MixerVehicle& vehicle, const std::string& origin) {
  try {
    cfg.pwm.check();
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(origin + ": key 'pwm.channels': value '<list>': expected " + e.what());
  }
  if (cfg.output != "dds" && !(cfg.pwm_period_us > vehicle.esc.pwm_max_us)) {
    throw config::ConfigError(origin + ": key 'pwm_period_us': value '" + std::to_string(cfg.pwm_period_us) +
                              "': expected more than the vehicle's esc.pwm_max_us (" +
                              std::to_string(vehicle.esc.pwm_max_us) + ")");
  }
}

MixerNode::MixerNode(bus::Bus& bus, const MixerNodeConfig& cfg, const MixerVehicle& vehicle, pwm::PwmOutput* pwm)
    : cfg_(cfg),
      vehicle_(vehicle),
      mixer_(vehicle.mixer),
      arming_(arming_params(cfg)),
      descent_(descent_profile(cfg, vehicle)),
      pwm_(cfg.output == "dds" ? nullptr : pwm),
      dds_out_(cfg.output != "pwm"),
      wrench_sub_(bus.subscriber(bus::topics::kControlWrench)),
      safety_sub_(bus.subscriber(bus::topics::kSafetyStatus)),
      arming_sub_(bus.subscriber(bus::topics::kArming)),
      motors_pub_(bus.publisher(bus::topics::kMotors)),
      alloc_pub_(bus.publisher(bus::topics::kAllocation)),
      status_pub_(bus.publisher(bus::topics::kMixerStatus)),
      heartbeat_(bus, "mixer", cfg.rate_hz, cfg.status_period_s) {
  vehicle_.esc.check();
  if (cfg.output != "dds" && pwm == nullptr) throw std::invalid_argument("MixerNode: output needs a PWM port");
  if (pwm_) {
    pwm_->start(static_cast<std::uint64_t>(std::llround(cfg.pwm_period_us * 1e3)),
                static_cast<std::uint64_t>(std::llround(vehicle_.esc.pwm_disarmed_us * 1e3)));
  }
  safety_sub_.on_sample([this](const msg::SafetyStatus& s) {
    ++stats_.safety_samples;
    arming_.safety(s.state(), now_ns_);
  });
  wrench_sub_.on_sample([this](const msg::ControlWrench& w) { handle_wrench(now_ns_, w); });
  arming_sub_.on_sample([this](const msg::ArmingCommand& c) {
    ++stats_.commands;
    spdlog::info("command/arming kind {} id {} from '{}'", static_cast<int>(c.kind()), c.command_id(),
                 bus::get_text(c.source()));
    arming_.command(c.kind(), now_ns_);
  });
}

double MixerNode::pulse_us(std::optional<double> omega) const {
  if (!omega) return vehicle_.esc.pwm_disarmed_us;
  const double r = *omega / vehicle_.mixer.omega_max;
  return pwm::pulse_us(vehicle_.esc, r * r);
}

void MixerNode::handle_wrench(std::int64_t t_ns, const msg::ControlWrench& m) {
  ++stats_.wrenches;
  const double u1 = m.u1();
  const auto& tau = m.tau_B();
  const bool finite = std::isfinite(u1) && std::isfinite(tau[0]) && std::isfinite(tau[1]) && std::isfinite(tau[2]);
  const char* problem = nullptr;
  if (!finite) {
    problem = "control/wrench with NaN/inf";
  } else if (std::abs(u1) > cfg_.max_thrust_n ||
             std::any_of(tau.begin(), tau.end(), [&](double x) { return std::abs(x) > cfg_.max_torque_nm; })) {
    problem = "implausible control/wrench (beyond max_thrust_n / max_torque_nm)";
  }
  if (problem != nullptr) {
    ++stats_.rejected_wrenches;
    last_reject_ns_ = t_ns;
    if (!last_log_ns_ || t_ns - *last_log_ns_ >= to_ns(cfg_.log_period_s)) {
      spdlog::warn("rejected {} (timestamp_sample {} ns, u1 {}); {} similar suppressed; {} rejected in total", problem,
                   m.timestamp_sample(), u1, suppressed_logs_, stats_.rejected_wrenches);
      last_log_ns_ = t_ns;
      suppressed_logs_ = 0;
    } else {
      ++suppressed_logs_;
    }
    return;
  }
  Wrench w;
  w.u1 = u1;
  w.tau_B = Vector3d(tau[0], tau[1], tau[2]);
  wrench_ = w;
  wrench_ts_ = m.timestamp_sample();
  arming_.wrench(t_ns);
}

void MixerNode::publish_status(std::int64_t t_ns) {
  msg::MixerStatus s;
  s.timestamp_sample(static_cast<std::uint64_t>(arming_.entered_ns()));
  s.timestamp(static_cast<std::uint64_t>(t_ns));
  s.state(static_cast<std::uint8_t>(arming_.state()));
  s.previous_state(static_cast<std::uint8_t>(arming_.previous_state()));
  s.transitions(static_cast<std::uint32_t>(std::min<std::uint64_t>(arming_.transitions(), 0xffffffffULL)));
  s.refusals(static_cast<std::uint32_t>(std::min<std::uint64_t>(arming_.refusals(), 0xffffffffULL)));
  bus::set_text(s.reason(), arming_.last_reason());
  status_pub_.publish(s);
  last_status_ns_ = t_ns;
}

void MixerNode::publish_events(std::int64_t t_ns) {
  const auto events = arming_.take_events();
  for (const auto& e : events) {
    if (e.refused) {
      spdlog::warn("{}: {}", mixer::to_string(e.from), e.reason);
    } else if (e.to == mixer::ArmingState::kFailsafe || e.to == mixer::ArmingState::kKilled) {
      spdlog::warn("{} -> {}: {}", mixer::to_string(e.from), mixer::to_string(e.to), e.reason);
    } else {
      spdlog::info("{} -> {}: {}", mixer::to_string(e.from), mixer::to_string(e.to), e.reason);
    }
  }
  // One actuators/status per tick with events, carrying the newest (status is keep-last).
  if (!events.empty()) publish_status(t_ns);
}

void MixerNode::write_pwm(const std::array<std::optional<double>, 4>& omega) {
  if (!pwm_) return;
  pwm::DutyNs duty{};
  for (std::size_t i = 0; i < 4; ++i) duty[i] = static_cast<std::uint64_t>(std::llround(pulse_us(omega[i]) * 1e3));
  try {
    pwm_->write(duty);
  } catch (const pwm::PwmError& e) {
    ++stats_.pwm_errors;
    spdlog::error("PWM write failed: {}", e.what());
  }
}

void MixerNode::output_stopped(std::int64_t t_ns) {
  if (dds_out_) {
    msg::MotorCommand m;
    m.timestamp_sample(static_cast<std::uint64_t>(t_ns));
    m.timestamp(static_cast<std::uint64_t>(t_ns));
    m.omega({0.0, 0.0, 0.0, 0.0});
    m.armed(false);
    motors_pub_.publish(m);
    ++stats_.motor_commands;
  }
  write_pwm({std::nullopt, std::nullopt, std::nullopt, std::nullopt});
}

void MixerNode::output_mix(std::int64_t t_ns, const Wrench& w, std::uint64_t timestamp_sample) {
  const mixer::Allocation& a = mixer_.allocate(w);  // w is finite: checked or built here
  if (dds_out_) {
    msg::MotorCommand m;
    m.timestamp_sample(timestamp_sample);
    m.timestamp(static_cast<std::uint64_t>(t_ns));
    m.omega({a.omega(0), a.omega(1), a.omega(2), a.omega(3)});
    m.armed(true);
    motors_pub_.publish(m);
    ++stats_.motor_commands;
  }
  write_pwm({a.omega(0), a.omega(1), a.omega(2), a.omega(3)});
  msg::AllocationStatus s;
  s.timestamp_sample(timestamp_sample);
  s.timestamp(static_cast<std::uint64_t>(t_ns));
  std::array<std::uint8_t, 4> lim{};
  std::array<double, 4> un{};
  for (std::size_t i = 0; i < 4; ++i) {
    const auto l = a.saturation.limit[i];
    lim[i] = l == mixer::AxisLimit::kFree ? msg::ALLOC_FREE
                                          : (l == mixer::AxisLimit::kUpper ? msg::ALLOC_UPPER : msg::ALLOC_LOWER);
    un[i] = a.saturation.unallocated(static_cast<int>(i));
  }
  s.limit(lim);
  s.unallocated(un);
  s.saturated(std::any_of(lim.begin(), lim.end(), [](std::uint8_t l) { return l != msg::ALLOC_FREE; }));
  alloc_pub_.publish(s);
}

void MixerNode::step(std::int64_t t_ns, const runtime::LoopStats& loop) {
  now_ns_ = t_ns;
  safety_sub_.poll();
  wrench_sub_.poll();
  arming_sub_.poll();  // after the wrenches: an ARM sees the wrench of the same tick
  arming_.update(t_ns);

  switch (arming_.state()) {
    case mixer::ArmingState::kArmed:
      output_mix(t_ns, *wrench_, wrench_ts_);  // ARMED implies a valid wrench at arming
      break;
    case mixer::ArmingState::kFailsafe: {
      const double t_fs = static_cast<double>(t_ns - arming_.entered_ns()) * 1e-9;  // s
      if (const auto u1 = descent_.thrust(t_fs)) {
        Wrench w;
        w.u1 = *u1;
        w.tau_B = (arming_.wrench_fresh(t_ns) && wrench_) ? wrench_->tau_B : Vector3d::Zero();
        output_mix(t_ns, w, static_cast<std::uint64_t>(t_ns));
      } else {
        arming_.descent_complete(t_ns);
        output_stopped(t_ns);
      }
      break;
    }
    default: output_stopped(t_ns);
  }
  publish_events(t_ns);
  if (!last_status_ns_ || t_ns - *last_status_ns_ >= to_ns(cfg_.status_period_s)) publish_status(t_ns);

  const bool recent_reject = last_reject_ns_ && t_ns - *last_reject_ns_ < to_ns(cfg_.command_timeout_s);
  const bool degraded = recent_reject || stats_.pwm_errors > 0 || arming_.state() == mixer::ArmingState::kFailsafe ||
                        arming_.state() == mixer::ArmingState::kKilled;
  heartbeat_.update(t_ns, loop, degraded ? runtime::Health::kDegraded : runtime::Health::kOk, stats_.rejected_wrenches);
}

void MixerNode::stop(std::int64_t t_ns, const runtime::LoopStats& loop) {
  output_stopped(t_ns);
  motors_pub_.flush(std::chrono::milliseconds(200));
  heartbeat_.publish_stopping(t_ns, loop, stats_.rejected_wrenches);
}

}  // namespace antiswing::mixer_node
