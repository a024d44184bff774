#pragma once
/// Messages that several process tests publish (Fast DDS types: link antiswing::bus_fastdds).
#include <array>
#include <cstdint>

#include "antiswing/msg/fastdds/vehicle_state.h"

namespace antiswing::testing {

/// A valid vehicle/state at hover: 1 m up (q[2] = z_W = 1 m), at rest, pose and swing valid,
/// stamped `ts_ns` (timestamp_sample and timestamp).
inline msg::VehicleState hover_state(std::uint64_t ts_ns) {
  msg::VehicleState s;
  s.timestamp_sample(ts_ns);
  s.timestamp(ts_ns);
  std::array<double, 8> q{};
  q[2] = 1.0;
  s.q(q);
  s.qd(std::array<double, 8>{});
  s.pose_valid(true);
  s.swing_valid(true);
  s.valid(true);
  return s;
}

}  // namespace antiswing::testing
