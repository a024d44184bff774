#pragma once
/// The estimator process's adapter (antiswing-estimator, docs/estimator.md): mocap/pose,
/// sensors/imu and payload/swing into the estimator core (components/estimator/core), the
/// 8-DoF state out on vehicle/state at rate_hz, and the component/status heartbeat. No clock:
/// the loop time t_ns comes in as the argument of step().
///
/// Per step(t_ns):
///   1. every sample that arrived since the last step is handed to the core, oldest first,
///      IMU samples first (a measurement newer than the newest IMU sample waits in the core):
///      - sensors/imu with valid = false: counted (sensor_invalid), not fused;
///      - mocap/pose with tracking_valid = false: a dropout (counted), the core predicts on;
///      - payload/swing with valid = false: counted (sensor_invalid), not fused;
///      - a timestamp_sample above INT64_MAX ns: counted (bad_timestamps);
///      - what the core refuses (non-finite, out of order, too old, absurd) or gates is counted
///        by the core; a warning is logged at most every log_period_s.
///   2. the core's estimate (at the newest IMU sample, validity judged at t_ns) is published on
///      vehicle/state with timestamp_sample = the state's time and timestamp = t_ns, every step
///      once one exists (so a loss of validity is published too). Never non-finite: the core
///      returns no estimate rather than a non-finite one (counted as not_published).
///   3. heartbeat at status_period_s: rejected_inputs = the core's refused inputs + sensor_invalid
///      + bad_timestamps; health DEGRADED while the state is not valid or within 1 s after a
///      rejection, OK otherwise.
#include <cstdint>
#include <optional>
#include <string>

#include "antiswing/bus/bus.hpp"
#include "antiswing/config/schema.hpp"
#include "antiswing/estimator/estimator.hpp"
#include "antiswing/runtime/heartbeat.hpp"
#include "antiswing/runtime/loop.hpp"

namespace antiswing::estimator_node {

/// config/estimator.yaml.
struct EstimatorNodeConfig {
  double rate_hz = 250.0;             ///< publication rate of vehicle/state (the control rate), Hz
  double status_period_s = 1.0;       ///< component/status period, s
  double log_period_s = 1.0;          ///< at most one rejection warning per period, s
  estimator::EstimatorParams filter;  ///< the core's tuning and limits
};
void visit_config(config::Visitor& v, EstimatorNodeConfig& c);

/// Loads `config_file` (empty: the defaults): what both runners (the process main and the
/// lockstep runner) construct an EstimatorNode from. Throws config::ConfigError.
EstimatorNodeConfig load_estimator_config(const std::string& config_file);

/// Counters of the node (the core's are in core().stats()).
struct EstimatorNodeStats {
  std::uint64_t imu_received = 0, poses_received = 0, swings_received = 0;
  std::uint64_t sensor_invalid = 0;  ///< IMU / swing samples flagged invalid by their sensor
  std::uint64_t bad_timestamps = 0;  ///< timestamp_sample not representable as int64 ns
  std::uint64_t published = 0;       ///< vehicle/state samples
  std::uint64_t not_published = 0;   ///< steps without an estimate
};

class EstimatorNode {
 public:
  /// @throws std::invalid_argument on invalid filter parameters (from the core).
  EstimatorNode(bus::Bus& bus, const EstimatorNodeConfig& cfg);

  /// One loop tick at time t_ns (ns, the same time base as the sensors' timestamp_sample).
  void step(std::int64_t t_ns, const runtime::LoopStats& loop = {});
  /// Publishes the last heartbeat (HEALTH_STOPPING) and flushes it.
  void stop(std::int64_t t_ns, const runtime::LoopStats& loop = {});

  [[nodiscard]] const EstimatorNodeStats& stats() const { return stats_; }
  [[nodiscard]] const estimator::Estimator& core() const { return core_; }
  [[nodiscard]] runtime::Health health() const;
  /// rejected_inputs as the heartbeat reports it.
  [[nodiscard]] std::uint64_t rejected_inputs() const;

 private:
  void handle(estimator::InputResult r, const char* what, std::uint64_t ts);
  std::optional<std::int64_t> to_time(std::uint64_t ts);

  EstimatorNodeConfig cfg_;
  estimator::Estimator core_;
  bus::Subscriber<msg::ImuSample> imu_sub_;
  bus::Subscriber<msg::MocapPose> pose_sub_;
  bus::Subscriber<msg::SwingState> swing_sub_;
  bus::Publisher<msg::VehicleState> state_pub_;
  runtime::Heartbeat heartbeat_;
  EstimatorNodeStats stats_;
  std::int64_t now_ns_ = 0;  // ns, current step
  bool last_valid_ = false;
  std::optional<std::int64_t> last_reject_t_ns_, last_log_t_ns_;
  std::uint64_t suppressed_logs_ = 0;
};

}  // namespace antiswing::estimator_node
