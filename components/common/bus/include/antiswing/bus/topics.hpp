#pragma once
/// Typed view of the topic table (topic_names.hpp) for nodes: every topic with its message
/// type, the Fast DDS generated C++ type of idl/. docs/topics.md is the human-readable table.
///
/// Use: `bus.publisher(topics::kVehicleState)`, `bus.subscriber(topics::kSetpoint)`.
/// Cyclone DDS users (C API, cyclone.hpp) take the same TopicInfo: `topic_info::kVehicleState`.
#include <array>
#include <chrono>
#include <string_view>

#include "antiswing/bus/qos.hpp"
#include "antiswing/bus/text.hpp"
#include "antiswing/bus/topic_names.hpp"
#include "antiswing/msg/fastdds/allocation_statusPubSubTypes.h"
#include "antiswing/msg/fastdds/arming_commandPubSubTypes.h"
#include "antiswing/msg/fastdds/component_statusPubSubTypes.h"
#include "antiswing/msg/fastdds/control_wrenchPubSubTypes.h"
#include "antiswing/msg/fastdds/controller_statusPubSubTypes.h"
#include "antiswing/msg/fastdds/imu_samplePubSubTypes.h"
#include "antiswing/msg/fastdds/mixer_statusPubSubTypes.h"
#include "antiswing/msg/fastdds/mocap_posePubSubTypes.h"
#include "antiswing/msg/fastdds/mocap_statusPubSubTypes.h"
#include "antiswing/msg/fastdds/motor_commandPubSubTypes.h"
#include "antiswing/msg/fastdds/safety_statusPubSubTypes.h"
#include "antiswing/msg/fastdds/setpointPubSubTypes.h"
#include "antiswing/msg/fastdds/sim_commandPubSubTypes.h"
#include "antiswing/msg/fastdds/sim_ground_truthPubSubTypes.h"
#include "antiswing/msg/fastdds/swing_rawPubSubTypes.h"
#include "antiswing/msg/fastdds/swing_statePubSubTypes.h"
#include "antiswing/msg/fastdds/vehicle_statePubSubTypes.h"

namespace antiswing::bus {

/// A topic whose samples are of type T (a generated antiswing::msg type).
template <class T>
struct Topic {
  using Message = T;
  TopicInfo info;
  /// Creates the Fast DDS type support of T (owned by the caller; used by FastDdsBus only).
  eprosima::fastdds::dds::TopicDataType* (*make_fastdds_type)();
};

/// Builds the typed view of `info` whose Fast DDS type support is `PubSub`.
template <class T, class PubSub>
constexpr Topic<T> make_topic(const TopicInfo& info) {
  return Topic<T>{info, []() -> eprosima::fastdds::dds::TopicDataType* { return new PubSub(); }};
}

namespace topics {
// clang-format off
inline constexpr auto kMocapPose       = make_topic<msg::MocapPose, msg::MocapPosePubSubType>(topic_info::kMocapPose);
inline constexpr auto kImu             = make_topic<msg::ImuSample, msg::ImuSamplePubSubType>(topic_info::kImu);
inline constexpr auto kSwingRaw        = make_topic<msg::SwingRaw, msg::SwingRawPubSubType>(topic_info::kSwingRaw);
inline constexpr auto kSwing           = make_topic<msg::SwingState, msg::SwingStatePubSubType>(topic_info::kSwing);
inline constexpr auto kVehicleState    = make_topic<msg::VehicleState, msg::VehicleStatePubSubType>(topic_info::kVehicleState);
inline constexpr auto kSetpoint        = make_topic<msg::Setpoint, msg::SetpointPubSubType>(topic_info::kSetpoint);
inline constexpr auto kControlWrench   = make_topic<msg::ControlWrench, msg::ControlWrenchPubSubType>(topic_info::kControlWrench);
inline constexpr auto kControlStatus   = make_topic<msg::ControllerStatus, msg::ControllerStatusPubSubType>(topic_info::kControlStatus);
inline constexpr auto kMotors          = make_topic<msg::MotorCommand, msg::MotorCommandPubSubType>(topic_info::kMotors);
inline constexpr auto kSafetyStatus    = make_topic<msg::SafetyStatus, msg::SafetyStatusPubSubType>(topic_info::kSafetyStatus);
inline constexpr auto kComponentStatus = make_topic<msg::ComponentStatus, msg::ComponentStatusPubSubType>(topic_info::kComponentStatus);
inline constexpr auto kSimCommand      = make_topic<msg::SimCommand, msg::SimCommandPubSubType>(topic_info::kSimCommand);
inline constexpr auto kSimGroundTruth  = make_topic<msg::SimGroundTruth, msg::SimGroundTruthPubSubType>(topic_info::kSimGroundTruth);
inline constexpr auto kAllocation      = make_topic<msg::AllocationStatus, msg::AllocationStatusPubSubType>(topic_info::kAllocation);
inline constexpr auto kArming          = make_topic<msg::ArmingCommand, msg::ArmingCommandPubSubType>(topic_info::kArming);
inline constexpr auto kMixerStatus     = make_topic<msg::MixerStatus, msg::MixerStatusPubSubType>(topic_info::kMixerStatus);
inline constexpr auto kMocapStatus     = make_topic<msg::MocapStatus, msg::MocapStatusPubSubType>(topic_info::kMocapStatus);
// clang-format on
}  // namespace topics

}  // namespace antiswing::bus
