#include "antiswing/controller_node/controller_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "antiswing/bus/text.hpp"
#include "antiswing/config/yaml_loader.hpp"

namespace antiswing::controller_node {
namespace {

namespace fs = std::filesystem;

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

template <std::size_t N>
bool all_finite(const std::array<double, N>& a) {
  return std::all_of(a.begin(), a.end(), [](double v) { return std::isfinite(v); });
}

State8 to_state(const msg::VehicleState& s) {
  State8 x;
  for (int i = 0; i < 8; ++i) {
    x.q(i) = s.q()[static_cast<std::size_t>(i)];
    x.qd(i) = s.qd()[static_cast<std::size_t>(i)];
  }
  return x;
}

}  // namespace

namespace {
/// Every controller setting the node accepts and the law its gains file must feed.
constexpr std::array<std::pair<std::string_view, control::ControllerType>, 5> kSettings{
    {{"anti_swing", control::ControllerType::kAntiSwing},
     {"anti_swing_thesis", control::ControllerType::kAntiSwing},
     {"anti_swing_no_gamma", control::ControllerType::kAntiSwing},
     {"adaptive_baseline", control::ControllerType::kAdaptiveBaseline},
     {"pid", control::ControllerType::kPid}}};
}  // namespace

const std::vector<std::string>& controller_names() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> n;
    n.reserve(kSettings.size());
    for (const auto& s : kSettings) n.emplace_back(s.first);
    return n;
  }();
  return kNames;
}

void visit_config(config::Visitor& v, ControllerNodeConfig& c) {
  using config::field;
  v.choice("controller", c.controller, controller_names(), "controller setting; reported as controller_id");
  field(v, "controller_file", c.controller_file,
        "gains file (ControllerConfig, type must match the controller's law); relative paths: to this file's "
        "directory first, then to the repository root");
  field(v, "rate_hz", c.rate_hz, {.unit = "Hz", .min = 10.0, .max = 2000.0, .description = "loop rate"});
  field(v, "state_timeout_s", c.state_timeout_s,
        {.unit = "s", .min = 0.005, .max = 5.0, .description = "no accepted vehicle/state for this long: stale"});
  field(v, "min_dt_s", c.min_dt_s,
        {.unit = "s",
         .min = 0.00001,
         .max = 0.01,
         .description = "lower bound of the control dt: a state closer than this to the last accepted one is skipped"});
  field(v, "max_dt_s", c.max_dt_s,
        {.unit = "s", .min = 0.0005, .max = 0.1, .description = "upper clamp of the control dt from timestamp_sample"});
  field(v, "max_future_s", c.max_future_s,
        {.unit = "s",
         .min = 0.0,
         .max = 1.0,
         .description = "a vehicle/state stamped further ahead of the node clock is rejected"});
  field(v, "max_age_s", c.max_age_s,
        {.unit = "s",
         .min = 0.001,
         .max = 10.0,
         .description = "a vehicle/state stamped further behind the node clock is rejected"});
  field(v, "failsafe_descent_rate", c.failsafe_descent_rate,
        {.unit = "m/s", .min = 0.05, .max = 2.0, .description = "FAILSAFE: descent rate of the z set-point ramp"});
  field(v, "failsafe_landing_height", c.failsafe_landing_height,
        {.unit = "m", .min = -10.0, .max = 10.0, .description = "FAILSAFE: z (world, up) where the ramp stops"});
  field(v, "hover_p_WB", c.hover_p_WB,
        {.unit = "m",
         .min = -100.0,
         .max = 100.0,
         .description = "position set-point (W) until one arrives on setpoint"});
  field(v, "hover_psi", c.hover_psi,
        {.unit = "rad", .min = -3.1416, .max = 3.1416, .description = "yaw set-point until one arrives on setpoint"});
  field(v, "use_allocation_status", c.use_allocation_status,
        "anti-windup: pass the per-axis limits of actuators/allocation to the controller");
  field(v, "rest_until_armed", c.rest_until_armed,
        "reset the core before every update unless actuators/status reports ARMED, so that nothing is "
        "integrated or adapted on the ground or in the mixer's own failsafe descent; false: always integrate (a "
        "bench without a mixer)");
  field(v, "plausibility", c.plausibility, "the gate on vehicle/state before the law (|value| <= limit)");
  field(v, "max_thrust_n", c.max_thrust_n,
        {.unit = "N", .min = 1.0, .max = 1000.0, .description = "a computed abs(u1) above this is not published"});
  field(v, "max_torque_nm", c.max_torque_nm,
        {.unit = "N m", .min = 0.01, .max = 100.0, .description = "a computed abs(tau_i) above this is not published"});
  field(v, "status_period_s", c.status_period_s,
        {.unit = "s", .min = 0.01, .max = 60.0, .description = "component/status heartbeat period"});
  field(v, "log_period_s", c.log_period_s,
        {.unit = "s", .min = 0.0, .max = 3600.0, .description = "at most one rejection warning per period"});
}

