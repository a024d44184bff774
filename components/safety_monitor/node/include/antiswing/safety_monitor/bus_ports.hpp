#pragma once
/// MonitorPorts over a bus::Bus (the in-memory bus of the lockstep runner, or any Bus): the
/// same topics as CycloneMonitorPorts, read with the topics' QoS, converted to the engine's
/// samples the same way. No DDS reader statuses (deadline missed, alive writers): the
/// readers slots stay empty, so only the rules' own timeouts judge staleness and liveness.
#include <memory>

#include "antiswing/bus/bus.hpp"
#include "antiswing/safety_monitor/safety_monitor_node.hpp"

namespace antiswing::safety_monitor {

class BusMonitorPorts final : public MonitorPorts {
 public:
  /// Creates the subscribers and publishers on `bus` (which must outlive this).
  explicit BusMonitorPorts(bus::Bus& bus);
  ~BusMonitorPorts() override;
  BusMonitorPorts(const BusMonitorPorts&) = delete;
  BusMonitorPorts& operator=(const BusMonitorPorts&) = delete;

  void read(MonitorInputs& in) override;
  void publish(std::int64_t t_ns, const safety::Decision& d) override;
  void heartbeat(const MonitorHeartbeat& hb, bool last) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace antiswing::safety_monitor
