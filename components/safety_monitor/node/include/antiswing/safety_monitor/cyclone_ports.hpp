#pragma once
/// MonitorPorts over Cyclone DDS (C API): one reader per watched topic with the topic's QoS
/// preset, the requested-deadline-missed and liveliness-changed statuses of each reader
/// (dds_get_requested_deadline_missed_status, dds_get_liveliness_changed_status), and writers
/// for safety/status and component/status. No Fast DDS code: the watchdog shares no
/// middleware with the control path it watches.
#include <memory>

#include "antiswing/bus/cyclone.hpp"
#include "antiswing/safety_monitor/safety_monitor_node.hpp"

namespace antiswing::safety_monitor {

class CycloneMonitorPorts final : public MonitorPorts {
 public:
  /// Creates the readers and writers on `dp` (which must outlive this).
  /// Throws std::runtime_error if DDS refuses an entity.
  explicit CycloneMonitorPorts(bus::CycloneParticipant& dp);
  ~CycloneMonitorPorts() override;
  CycloneMonitorPorts(const CycloneMonitorPorts&) = delete;
  CycloneMonitorPorts& operator=(const CycloneMonitorPorts&) = delete;

  void read(MonitorInputs& in) override;
  void publish(std::int64_t t_ns, const safety::Decision& d) override;
  void heartbeat(const MonitorHeartbeat& hb, bool last) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The SafetyStatus message of a decision (timestamp_sample = timestamp = t_ns).
antiswing_msg_SafetyStatus to_message(std::int64_t t_ns, const safety::Decision& d);

}  // namespace antiswing::safety_monitor
