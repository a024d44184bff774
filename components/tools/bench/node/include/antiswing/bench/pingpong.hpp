#pragma once
/// Fast DDS ping-pong of the bench (docs/performance.md): two processes, one topic each way,
/// a VehicleState payload (the size of vehicle/state). The ping stamps its send time into
/// timestamp_sample, the pong stamps its receive time into timestamp and writes the sample
/// back at once from its listener; the ping records both one-way legs (same host clock,
/// CLOCK_MONOTONIC) and the round trip.
#include <cstdint>
#include <vector>

namespace antiswing::bench {

struct PingPongOptions {
  int domain = 0;
  double rate_hz = 0.0;   ///< pings per second; 0: back-to-back (next ping when the pong arrived)
  int count = 1000;       ///< measured pings
  int warmup = 50;        ///< pings sent first and not counted
  bool reliable = false;  ///< command QoS (RELIABLE) instead of the sensor QoS of vehicle/state (BEST_EFFORT)
  double match_timeout_s = 20.0;
};

struct PingPongResult {
  std::vector<double> rtt_ns;       ///< ping send -> pong received back
  std::vector<double> one_way_ns;   ///< both legs: ping -> pong and pong -> ping
  int sent = 0;                     ///< measured pings sent
  int lost = 0;                     ///< measured pings without an answer
  std::uint32_t payload_bytes = 0;  ///< serialized VehicleState, with the 4-byte encapsulation
};

/// Runs the ping side; throws std::runtime_error if the pong does not match in time.
PingPongResult run_ping(const PingPongOptions& opt);
/// Runs the pong side until a stop sample arrives or `idle_timeout_s` passes without a ping.
void run_pong(const PingPongOptions& opt, double idle_timeout_s);

}  // namespace antiswing::bench