control::FlightRulesParams flight_rules_params(const ControllerNodeConfig& c) {
  control::FlightRulesParams p;
  p.rate_hz = c.rate_hz;
  p.state_timeout_s = c.state_timeout_s;
  p.min_dt_s = c.min_dt_s;
  p.max_dt_s = c.max_dt_s;
  p.max_future_s = c.max_future_s;
  p.max_age_s = c.max_age_s;
  p.failsafe_descent_rate = c.failsafe_descent_rate;
  p.failsafe_landing_height = c.failsafe_landing_height;
  p.limits = c.plausibility;
  p.outputs.thrust_n = c.max_thrust_n;
  p.outputs.torque_nm = c.max_torque_nm;
  return p;
}

control::ControllerType law_of(const std::string& controller) {
  for (const auto& s : kSettings)
    if (s.first == controller) return s.second;
  throw std::invalid_argument("unknown controller setting '" + controller + "'");
}

std::string resolve_controller_file(const std::string& file, const std::string& node_config_file,
                                    const std::string& repo_root) {
  return config::resolve_relative_file("controller_file", file, node_config_file, repo_root);
}

control::ControllerConfig load_gains(const ControllerNodeConfig& cfg, const std::string& resolved_file) {
  auto gains = config::load_file<control::ControllerConfig>(resolved_file);
  const control::ControllerType law = law_of(cfg.controller);
  if (gains.type != law) {
    throw config::ConfigError(resolved_file + ": key 'type': value '" + control::to_string(gains.type) +
                              "': expected '" + control::to_string(law) + "' (the law of controller '" +
                              cfg.controller + "')");
  }
  try {
    (void)control::make_controller(cfg.controller, gains);
  } catch (const std::invalid_argument& e) {
    throw config::ConfigError(resolved_file + ": key '" + control::to_string(law) +
                              "': value '<gains>': expected gains the controller accepts (" + e.what() + ")");
  }
  return gains;
}

ControllerSetup load_controller_setup(const std::string& config_file, const std::string& repo_root) {
  ControllerSetup s;
  if (config_file.empty()) {
    config::validate(s.cfg, "<defaults>");
  } else {
    s.cfg = config::load_file<ControllerNodeConfig>(config_file);
  }
  s.gains_file = resolve_controller_file(s.cfg.controller_file, config_file, repo_root);
  s.gains = load_gains(s.cfg, s.gains_file);
  return s;
}

ControllerNode::ControllerNode(bus::Bus& bus, const ControllerNodeConfig& cfg, const control::ControllerConfig& gains)
    : ControllerNode(bus, cfg, control::make_controller(cfg.controller, gains)) {}

ControllerNode::ControllerNode(bus::Bus& bus, const ControllerNodeConfig& cfg,
                               std::unique_ptr<control::Controller> controller)
    : cfg_(cfg),
      controller_(std::move(controller)),
      rules_(flight_rules_params(cfg)),
      state_sub_(bus.subscriber(bus::topics::kVehicleState)),
      setpoint_sub_(bus.subscriber(bus::topics::kSetpoint)),
      safety_sub_(bus.subscriber(bus::topics::kSafetyStatus)),
      allocation_sub_(bus.subscriber(bus::topics::kAllocation)),
      mixer_sub_(bus.subscriber(bus::topics::kMixerStatus)),
      wrench_pub_(bus.publisher(bus::topics::kControlWrench)),
      status_pub_(bus.publisher(bus::topics::kControlStatus)),
      heartbeat_(bus, "controller", cfg.rate_hz, cfg.status_period_s) {
  if (!controller_) throw std::invalid_argument("ControllerNode: no controller");
  setpoint_.p_WB = Vector3d(cfg_.hover_p_WB[0], cfg_.hover_p_WB[1], cfg_.hover_p_WB[2]);
  setpoint_.psi = cfg_.hover_psi;
  core_sp_ = setpoint_;
}

