#pragma once
/// One closed-loop flight in one process, without DDS: Simulation (plant + sensors) ->
/// StateSource -> controller core (at its own rate) -> mixer core (rotor limits,
/// desaturation) -> rotor commands, at the simulator rate. Three parts:
///  - ClosedLoop: the runner (simulation, scheduling of the controller, the mixer);
///  - MetricsAccumulator and divergence_reason (metrics.hpp): what a flight is judged by;
///  - run_closed_loop: a flight from start to end with its metrics and trace.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "antiswing/control/factory.hpp"
#include "antiswing/mixer/mixer.hpp"
#include "antiswing/simulator/scenario.hpp"
#include "antiswing/simulator/simulation.hpp"
#include "antiswing/simulator/vehicle_params.hpp"
#include "antiswing/tools/metrics.hpp"
#include "antiswing/tools/state_source.hpp"

namespace antiswing::tools {

/// Where the controller's state comes from (state_source.hpp, estimated_state_source.hpp).
enum class StateKind : std::uint8_t {
  kTruth = 0,      ///< DelayedTruthSource: the true state sampled and delayed as the sensors deliver it
  kEstimated = 1,  ///< EstimatedStateSource: the estimator core on the modelled sensor samples
};

struct RunOptions {
  double controller_rate_hz = 0.0;  ///< 0: the controller config's rate_hz
  double duration = 0.0;            ///< 0: the scenario's duration, s
  double trace_rate_hz = 100.0;     ///< rate of the recorded trace, Hz
  bool record_trace = true;
  /// The library default stays truth (tune, tests, benchmarks); `antiswing eval` defaults to estimated.
  StateKind state = StateKind::kTruth;
};

/// One row of the trace (true state, set-point errors).
struct TraceRow {
  double t = 0.0;                         ///< s
  Vector3d e_p = Vector3d::Zero();        ///< position error p - p_sp, m
  Vector3d att_deg = Vector3d::Zero();    ///< phi, theta, psi - psi_sp, deg
  Vector2d swing_deg = Vector2d::Zero();  ///< alpha_x, alpha_y, deg
  double u1 = 0.0;                        ///< commanded thrust, N
  double gamma = 0.0, kappa0 = 0.0, rho = 0.0;
};

struct RunResult {
  Metrics metrics;
  std::vector<TraceRow> trace;
};

/// The runner: the simulation stepped at its rate, the controller updated whenever its
/// period (1 / rate_hz) has elapsed on the newest state of the StateSource, its wrench
/// allocated by the mixer (saturation fed back to the controller), the rotor commands held
/// between updates. Deterministic for a seed.
class ClosedLoop {
 public:
  /// `scenario` as flown (its duration included); `rate_hz` the controller rate, Hz; `state`
  /// where the controller's state comes from.
  /// @throws std::invalid_argument if the controller rate exceeds the simulation rate,
  /// the gains are invalid, or the state source cannot run on the scenario's sensors.
  ClosedLoop(const sim::VehicleParams& vehicle, const sim::Scenario& scenario, const std::string& controller_name,
             const control::ControllerConfig& cfg, std::uint64_t seed, double rate_hz,
             StateKind state = StateKind::kTruth);

  /// Updates the controller if it is due, then advances the simulation by one step.
  void step();
  [[nodiscard]] bool done() const { return simulation_.done(); }
  [[nodiscard]] double time() const { return simulation_.time(); }  ///< s
  [[nodiscard]] const State8& truth() const { return simulation_.truth(); }
  [[nodiscard]] Vector4d rotor_speeds() const { return simulation_.plant().rotor_speeds(); }  ///< rad/s
  [[nodiscard]] const Vector4d& hover_rotor_speeds() const { return omega_hover_; }           ///< rad/s
  [[nodiscard]] const Setpoint& setpoint() const { return sp_; }
  [[nodiscard]] double u1() const { return u1_; }  ///< last commanded thrust, N
  [[nodiscard]] control::ControllerStatus controller_status() const { return controller_->status(); }
  [[nodiscard]] std::uint64_t saturated_steps() const { return saturated_steps_; }

 private:
  sim::Simulation simulation_;
  std::unique_ptr<control::Controller> controller_;
  mixer::Mixer mixer_;
  std::unique_ptr<StateSource> source_;
  double dt_ctrl_;  // s
  Setpoint sp_;
  Vector4d omega_hover_;  // rad/s
  Vector4d omega_cmd_;    // rad/s
  control::SaturationFeedback sat_;
  double next_ctrl_ = 0.0;  // s
  double u1_ = 0.0;         // N
  std::uint64_t saturated_steps_ = 0;
};

/// Runs one flight. `controller_name` is the setting's name (for status only).
/// @throws std::invalid_argument on inconsistent inputs.
RunResult run_closed_loop(const sim::VehicleParams& vehicle, const sim::Scenario& scenario,
                          const std::string& controller_name, const control::ControllerConfig& cfg, std::uint64_t seed,
                          const RunOptions& opt = {});

}  // namespace antiswing::tools
