#pragma once
/// A simulation scenario (config/scenarios/*.yaml): which vehicle, how long, at which
/// rate, from which state, toward which set-point, with which disturbance timeline
/// and sensor settings. Loading happens in callers (antiswing::config::load_file).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "antiswing/config/schema.hpp"
#include "antiswing/math/types.hpp"
#include "antiswing/simulator/disturbance.hpp"
#include "antiswing/simulator/sensors.hpp"

namespace antiswing::sim {

struct InitialState {
  std::array<double, 3> p_WB{0.0, 0.0, 1.0};       ///< m, world
  std::array<double, 3> v_WB{0.0, 0.0, 0.0};       ///< m/s, world
  std::array<double, 3> euler_deg{0.0, 0.0, 0.0};  ///< phi, theta, psi, deg
  std::array<double, 2> alpha_deg{0.0, 0.0};       ///< alpha_x, alpha_y, deg
  std::array<double, 2> alpha_rate_deg{0.0, 0.0};  ///< deg/s
};
void visit_config(config::Visitor& v, InitialState& s);

struct ScenarioSetpoint {
  std::array<double, 3> p_WB{0.0, 0.0, 1.0};  ///< m, world
  double psi_deg = 0.0;                       ///< deg
};
void visit_config(config::Visitor& v, ScenarioSetpoint& s);

struct Scenario {
  std::string name = "hover";
  std::string description;
  /// true: an evaluation scenario; false: for tuning only (never report results on it).
  bool evaluation = true;
  std::string vehicle = "config/vehicle/q450.yaml";  ///< relative to the repository root
  double duration = 20.0;                            ///< s
  double sim_rate_hz = 1000.0;                       ///< RK4 rate, Hz
  std::uint64_t seed = 1;                            ///< default seed (runs may override it)
  bool payload_attached = true;                      ///< payload on the cable at t = 0
  InitialState initial;
  ScenarioSetpoint setpoint;
  std::vector<TimelineEvent> events;
  SensorConfig sensors;
  /// Delay of the rotor-speed command path (controller -> mixer -> ESC), s: a command given
  /// to Simulation::step at t acts on the plant from t + command_latency on.
  double command_latency = 0.0;

  /// The initial state as State8 (rad).
  State8 initial_state() const;
  /// The set-point as math Setpoint (rad).
  Setpoint target() const;
  /// Throws config::RuleViolation (a std::invalid_argument) when settings are inconsistent
  /// (a sensor faster than the simulation).
  void check() const;
};
void visit_config(config::Visitor& v, Scenario& s);
/// The cross-key rules (check()), run by config::load_file: a bad file exits 2 with one line.
void check_config(const Scenario& s);

}  // namespace antiswing::sim
