#include "antiswing/safety/config.hpp"

#include <fmt/format.h>

#include <set>
#include <stdexcept>

namespace antiswing::safety {
namespace {

using config::field;

const std::vector<std::string>& severity_names() {
  static const std::vector<std::string> kNames{"warning", "failsafe", "kill"};
  return kNames;
}

void visit_common(config::Visitor& v, RuleCommon& c) {
  field(v, "enabled", c.enabled, "evaluate this rule");
  v.choice("severity", c.severity, severity_names(), "state the rule asks for while active");
  field(v, "trigger_time_s", c.trigger_time_s,
        {.unit = "s", .min = 0.0, .max = 60.0, .description = "the violation must persist this long to activate"});
  field(v, "clear_time_s", c.clear_time_s,
        {.unit = "s",
         .min = 0.0,
         .max = 600.0,
         .description = "below the clear threshold this long to release (the rule's dwell)"});
  field(v, "armed_only", c.armed_only, "evaluate only while actuators/status says ARMED or FAILSAFE");
}

void fail(const std::string& origin, const std::string& key, const std::string& value, const std::string& what) {
  throw config::ConfigError(fmt::format("{}: key '{}': value '{}': expected {}", origin, key, value, what));
}

}  // namespace

const char* state_name(SafetyState s) {
  switch (s) {
    case SafetyState::kNominal: return "NOMINAL";
    case SafetyState::kWarning: return "WARNING";
    case SafetyState::kFailsafe: return "FAILSAFE";
    case SafetyState::kKill: return "KILL";
  }
  return "?";
}

SafetyState severity_from_name(const std::string& name) {
  if (name == "warning") return SafetyState::kWarning;
  if (name == "failsafe") return SafetyState::kFailsafe;
  if (name == "kill") return SafetyState::kKill;
  throw std::invalid_argument("unknown severity '" + name + "' (warning, failsafe, kill)");
}

void visit_config(config::Visitor& v, WatchedComponent& c) {
  field(v, "name", c.name, "ComponentStatus.name of the component");
  field(
      v, "timeout_s", c.timeout_s,
      {.unit = "s", .min = 0.05, .max = 600.0, .description = "no component/status heartbeat for this long: missing"});
}

void visit_config(config::Visitor& v, SafetyConfig& c) {
  field(v, "min_dwell_s", c.min_dwell_s,
        {.unit = "s",
         .min = 0.0,
         .max = 600.0,
         .description = "a state is kept at least this long before a less severe one (escalation is immediate)"});
  field(v, "startup_grace_s", c.startup_grace_s,
        {.unit = "s",
         .min = 0.0,
         .max = 600.0,
         .description = "topics and heartbeats never seen count as missing only after this time from start"});
  field(v, "latch_kill", c.latch_kill, "KILL is kept until the monitor restarts");

  v.section("geofence", "vehicle position (vehicle/state, mocap/pose) outside a box in W", [&c](config::Visitor& s) {
    visit_common(s, c.geofence.common);
    field(s, "min_W", c.geofence.min_W, {.unit = "m", .min = -1000.0, .max = 1000.0, .description = "box corner, W"});
    field(s, "max_W", c.geofence.max_W, {.unit = "m", .min = -1000.0, .max = 1000.0, .description = "box corner, W"});
    field(s, "clear_margin_m", c.geofence.clear_margin_m,
          {.unit = "m", .min = 0.0, .max = 100.0, .description = "cleared when inside the box by this on every axis"});
  });
  v.section("tilt", "tilt of Z_B from vertical, acos(cos(phi) cos(theta)) (vehicle/state, mocap/pose)",
            [&c](config::Visitor& s) {
              visit_common(s, c.tilt.common);
              field(s, "limit_deg", c.tilt.limit_deg,
                    {.unit = "deg", .min = 1.0, .max = 180.0, .description = "limit"});
              field(s, "clear_deg", c.tilt.clear_deg,
                    {.unit = "deg", .min = 0.0, .max = 180.0, .description = "cleared below this (< limit_deg)"});
            });
  v.section("position_error", "|p_WB - setpoint| (once a set-point was received)", [&c](config::Visitor& s) {
    visit_common(s, c.position_error.common);
    field(s, "limit_m", c.position_error.limit_m, {.unit = "m", .min = 0.01, .max = 100.0, .description = "limit"});
    field(s, "clear_m", c.position_error.clear_m,
          {.unit = "m", .min = 0.0, .max = 100.0, .description = "cleared below this (< limit_m)"});
  });
  v.section("swing_angle",
            "payload swing angle sqrt(alpha_x^2 + alpha_y^2) (payload/swing, vehicle/state): human safety",
            [&c](config::Visitor& s) {
              visit_common(s, c.swing_angle.common);
              field(s, "limit_deg", c.swing_angle.limit_deg,
                    {.unit = "deg", .min = 1.0, .max = 90.0, .description = "limit"});
              field(s, "clear_deg", c.swing_angle.clear_deg,
                    {.unit = "deg", .min = 0.0, .max = 90.0, .description = "cleared below this (< limit_deg)"});
            });
  v.section("swing_rate", "payload swing rate sqrt(rate_x^2 + rate_y^2) (payload/swing, vehicle/state): human safety",
            [&c](config::Visitor& s) {
              visit_common(s, c.swing_rate.common);
              field(s, "limit_deg_s", c.swing_rate.limit_deg_s,
                    {.unit = "deg/s", .min = 1.0, .max = 3600.0, .description = "limit"});
              field(s, "clear_deg_s", c.swing_rate.clear_deg_s,
                    {.unit = "deg/s", .min = 0.0, .max = 3600.0, .description = "cleared below this (< limit_deg_s)"});
            });
  v.section("stale_data", "per topic: no new sample, sample too old, or DDS deadline missed (0 = not watched)",
            [&c](config::Visitor& s) {
              auto& r = c.stale_data;
              visit_common(s, r.common);
              const config::Meta m{
                  .unit = "s", .min = 0.0, .max = 60.0, .description = "stale after this; 0 = not watched"};
              field(s, "mocap_pose_s", r.mocap_pose_s, m);
              field(s, "imu_s", r.imu_s, m);
              field(s, "swing_s", r.swing_s, m);
              field(s, "vehicle_state_s", r.vehicle_state_s, m);
              field(s, "control_wrench_s", r.control_wrench_s, m);
              field(s, "motors_s", r.motors_s, m);
              field(s, "allocation_s", r.allocation_s, m);
              field(s, "check_sample_age", r.check_sample_age,
                    "also stale when now - timestamp_sample exceeds the timeout (monitor and publishers on one host)");
              field(s, "use_deadline_missed", r.use_deadline_missed,
                    "a DDS requested-deadline-missed with no sample since counts as stale");
            });
  v.section("liveness", "component/status heartbeats (missing, HEALTH_ERROR, HEALTH_STOPPING) and DDS liveliness",
            [&c](config::Visitor& s) {
              visit_common(s, c.liveness.common);
              config::list(s, "components", c.liveness.components, "components whose heartbeat is required");
              field(s, "use_dds_liveliness", c.liveness.use_dds_liveliness,
                    "a watched topic whose writers all lost liveliness (after it had one) violates");
            });
  v.section("estimator", "vehicle/state validity flags", [&c](config::Visitor& s) {
    visit_common(s, c.estimator.common);
    field(s, "require_pose_valid", c.estimator.require_pose_valid, "pose_valid = false violates too");
    field(s, "require_swing_valid", c.estimator.require_swing_valid, "swing_valid = false violates too");
  });
  v.section("non_finite", "NaN/inf in a watched field of any topic (the sample is counted and ignored)",
            [&c](config::Visitor& s) { visit_common(s, c.non_finite.common); });
  v.section("saturation", "actuators/allocation saturated without interruption", [&c](config::Visitor& s) {
    visit_common(s, c.saturation.common);
    field(s, "limit_s", c.saturation.limit_s,
          {.unit = "s", .min = 0.0, .max = 600.0, .description = "saturated longer than this violates"});
  });
}

void check(const SafetyConfig& c, const std::string& origin) {
  for (int i = 0; i < 3; ++i) {
    if (!(c.geofence.min_W[static_cast<std::size_t>(i)] < c.geofence.max_W[static_cast<std::size_t>(i)])) {
      fail(origin, fmt::format("geofence.min_W[{}]", i),
           fmt::format("{}", c.geofence.min_W[static_cast<std::size_t>(i)]),
           fmt::format("less than geofence.max_W[{}] ({})", i, c.geofence.max_W[static_cast<std::size_t>(i)]));
    }
  }
  const auto below = [&origin](const char* key, double clear, const char* lkey, double limit) {
    if (!(clear < limit)) fail(origin, key, fmt::format("{}", clear), fmt::format("less than {} ({})", lkey, limit));
  };
  below("tilt.clear_deg", c.tilt.clear_deg, "tilt.limit_deg", c.tilt.limit_deg);
  below("position_error.clear_m", c.position_error.clear_m, "position_error.limit_m", c.position_error.limit_m);
  below("swing_angle.clear_deg", c.swing_angle.clear_deg, "swing_angle.limit_deg", c.swing_angle.limit_deg);
  below("swing_rate.clear_deg_s", c.swing_rate.clear_deg_s, "swing_rate.limit_deg_s", c.swing_rate.limit_deg_s);
  std::set<std::string> names;
  for (std::size_t i = 0; i < c.liveness.components.size(); ++i) {
    const auto& n = c.liveness.components[i].name;
    const std::string key = fmt::format("liveness.components[{}].name", i);
    if (n.empty() || n.size() > 31) fail(origin, key, n, "a name of 1 to 31 characters");
    if (!names.insert(n).second) fail(origin, key, n, "a name not listed before");
  }
}

}  // namespace antiswing::safety
