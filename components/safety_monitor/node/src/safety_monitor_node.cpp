#include "antiswing/safety_monitor/safety_monitor_node.hpp"

#include "antiswing/config/yaml_loader.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>

namespace antiswing::safety_monitor {
namespace {

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

const char* mixer_state_name(std::uint8_t s) {
  switch (s) {
    case 0: return "DISARMED";
    case 1: return "ARMED";
    case 2: return "FAILSAFE";
    case 3: return "KILLED";
  }
  return "?";
}

}  // namespace

SafetyMonitorConfig load_safety_monitor_config(const std::string& config_file) {
  struct {
    SafetyMonitorConfig cfg;
  } s;
  if (config_file.empty()) {
    config::validate(s.cfg, "<defaults>");
  } else {
    s.cfg = config::load_file<SafetyMonitorConfig>(config_file);
  }
  safety::check(s.cfg.rules, config_file.empty() ? std::string("<defaults>") : config_file);
  return s.cfg;
}

void visit_config(config::Visitor& v, SafetyMonitorConfig& c) {
  using config::field;
  field(v, "rate_hz", c.rate_hz,
        {.unit = "Hz", .min = 10.0, .max = 2000.0, .description = "loop rate (rule evaluation)"});
  field(v, "publish_period_s", c.publish_period_s,
        {.unit = "s",
         .min = 0.001,
         .max = 1.0,
         .description = "safety/status published at least this often (and on every transition)"});
  field(v, "status_period_s", c.status_period_s,
        {.unit = "s", .min = 0.01, .max = 60.0, .description = "component/status heartbeat period"});
  safety::visit_config(v, c.rules);
}

void MonitorInputs::clear() {
  states.clear();
  swings.clear();
  poses.clear();
  setpoints.clear();
  allocations.clear();
  heartbeats.clear();
  mixers.clear();
  generic.clear();
  readers.fill(std::nullopt);
}

SafetyMonitorNode::SafetyMonitorNode(MonitorPorts& ports, const SafetyMonitorConfig& cfg, runtime::Clock* clock)
    : ports_(ports), cfg_(cfg), clock_(clock), engine_(cfg.rules) {}

void SafetyMonitorNode::feed(std::int64_t t_ns) {
  // Statuses first: a sample that arrived after a deadline miss ends it.
  for (std::size_t i = 0; i < safety::kTopicCount; ++i) {
    if (inputs_.readers[i]) engine_.on_reader_status(t_ns, static_cast<safety::WatchedTopic>(i), *inputs_.readers[i]);
  }
  for (const auto& s : inputs_.states) engine_.on_state(t_ns, s);
  for (const auto& s : inputs_.swings) engine_.on_swing(t_ns, s);
  for (const auto& s : inputs_.poses) engine_.on_pose(t_ns, s);
  for (const auto& s : inputs_.setpoints) engine_.on_setpoint(t_ns, s);
  for (const auto& s : inputs_.allocations) engine_.on_allocation(t_ns, s);
  for (const auto& s : inputs_.heartbeats) {
    spdlog::debug("component/status: {} health {}", s.name, s.health);
    engine_.on_heartbeat(t_ns, s);
  }
  for (const auto& [topic, s] : inputs_.generic) engine_.on_generic(t_ns, topic, s);
  for (const auto& s : inputs_.mixers) {
    engine_.on_mixer(t_ns, s);
    if (mixer_state_ != s.state) {
      spdlog::info("mixer (actuators/status): {} -> {}", mixer_state_ ? mixer_state_name(*mixer_state_) : "unknown",
                   mixer_state_name(s.state));
      mixer_state_ = s.state;
    }
  }
}

void SafetyMonitorNode::publish(std::int64_t t_ns) {
  ports_.publish(t_ns, decision_);
  ++published_;
  last_publish_ns_ = t_ns;
}

void SafetyMonitorNode::step(std::int64_t tick_ns, const runtime::LoopStats& loop) {
  inputs_.clear();
  ports_.read(inputs_);
  const std::int64_t t_ns = clock_ != nullptr ? std::max(tick_ns, clock_->now_ns()) : tick_ns;
  const std::uint64_t bad_before = decision_.non_finite_samples;
  feed(t_ns);
  decision_ = engine_.update(t_ns);
  if (decision_.non_finite_samples > bad_before) {
    spdlog::warn("{} sample(s) with NaN/inf ignored ({} in total)", decision_.non_finite_samples - bad_before,
                 decision_.non_finite_samples);
  }
  if (decision_.transitioned) {
    const auto level = decision_.state >= safety::SafetyState::kFailsafe ? spdlog::level::err : spdlog::level::warn;
    spdlog::log(level, "safety {} -> {} (rules 0x{:03x}, cause 0x{:03x}): {}", safety::state_name(decision_.previous),
                safety::state_name(decision_.state), decision_.violated, decision_.cause,
                decision_.reason.empty() ? "all rules hold" : decision_.reason);
  }
  if (decision_.transitioned || !last_publish_ns_ || t_ns - *last_publish_ns_ >= to_ns(cfg_.publish_period_s)) {
    publish(t_ns);
  }
  if (!last_heartbeat_ns_ || t_ns - *last_heartbeat_ns_ >= to_ns(cfg_.status_period_s)) {
    ports_.heartbeat({t_ns, loop, cfg_.rate_hz, 0, decision_.non_finite_samples}, false);
    last_heartbeat_ns_ = t_ns;
  }
}

void SafetyMonitorNode::stop(std::int64_t t_ns, const runtime::LoopStats& loop) {
  ports_.heartbeat({t_ns, loop, cfg_.rate_hz, 3, decision_.non_finite_samples}, true);
}

}  // namespace antiswing::safety_monitor
