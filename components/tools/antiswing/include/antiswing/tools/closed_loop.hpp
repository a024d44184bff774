#pragma once
/// One closed-loop flight in one process, without DDS: Simulation (plant + sensors) ->
/// StateSource -> controller core (at its own rate) -> mixer core (rotor limits,
/// desaturation) -> rotor commands, at the simulator rate. Metrics on the true state.
#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "antiswing/control/factory.hpp"
#include "antiswing/simulator/scenario.hpp"
#include "antiswing/simulator/vehicle_params.hpp"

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
  double t = 0.0;                     ///< s
  Vector3d e_p = Vector3d::Zero();    ///< position error p - p_sp, m
  Vector3d att_deg = Vector3d::Zero();  ///< phi, theta, psi - psi_sp, deg
  Vector2d swing_deg = Vector2d::Zero();  ///< alpha_x, alpha_y, deg
  double u1 = 0.0;                    ///< commanded thrust, N
  double gamma = 0.0, kappa0 = 0.0, rho = 0.0;
};

struct Metrics {
  bool diverged = false;
  double t_diverged = std::numeric_limits<double>::quiet_NaN();  ///< s
  std::string divergence_reason;
  std::array<double, 3> rms_pos{};        ///< m
  std::array<double, 3> rms_att_deg{};    ///< deg
  std::array<double, 2> rms_swing_deg{};  ///< deg
  /// Time after the (last) push ends until ||alpha - alpha_ref|| stays below 2 deg, s, where
  /// alpha_ref is the mean swing over the 1 s before the first push (the equilibrium the
  /// wind holds the payload at, ~1.7 deg in hover_push_wind); NaN if the swing does not
  /// stay below for at least the last 1 s of the run (or there is no push).
  double settling_time = std::numeric_limits<double>::quiet_NaN();
  bool settled = false;
  double peak_swing_deg = 0.0;  ///< max ||alpha|| from the push on, deg
  /// RMS of ||alpha - alpha_ref|| from the end of the first push to the end, deg: how well
  /// the swing is damped after the push (alpha_ref as for settling_time).
  double residual_swing_deg = 0.0;
  double effort = 0.0;          ///< RMS rotor-speed deviation from hover, rad/s
  double duration = 0.0;        ///< simulated s
  std::uint64_t rejected_states = 0;
  std::uint64_t saturated_steps = 0;
};

struct RunResult {
  Metrics metrics;
  std::vector<TraceRow> trace;
};

/// Settling threshold of the swing norm, deg.
inline constexpr double kSettleDeg = 2.0;

/// Runs one flight. `controller_name` is the setting's name (for status only).
/// @throws std::invalid_argument on inconsistent inputs.
RunResult run_closed_loop(const sim::VehicleParams& vehicle, const sim::Scenario& scenario,
                          const std::string& controller_name, const control::ControllerConfig& cfg,
                          std::uint64_t seed, const RunOptions& opt = {});

/// End of the last push event of the scenario, s (NaN if none).
double push_end(const sim::Scenario& scenario);

/// Scalar tuning cost of one run: ||rms_pos||/0.05 m + ||rms_att||/5 deg + ||rms_swing||/5 deg
/// + residual_swing/2 deg; a diverged run costs 100 + 100 (1 - t_diverged / T) on top.
double tuning_cost(const Metrics& m, double scenario_duration);

}  // namespace antiswing::tools