runtime::Health ControllerNode::health() const {
  const bool recent_reject = last_reject_t_ns_ && now_ns_ - *last_reject_t_ns_ < to_ns(cfg_.state_timeout_s);
  return (rules_.stale() || recent_reject) ? runtime::Health::kDegraded : runtime::Health::kOk;
}

void ControllerNode::poll_inputs(std::int64_t t_ns) {
  if (safety_sub_.poll() > 0) {
    const Mode before = rules_.mode();
    const bool reset = rules_.safety(safety_sub_.latest().state());
    if (rules_.mode() != before)
      spdlog::warn("safety/status: {} -> {}", control::to_string(before), control::to_string(rules_.mode()));
    if (reset) controller_->reset();
  }
  if (setpoint_sub_.poll() > 0) {
    const msg::Setpoint& s = setpoint_sub_.latest();
    if (all_finite(s.p_WB()) && std::isfinite(s.psi())) {
      setpoint_.p_WB = Vector3d(s.p_WB()[0], s.p_WB()[1], s.p_WB()[2]);
      setpoint_.psi = s.psi();
    } else {
      ++stats_.rejected_setpoints;
      reject(t_ns, "non-finite setpoint", s.timestamp_sample());
    }
  }
  if (allocation_sub_.poll() > 0 && cfg_.use_allocation_status) {
    const auto& l = allocation_sub_.latest().limit();
    sat_.roll_pitch = l[0] != msg::ALLOC_FREE || l[1] != msg::ALLOC_FREE;
    sat_.yaw = l[2] != msg::ALLOC_FREE;
    sat_.thrust = l[3] != msg::ALLOC_FREE;
    sat_t_ns_ = t_ns;
  }
  if (mixer_sub_.poll() > 0) mixer_armed_ = mixer_sub_.latest().state() == msg::MIXER_ARMED;
  // An allocation report older than the state timeout no longer describes the rotors.
  if (sat_.any() && t_ns - sat_t_ns_ > to_ns(cfg_.state_timeout_s)) sat_ = {};
}

void ControllerNode::reject(std::int64_t t_ns, const char* what, std::uint64_t timestamp_sample) {
  last_reject_t_ns_ = t_ns;
  if (!last_log_t_ns_ || t_ns - *last_log_t_ns_ >= to_ns(cfg_.log_period_s)) {
    spdlog::warn("rejected {} (timestamp_sample {} ns); {} similar suppressed; {} rejected inputs in total", what,
                 timestamp_sample, suppressed_logs_, stats_.rejected_inputs());
    last_log_t_ns_ = t_ns;
    suppressed_logs_ = 0;
  } else {
    ++suppressed_logs_;
  }
  publish_status(t_ns, timestamp_sample);
}

