#pragma once
/// A scenario run: Plant + disturbance timeline + sensor models, stepped at the
/// scenario's fixed rate. No clock: each step() advances simulated time by dt().
/// Randomness (turbulence, sensor noise, dropouts) comes from `seed` only, through
/// independent derived streams (derive_seed).
#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

#include "antiswing/simulator/disturbance.hpp"
#include "antiswing/simulator/plant.hpp"
#include "antiswing/simulator/scenario.hpp"
#include "antiswing/simulator/sensors.hpp"

namespace antiswing::sim {

class Simulation {
 public:
  /// Throws std::invalid_argument if params or scenario are inconsistent.
  Simulation(const VehicleParams& params, const Scenario& scenario, std::uint64_t seed);

  /// One step of dt(): applies due clasp/unclasp events, samples the disturbance
  /// timeline, advances the plant with rotor commands omega_cmd (rad/s), then updates
  /// the sensors at the new time. With scenario.command_latency > 0 the plant gets the
  /// newest command given at least command_latency ago (before any: the rotor speeds at
  /// reset).
  void step(const Vector4d& omega_cmd);
  /// Advances time by dt() with the plant held still at its state (a vehicle on a test
  /// stand, e.g. until the simulator receives its first motor command): the sensors
  /// sample the held state (zero acceleration), the disturbance timeline does not
  /// advance (scenario_time() excludes held time), the plant is not stepped.
  void step_held();
  /// Back to the scenario's initial state at t = 0 with the same seed; events added at
  /// run time are dropped.
  void reset();

  double time() const { return time_; }  ///< s since start (held time included)
  /// Simulated time of the scenario (held time excluded): the time of the timeline, s.
  double scenario_time() const { return static_cast<double>(step_count_) * dt_; }
  double dt() const { return dt_; }  ///< s
  bool done() const { return step_count_ >= total_steps_; }
  const State8& truth() const { return plant_.state(); }
  const Plant& plant() const { return plant_; }
  const Scenario& scenario() const { return scenario_; }
  /// The report of the last plant step.
  const StepReport& last_report() const { return report_; }
  /// The disturbance applied during the last step.
  const Disturbance& disturbance() const { return disturbance_; }
  /// Run-time disturbances (sim/command); set e.t to scenario_time() to start now.
  void add_event(const TimelineEvent& e) { timeline_.add(e); }

  /// Sensor outputs delivered at the end of the last step, if any.
  const std::optional<MocapSample>& mocap() const { return mocap_; }
  const std::optional<ImuSample>& imu() const { return imu_; }
  const std::optional<SwingSample>& swing() const { return swing_; }

 private:
  void update_sensors(const Vector8d& qdd);

  VehicleParams params_;
  Scenario scenario_;
  std::uint64_t seed_;
  double dt_;                     // s
  double time_ = 0.0;             // s
  std::uint64_t step_count_ = 0;  // plant steps
  std::uint64_t held_steps_ = 0;  // steps with the plant held
  std::uint64_t total_steps_;
  Plant plant_;
  DisturbanceTimeline timeline_;
  MocapModel mocap_model_;
  ImuModel imu_model_;
  SwingSensorModel swing_model_;
  StepReport report_;
  Disturbance disturbance_;
  std::optional<MocapSample> mocap_;
  std::optional<ImuSample> imu_;
  std::optional<SwingSample> swing_;
  std::deque<std::pair<double, Vector4d>> commands_;  // (time given, s; omega, rad/s)
  Vector4d applied_cmd_ = Vector4d::Zero();           // rad/s
};

}  // namespace antiswing::sim
