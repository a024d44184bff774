#pragma once
/// Vendor-neutral table of every topic of the graph: DDS topic name, DDS type name, QoS.
/// The typed views: topics.hpp (Fast DDS C++ types, for nodes and FakeBus) and
/// cyclone.hpp (Cyclone DDS C types). docs/topics.md is the human-readable table.
#include <array>
#include <string_view>

#include "antiswing/bus/qos.hpp"

namespace antiswing::bus {

/// Deadline of every sensor-preset stream, ns: generous against the slowest stream (mocap 120 Hz).
inline constexpr std::int64_t kSensorDeadlineNs = 100'000'000;

namespace topic_info {
// clang-format off
inline constexpr TopicInfo kMocapPose{"mocap/pose", "antiswing::msg::MocapPose", sensor_qos(kSensorDeadlineNs)};
/// Depth 8: the estimator polls at 250 Hz and must see every sample of a 500 Hz (or faster) IMU.
inline constexpr TopicInfo kImu{"sensors/imu", "antiswing::msg::ImuSample", sensor_qos(kSensorDeadlineNs, 8)};
inline constexpr TopicInfo kSwingRaw{"payload/swing_raw", "antiswing::msg::SwingRaw", sensor_qos(kSensorDeadlineNs)};
inline constexpr TopicInfo kSwing{"payload/swing", "antiswing::msg::SwingState", sensor_qos(kSensorDeadlineNs)};
inline constexpr TopicInfo kVehicleState{"vehicle/state", "antiswing::msg::VehicleState", sensor_qos(kSensorDeadlineNs)};
/// Status preset: a (re)started controller must get the current set-point at once.
inline constexpr TopicInfo kSetpoint{"setpoint", "antiswing::msg::Setpoint", status_qos()};
inline constexpr TopicInfo kControlWrench{"control/wrench", "antiswing::msg::ControlWrench", command_qos()};
inline constexpr TopicInfo kControlStatus{"control/status", "antiswing::msg::ControllerStatus", status_qos()};
inline constexpr TopicInfo kMotors{"actuators/motors", "antiswing::msg::MotorCommand", command_qos()};
inline constexpr TopicInfo kSafetyStatus{"safety/status", "antiswing::msg::SafetyStatus", status_qos()};
/// Depth 32: many components publish on it; a reader polling slower than the heartbeats keeps them all.
inline constexpr TopicInfo kComponentStatus{"component/status", "antiswing::msg::ComponentStatus", status_qos(32)};
/// Depth 16: a burst of disturbance commands must not collapse into the last one.
inline constexpr TopicInfo kSimCommand{"sim/command", "antiswing::msg::SimCommand", command_qos(16)};
inline constexpr TopicInfo kSimGroundTruth{"sim/ground_truth", "antiswing::msg::SimGroundTruth", sensor_qos(kSensorDeadlineNs)};
inline constexpr TopicInfo kAllocation{"actuators/allocation", "antiswing::msg::AllocationStatus", sensor_qos(kSensorDeadlineNs)};
/// Command preset (volatile): a restarted mixer must never replay an old ARM.
inline constexpr TopicInfo kArming{"command/arming", "antiswing::msg::ArmingCommand", command_qos(8)};
inline constexpr TopicInfo kMixerStatus{"actuators/status", "antiswing::msg::MixerStatus", status_qos()};
inline constexpr TopicInfo kMocapStatus{"mocap/status", "antiswing::msg::MocapStatus", status_qos()};
// clang-format on

/// Every topic of the graph (for tools, the safety monitor, docs and tests).
inline constexpr std::array kAll{
    kMocapPose,      kImu,           kSwingRaw, kSwing,        kVehicleState,    kSetpoint,
    kControlWrench,  kControlStatus, kMotors,   kSafetyStatus, kComponentStatus, kSimCommand,
    kSimGroundTruth, kAllocation,    kArming,   kMixerStatus,  kMocapStatus,
};
}  // namespace topic_info

/// The TopicInfo named `name`, or nullptr.
constexpr const TopicInfo* find_topic(std::string_view name) {
  for (const auto& t : topic_info::kAll) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

}  // namespace antiswing::bus
