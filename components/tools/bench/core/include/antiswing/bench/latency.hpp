#pragma once
/// The pure half of the bench (docs/performance.md): latency statistics of a sample of
/// durations, the hop-by-hop latency of the graph's chain from recorded message stamps, and
/// the steadiness of a periodic publisher. No DDS, no clock, no file: stamps are arguments,
/// in ns of the processes' common clock (CLOCK_MONOTONIC, docs/runtime.md).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace antiswing::bench {

/// Order statistics of a set of durations, us.
struct LatencyStats {
  std::size_t count = 0;  ///< samples
  double mean_us = 0.0;
  double min_us = 0.0;
  double median_us = 0.0;  ///< nearest-rank p50
  double p99_us = 0.0;     ///< nearest-rank p99
  double p999_us = 0.0;    ///< nearest-rank p99.9
  double max_us = 0.0;
};

/// Statistics of `durations_ns` (any order; empty: count 0 and zeros). Percentiles are
/// nearest-rank: the smallest value with at least p of the samples at or below it.
LatencyStats latency_stats(std::vector<double> durations_ns);

/// The two stamps every message carries (ns): when the underlying measurement was taken and
/// when the message was published.
struct Stamp {
  std::uint64_t sample_ns = 0;
  std::uint64_t publish_ns = 0;
};

/// The recorded stamps of the chain's topics, each in recording order.
struct ChainStamps {
  std::vector<Stamp> imu;     ///< sensors/imu (simulator): sample = measurement time
  std::vector<Stamp> pose;    ///< mocap/pose (mocap bridge): sample = exposure time
  std::vector<Stamp> state;   ///< vehicle/state: sample = newest IMU sample fused
  std::vector<Stamp> wrench;  ///< control/wrench: sample = that of the state
  std::vector<Stamp> motors;  ///< actuators/motors: sample = that of the wrench
};

/// Latency of the chain sensor -> estimator -> controller -> mixer, per hop.
struct ChainLatency {
  std::size_t imu_chains = 0;      ///< IMU samples followed through to a motor command
  LatencyStats imu_publish;        ///< imu.publish - imu.sample (simulator's share)
  LatencyStats imu_to_state;       ///< state.publish - imu.publish (DDS hop + estimator wait and update)
  LatencyStats state_to_wrench;    ///< wrench.publish - state.publish (DDS hop + controller wait and step)
  LatencyStats wrench_to_motors;   ///< motors.publish - wrench.publish (DDS hop + mixer wait and step)
  LatencyStats imu_pub_to_motors;  ///< motors.publish - imu.publish: the three DDS hops and their stages
  LatencyStats imu_to_motors;      ///< motors.publish - imu.sample: the whole chain from the measurement
  std::size_t pose_chains = 0;     ///< mocap samples followed through to a motor command
  LatencyStats pose_publish;       ///< pose.publish - pose.sample (NatNet and bridge)
  LatencyStats pose_to_state;      ///< first state published after the pose: state.publish - pose.publish
  LatencyStats pose_to_motors;     ///< motor command of that state: motors.publish - pose.sample
};

/// Follows every originating stamp through the chain. A state, wrench or motor command is
/// matched on its timestamp_sample; the first message published with a given stamp counts
/// (a loop that runs again before a new input republishes the same stamp). The estimator
/// stamps its state with the newest IMU sample, so a pose is followed to the first state
/// published after the pose was (the first that can have fused it) and on to that state's
/// motor command. Chains with a missing link (a sample the recorder did not see) are left out.
ChainLatency chain_latency(const ChainStamps& s);

/// Steadiness of a periodic publisher from its publish stamps.
struct PeriodStats {
  std::size_t intervals = 0;  ///< consecutive publish intervals
  double nominal_s = 0.0;     ///< 1 / rate
  double mean_s = 0.0;
  double jitter_s = 0.0;  ///< standard deviation of the interval
  double max_s = 0.0;
  std::size_t late = 0;  ///< intervals longer than 1.5 nominal periods (a tick published late or skipped)
  double p999_s = 0.0;   ///< nearest-rank p99.9 of the interval
};

/// `publish_ns` in any order (sorted here); duplicates count as a zero interval.
PeriodStats period_stats(std::vector<std::uint64_t> publish_ns, double rate_hz);

}  // namespace antiswing::bench
