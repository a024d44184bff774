#include "antiswing/simulator/scenario.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "antiswing/math/rotation.hpp"

namespace antiswing::sim {

void visit_config(config::Visitor& v, InitialState& s) {
  using config::field;
  field(v, "p_WB", s.p_WB, {.unit = "m", .min = -100.0, .max = 100.0, .description = "vehicle position, world"});
  field(v, "v_WB", s.v_WB, {.unit = "m/s", .min = -20.0, .max = 20.0, .description = "vehicle velocity, world"});
  field(v, "euler_deg", s.euler_deg,
        {.unit = "deg", .min = -180.0, .max = 180.0, .description = "roll, pitch, yaw (Z-Y-X, thesis eq. 2.2)"});
  field(v, "alpha_deg", s.alpha_deg,
        {.unit = "deg", .min = -80.0, .max = 80.0, .description = "swing angles alpha_x, alpha_y (docs/model.md)"});
  field(v, "alpha_rate_deg", s.alpha_rate_deg,
        {.unit = "deg/s", .min = -1000.0, .max = 1000.0, .description = "swing rates"});
}

void visit_config(config::Visitor& v, ScenarioSetpoint& s) {
  using config::field;
  field(v, "p_WB", s.p_WB, {.unit = "m", .min = -100.0, .max = 100.0, .description = "desired position, world"});
  field(v, "psi_deg", s.psi_deg, {.unit = "deg", .min = -180.0, .max = 180.0, .description = "desired yaw"});
}

void visit_config(config::Visitor& v, Scenario& s) {
  using config::field;
  field(v, "name", s.name, "scenario name (used in reports)");
  field(v, "description", s.description, "what the scenario reproduces");
  field(v, "evaluation", s.evaluation, "true: evaluation scenario; false: tuning only");
  field(v, "vehicle", s.vehicle, "vehicle parameter file, relative to the repository root");
  field(v, "duration", s.duration, {.unit = "s", .min = 0.01, .max = 3600.0, .description = "simulated time"});
  field(v, "sim_rate_hz", s.sim_rate_hz,
        {.unit = "Hz", .min = 50.0, .max = 20000.0, .description = "fixed RK4 step rate"});
  field(v, "seed", s.seed, {.description = "default random seed"});
  field(v, "payload_attached", s.payload_attached, "payload on the cable at t = 0");
  field(v, "initial", s.initial, "initial state");
  field(v, "setpoint", s.setpoint, "position and yaw set-point");
  config::list(v, "events", s.events, "disturbance timeline");
  field(v, "sensors", s.sensors, "sensor models");
  field(v, "command_latency", s.command_latency,
        {.unit = "s", .min = 0.0, .max = 1.0, .description = "delay of the rotor command path (controller to ESC)"});
}

State8 Scenario::initial_state() const {
  State8 s;
  for (int i = 0; i < 3; ++i) {
    s.q[i] = initial.p_WB[static_cast<std::size_t>(i)];
    s.qd[i] = initial.v_WB[static_cast<std::size_t>(i)];
    s.q[3 + i] = initial.euler_deg[static_cast<std::size_t>(i)] * math::kDegToRad;
  }
  for (int i = 0; i < 2; ++i) {
    s.q[6 + i] = initial.alpha_deg[static_cast<std::size_t>(i)] * math::kDegToRad;
    s.qd[6 + i] = initial.alpha_rate_deg[static_cast<std::size_t>(i)] * math::kDegToRad;
  }
  return s;
}

Setpoint Scenario::target() const {
  Setpoint sp;
  sp.p_WB = Vector3d(setpoint.p_WB[0], setpoint.p_WB[1], setpoint.p_WB[2]);
  sp.psi = setpoint.psi_deg * math::kDegToRad;
  return sp;
}

void Scenario::check() const {
  auto faster = [&](const char* sensor, bool enabled, double rate) {
    if (enabled && rate > sim_rate_hz)
      throw config::RuleViolation(std::string("sensors.") + sensor + ".rate_hz", fmt::format("{}", rate),
                                  fmt::format("at most sim_rate_hz ({} Hz)", sim_rate_hz));
  };
  faster("mocap", sensors.mocap.enabled, sensors.mocap.rate_hz);
  faster("imu", sensors.imu.enabled, sensors.imu.rate_hz);
  faster("swing", sensors.swing.enabled, sensors.swing.rate_hz);
}

void check_config(const Scenario& s) { s.check(); }

}  // namespace antiswing::sim