void ControllerNode::handle_state(std::int64_t t_ns, const msg::VehicleState& s) {
  ++stats_.states_received;
  const std::uint64_t ts = s.timestamp_sample();
  const State8 x = to_state(s);
  const control::StateDecision d = rules_.on_state(t_ns, ts, x, s.valid(), setpoint_);
  switch (d.verdict) {
    case control::StateVerdict::kAccepted: break;
    case control::StateVerdict::kDuplicate:
      ++stats_.duplicates;  // the same sample again: not new, not re-used
      return;
    case control::StateVerdict::kTooSoon: ++stats_.too_soon; return;
    default:
      ++stats_.rejected_states;
      if (d.verdict == control::StateVerdict::kImplausible) ++stats_.implausible_states;
      if (d.verdict == control::StateVerdict::kFuture || d.verdict == control::StateVerdict::kTooOld)
        ++stats_.stamp_rejections;
      reject(t_ns, control::to_string(d.verdict), ts);
      return;
  }
  ++stats_.states_accepted;
  if (d.dt_clamped) ++stats_.dt_clamped;
  if (d.fresh_again) spdlog::info("vehicle/state fresh again");
  if (d.failsafe_latched) {
    const auto& h = *rules_.failsafe_hold();
    spdlog::warn("FAILSAFE: holding x {:.3f} y {:.3f} m, descending from z {:.3f} m at {} m/s to {} m", h.p_WB.x(),
                 h.p_WB.y(), h.p_WB.z(), cfg_.failsafe_descent_rate, cfg_.failsafe_landing_height);
  }
  if (!d.step_core) return;  // KILL: the kill wrench is published every tick; the core rests

  core_sp_ = d.setpoint;
  last_dt_ = d.dt;
  if (cfg_.rest_until_armed && !mixer_armed_) {
    controller_->reset();  // the rotors do not act on this error: nothing to integrate or adapt
    ++stats_.rested_updates;
  }
  const auto w = controller_->update(x, core_sp_, d.dt, sat_);
  if (!w) {
    ++stats_.core_rejections;
    reject(t_ns, "update (the controller refused the state, set-point or dt)", ts);
    return;
  }
  const control::ControllerStatus cs = controller_->status();
  if (!control::plausible(*w, rules_.params().outputs) || !control::finite(cs)) {
    ++stats_.rejected_outputs;
    controller_->reset();  // whatever made the output absurd is inside the core: start it afresh
    spdlog::error(
        "computed wrench u1 {} tau_B [{} {} {}] or its status is non-finite or absurd: not published, "
        "core reset ({} so far)",
        w->u1, w->tau_B.x(), w->tau_B.y(), w->tau_B.z(), stats_.rejected_outputs);
    reject(t_ns, "controller output", ts);
    return;
  }
  msg::ControlWrench out;
  out.timestamp_sample(ts);
  out.timestamp(static_cast<std::uint64_t>(t_ns));
  out.u1(w->u1);
  out.tau_B({w->tau_B.x(), w->tau_B.y(), w->tau_B.z()});
  bus::set_text(out.controller_id(), cfg_.controller);
  wrench_pub_.publish(out);
  ++stats_.wrenches;
  publish_status(t_ns, ts);
}

void ControllerNode::publish_status(std::int64_t t_ns, std::uint64_t timestamp_sample) {
  const control::ControllerStatus c = controller_->status();
  if (!control::finite(c)) return;  // never published; counted where the output was checked
  msg::ControllerStatus s;
  s.timestamp_sample(timestamp_sample);
  s.timestamp(static_cast<std::uint64_t>(t_ns));
  s.rho(c.rho);
  s.kappa_hat({c.kappa_hat[0], c.kappa_hat[1], c.kappa_hat[2]});
  s.gamma(c.gamma);
  s.r_norm(c.r_norm);
  s.xi_norm(c.xi_norm);
  s.cable_length(c.cable_length);
  s.saturated(sat_.any());
  s.rejected_inputs(static_cast<std::uint32_t>(std::min<std::uint64_t>(stats_.rejected_inputs(), 0xffffffffULL)));
  s.mode(static_cast<std::uint8_t>(rules_.mode()));
  s.stale(rules_.stale());
  bus::set_text(s.controller_id(), cfg_.controller);
  status_pub_.publish(s);
}

void ControllerNode::publish_kill(std::int64_t t_ns) {
  msg::ControlWrench out;
  out.timestamp_sample(static_cast<std::uint64_t>(t_ns));
  out.timestamp(static_cast<std::uint64_t>(t_ns));
  out.u1(0.0);
  out.tau_B({0.0, 0.0, 0.0});
  bus::set_text(out.controller_id(), "kill");
  wrench_pub_.publish(out);
  ++stats_.wrenches;
}

void ControllerNode::step(std::int64_t t_ns, const runtime::LoopStats& loop) {
  now_ns_ = t_ns;
  poll_inputs(t_ns);
  if (state_sub_.poll() > 0) handle_state(t_ns, state_sub_.latest());
  if (rules_.update(t_ns)) {
    ++stats_.stale_episodes;
    spdlog::warn("vehicle/state stale: none accepted for {:.3f} s; no wrench until a fresh one",
                 static_cast<double>(rules_.silence_ns(t_ns)) * 1e-9);
    publish_status(t_ns, rules_.last_stamp());
  }
  if (rules_.mode() == Mode::kKill) publish_kill(t_ns);
  heartbeat_.update(t_ns, loop, health(), stats_.rejected_inputs());
}

void ControllerNode::stop(std::int64_t t_ns, const runtime::LoopStats& loop) {
  heartbeat_.publish_stopping(t_ns, loop, stats_.rejected_inputs());
}

}  // namespace antiswing::controller_node
