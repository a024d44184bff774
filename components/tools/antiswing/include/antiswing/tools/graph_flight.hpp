#pragma once
/// One flight of the composed graph (docs/eval.md): the graph file (deploy/graphs/sim.yaml by
/// default) composed in one process by the lockstep runner (components/launch/lockstep),
/// with the flight's overrides applied to the components' configs in memory, flown from
/// power-up (the operator arms once the safety monitor says NOMINAL) to the end of the
/// scenario, and judged on the simulator's true state. Three parts:
///  - GraphFlight: one flight, stepped one simulator tick at a time once armed;
///  - MetricsAccumulator and divergence_reason (metrics.hpp): what a flight is judged by;
///  - run_closed_loop: a flight from start to end with its metrics and trace.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "antiswing/control/factory.hpp"
#include "antiswing/lockstep/lockstep.hpp"
#include "antiswing/simulator/scenario.hpp"
#include "antiswing/simulator/vehicle_params.hpp"
#include "antiswing/tools/metrics.hpp"

namespace antiswing::tools {

struct RunOptions {
  double controller_rate_hz = 0.0;  ///< 0: the gains' rate_hz (controller and estimator loop rate)
  double duration = 0.0;            ///< 0: the scenario's duration, s
  double trace_rate_hz = 100.0;     ///< rate of the recorded trace, Hz
  bool record_trace = true;
  std::filesystem::path root = ".";              ///< repository root: the graph file and its configs are relative to it
  std::string graph = "deploy/graphs/sim.yaml";  ///< the graph flown
  double arm_timeout_s = 20.0;                   ///< simulated time from power-up to ARMED at most, s
  std::filesystem::path mcap;                    ///< non-empty: the flight's bus traffic is written here as MCAP
};

/// One row of the trace (true state, set-point errors).
struct TraceRow {
  double t = 0.0;                         ///< s, scenario time (0 at arming)
  Vector3d e_p = Vector3d::Zero();        ///< position error p - p_sp, m
  Vector3d att_deg = Vector3d::Zero();    ///< phi, theta, psi - psi_sp, deg
  Vector2d swing_deg = Vector2d::Zero();  ///< alpha_x, alpha_y, deg
  double u1 = 0.0;                        ///< commanded thrust (last control/wrench), N
  double gamma = 0.0, kappa0 = 0.0, rho = 0.0;
};

struct RunResult {
  Metrics metrics;
  std::vector<TraceRow> trace;
};

/// The graph setup of `graph` under `root`, loaded once per process (cached by path).
/// @throws config::ConfigError, std::invalid_argument as lockstep::load_graph_setup.
const lockstep::GraphSetup& graph_setup(const std::filesystem::path& root, const std::string& graph);

/// The graph setup of one flight: `base` with the scenario (seed `seed`, its sensors and
/// latencies), the vehicle (simulator and mixer), the controller setting `controller_name`
/// with gains `cfg` at `rate_hz` (controller and estimator loop rate) and the estimator's
/// cable length applied. @throws std::invalid_argument if `base` has no simulator.
lockstep::GraphSetup flight_setup(const lockstep::GraphSetup& base, const sim::VehicleParams& vehicle,
                                  const sim::Scenario& scenario, const std::string& controller_name,
                                  const control::ControllerConfig& cfg, std::uint64_t seed, double rate_hz);

class McapTap;

/// One flight of the composed graph.
class GraphFlight {
 public:
  /// `rate_hz`: controller rate, Hz (0: cfg.rate_hz). @throws std::invalid_argument on gains
  /// the controller refuses or an inconsistent graph, config::ConfigError on a bad file.
  GraphFlight(const sim::VehicleParams& vehicle, const sim::Scenario& scenario, const std::string& controller_name,
              const control::ControllerConfig& cfg, std::uint64_t seed, double rate_hz, const RunOptions& opt = {});
  ~GraphFlight();
  GraphFlight(const GraphFlight&) = delete;
  GraphFlight& operator=(const GraphFlight&) = delete;

  /// Runs the graph until the simulator has advanced the (armed) plant once more; the first
  /// call runs power-up and arming. If the graph is not ARMED within arm_timeout_s the flight
  /// is done and not_armed() says why.
  void step();
  [[nodiscard]] bool done() const;
  [[nodiscard]] double time() const;  ///< scenario time, s (0 at arming)
  [[nodiscard]] const State8& truth() const;
  [[nodiscard]] Vector4d rotor_speeds() const;  ///< rad/s
  /// The air velocity of the simulator's last step (steady wind, turbulence, gust), m/s, world.
  [[nodiscard]] Vector3d wind_W() const;
  [[nodiscard]] const Vector4d& hover_rotor_speeds() const { return omega_hover_; }  ///< rad/s
  [[nodiscard]] const Setpoint& setpoint() const { return sp_; }
  [[nodiscard]] double u1() const { return u1_; }  ///< last commanded thrust, N
  [[nodiscard]] control::ControllerStatus controller_status() const;
  [[nodiscard]] std::uint64_t saturated_steps() const { return saturated_; }  ///< saturated allocations
  [[nodiscard]] std::uint64_t rejected_states() const;
  /// Why the flight never started ("" while it did or may still).
  [[nodiscard]] const std::string& not_armed() const { return not_armed_; }
  /// Why the mixer left ARMED (FAILSAFE or KILLED), "" while it flies (LockstepGraph::failsafe_reason).
  [[nodiscard]] const std::string& failsafe_reason() const { return graph_->failsafe_reason(); }
  [[nodiscard]] lockstep::LockstepGraph& graph() { return *graph_; }

 private:
  void poll_observers();

  Setpoint sp_;
  Vector4d omega_hover_;
  std::unique_ptr<lockstep::LockstepGraph> graph_;
  std::unique_ptr<McapTap> mcap_;
  bus::Subscriber<msg::ControlWrench> wrench_sub_;
  bus::Subscriber<msg::AllocationStatus> alloc_sub_;
  std::int64_t arm_deadline_ns_;
  double u1_ = 0.0;
  std::uint64_t saturated_ = 0;
  std::string not_armed_;
};

/// The trace row of `loop` at its time t with set-point errors `e` (the last wrench's u1 and
/// the controller's adaptive status).
TraceRow trace_row(const GraphFlight& loop, double t, const Errors& e);

/// Runs one flight. `controller_name` is the setting's name (reported as controller_id).
/// A flight that is never armed counts as diverged at t = 0 with the reason.
/// @throws std::invalid_argument on inconsistent inputs.
RunResult run_closed_loop(const sim::VehicleParams& vehicle, const sim::Scenario& scenario,
                          const std::string& controller_name, const control::ControllerConfig& cfg, std::uint64_t seed,
                          const RunOptions& opt = {});

}  // namespace antiswing::tools
