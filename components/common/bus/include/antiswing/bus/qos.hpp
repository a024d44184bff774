#pragma once
/// QoS presets of the antiswing graph, named once (docs/dds.md, docs/topics.md).
/// Both DDS implementations (Fast DDS in fastdds_bus.cpp, Cyclone DDS in cyclone.cpp)
/// translate a QosSpec into every policy explicitly: the vendors' defaults differ.
#include <cstdint>
#include <string_view>

namespace antiswing::bus {

/// The named presets.
enum class QosPreset : std::uint8_t {
  kSensor,   ///< best-effort, volatile, keep-last, with a deadline: streams where only the newest matters
  kCommand,  ///< reliable, volatile, keep-last: commands along the control path
  kStatus,   ///< reliable, transient-local, keep-last: state a late joiner must see at once
};

/// Every policy the bus sets, in vendor-neutral form.
struct QosSpec {
  QosPreset preset = QosPreset::kCommand;
  bool reliable = true;          ///< RELIABLE (true) or BEST_EFFORT
  bool transient_local = false;  ///< TRANSIENT_LOCAL (true) or VOLATILE
  std::int32_t depth = 1;        ///< KEEP_LAST history depth, samples
  std::int64_t deadline_ns = 0;  ///< DEADLINE period offered and requested, ns; 0 = infinite
};

/// Sensor preset: best-effort keep-last-`depth`, deadline `deadline_ns` (same on both sides).
constexpr QosSpec sensor_qos(std::int64_t deadline_ns, std::int32_t depth = 1) {
  return {QosPreset::kSensor, false, false, depth, deadline_ns};
}
/// Command preset: reliable, volatile, keep-last-`depth`.
constexpr QosSpec command_qos(std::int32_t depth = 1) { return {QosPreset::kCommand, true, false, depth, 0}; }
/// Status preset: reliable, transient-local, keep-last-`depth`.
constexpr QosSpec status_qos(std::int32_t depth = 1) { return {QosPreset::kStatus, true, true, depth, 0}; }

/// Name of a preset for logs and docs ("sensor", "command", "status").
constexpr std::string_view preset_name(QosPreset p) {
  switch (p) {
    case QosPreset::kSensor: return "sensor";
    case QosPreset::kCommand: return "command";
    case QosPreset::kStatus: return "status";
  }
  return "?";
}

/// Vendor-neutral description of one topic: DDS topic name, DDS type name, QoS.
struct TopicInfo {
  std::string_view name;       ///< DDS topic name, e.g. "mocap/pose"
  std::string_view type_name;  ///< DDS type name, e.g. "antiswing::msg::MocapPose"
  QosSpec qos;
};

}  // namespace antiswing::bus
