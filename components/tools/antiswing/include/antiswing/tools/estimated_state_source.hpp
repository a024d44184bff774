#pragma once
/// The estimator core (components/estimator/core, docs/estimator.md) on the modelled sensor
/// samples of a Simulation: mocap poses (noise, latency, dropouts), IMU (noise, bias random
/// walks, latency), and the swing potentiometer's raw ADC counts (noise, quantisation,
/// latency), all with their sample times. The controller gets the estimate at the newest
/// IMU sample, and only while the estimator declares it valid.
///
/// Pot input adapter (the minimal calibration of this code path; the evdev node's calibration
/// lives in components/swing_sensor): counts -> body-frame angles with the ADC model of the
/// simulated pot, beta = (2 counts / (2^bits - 1) - 1) span (centre code (2^bits - 1)/2,
/// sign +1 per axis, axis x -> beta_x); the core converts beta to the world-frame alpha with
/// its own attitude estimate at the sample time (Estimator::add_swing_body).
/// A disabled swing sensor: the swing part comes from the truth of the current step and
/// require_swing is off. Mocap and IMU must be enabled.
#include <cstdint>

#include "antiswing/estimator/estimator.hpp"
#include "antiswing/tools/state_source.hpp"

namespace antiswing::tools {

class EstimatedStateSource final : public StateSource {
 public:
  /// @throws std::invalid_argument if mocap or IMU is disabled, or on invalid params.
  EstimatedStateSource(const estimator::EstimatorParams& params, const sim::SensorConfig& sensors);
  void observe(const sim::Simulation& sim) override;
  [[nodiscard]] std::optional<State8> state() const override;
  void reset() override;

  /// Body-frame pot angles of raw counts (rad), the adapter's calibration above.
  [[nodiscard]] Vector2d counts_to_beta(const std::array<int, 2>& counts) const;
  [[nodiscard]] const estimator::Estimator& core() const { return core_; }

 private:
  estimator::EstimatorParams params_;
  sim::SensorConfig sensors_;
  estimator::Estimator core_;
  std::int64_t now_ns_ = 0;  // ns, time of the last observed step
  State8 truth_;             // of the last step (used only for a disabled swing sensor)
};

}  // namespace antiswing::tools
