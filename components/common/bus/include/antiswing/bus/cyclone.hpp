#pragma once
/// Cyclone DDS (C API) side of the bus, for the safety monitor and the observer tools: they
/// share no middleware code with the Fast DDS control path they watch. Same topic table
/// (topic_names.hpp), same QoS presets (every policy set explicitly), same Publisher /
/// Subscriber templates (endpoint.hpp), with the Cyclone generated C types.
///
///   antiswing::bus::CycloneParticipant dp(domain);
///   auto motors = dp.subscriber(antiswing::bus::cyclone_topics::kMotors);   // Subscriber<antiswing_msg_MotorCommand>
///   auto status = dp.publisher(antiswing::bus::cyclone_topics::kSafetyStatus);
///   if (motors.poll() > 0) use(motors.latest());
#include <dds/dds.h>

#include <map>
#include <memory>
#include <string>

#include "antiswing/bus/endpoint.hpp"
#include "antiswing/bus/text.hpp"
#include "antiswing/bus/topic_names.hpp"
#include "antiswing/msg/cyclone/allocation_status.h"
#include "antiswing/msg/cyclone/arming_command.h"
#include "antiswing/msg/cyclone/component_status.h"
#include "antiswing/msg/cyclone/control_wrench.h"
#include "antiswing/msg/cyclone/controller_status.h"
#include "antiswing/msg/cyclone/imu_sample.h"
#include "antiswing/msg/cyclone/mixer_status.h"
#include "antiswing/msg/cyclone/mocap_pose.h"
#include "antiswing/msg/cyclone/mocap_status.h"
#include "antiswing/msg/cyclone/motor_command.h"
#include "antiswing/msg/cyclone/safety_status.h"
#include "antiswing/msg/cyclone/setpoint.h"
#include "antiswing/msg/cyclone/sim_command.h"
#include "antiswing/msg/cyclone/sim_ground_truth.h"
#include "antiswing/msg/cyclone/swing_raw.h"
#include "antiswing/msg/cyclone/swing_state.h"
#include "antiswing/msg/cyclone/vehicle_state.h"

namespace antiswing::bus {

/// A topic with its Cyclone C type T and topic descriptor.
template <class T>
struct CycloneTopic {
  using Message = T;
  TopicInfo info;
  const dds_topic_descriptor_t* descriptor;
};

namespace cyclone_topics {
// clang-format off
inline const CycloneTopic<antiswing_msg_MocapPose> kMocapPose{topic_info::kMocapPose, &antiswing_msg_MocapPose_desc};
inline const CycloneTopic<antiswing_msg_ImuSample> kImu{topic_info::kImu, &antiswing_msg_ImuSample_desc};
inline const CycloneTopic<antiswing_msg_SwingRaw> kSwingRaw{topic_info::kSwingRaw, &antiswing_msg_SwingRaw_desc};
inline const CycloneTopic<antiswing_msg_SwingState> kSwing{topic_info::kSwing, &antiswing_msg_SwingState_desc};
inline const CycloneTopic<antiswing_msg_VehicleState> kVehicleState{topic_info::kVehicleState, &antiswing_msg_VehicleState_desc};
inline const CycloneTopic<antiswing_msg_Setpoint> kSetpoint{topic_info::kSetpoint, &antiswing_msg_Setpoint_desc};
inline const CycloneTopic<antiswing_msg_ControlWrench> kControlWrench{topic_info::kControlWrench, &antiswing_msg_ControlWrench_desc};
inline const CycloneTopic<antiswing_msg_ControllerStatus> kControlStatus{topic_info::kControlStatus, &antiswing_msg_ControllerStatus_desc};
inline const CycloneTopic<antiswing_msg_MotorCommand> kMotors{topic_info::kMotors, &antiswing_msg_MotorCommand_desc};
inline const CycloneTopic<antiswing_msg_SafetyStatus> kSafetyStatus{topic_info::kSafetyStatus, &antiswing_msg_SafetyStatus_desc};
inline const CycloneTopic<antiswing_msg_ComponentStatus> kComponentStatus{topic_info::kComponentStatus, &antiswing_msg_ComponentStatus_desc};
inline const CycloneTopic<antiswing_msg_SimCommand> kSimCommand{topic_info::kSimCommand, &antiswing_msg_SimCommand_desc};
inline const CycloneTopic<antiswing_msg_SimGroundTruth> kSimGroundTruth{topic_info::kSimGroundTruth, &antiswing_msg_SimGroundTruth_desc};
inline const CycloneTopic<antiswing_msg_AllocationStatus> kAllocation{topic_info::kAllocation, &antiswing_msg_AllocationStatus_desc};
inline const CycloneTopic<antiswing_msg_ArmingCommand> kArming{topic_info::kArming, &antiswing_msg_ArmingCommand_desc};
inline const CycloneTopic<antiswing_msg_MixerStatus> kMixerStatus{topic_info::kMixerStatus, &antiswing_msg_MixerStatus_desc};
inline const CycloneTopic<antiswing_msg_MocapStatus> kMocapStatus{topic_info::kMocapStatus, &antiswing_msg_MocapStatus_desc};
// clang-format on
}  // namespace cyclone_topics

/// Every QoS policy of `spec` as a Cyclone QoS object (caller frees with dds_delete_qos).
dds_qos_t* make_cyclone_qos(const QosSpec& spec);

/// One Cyclone DDS participant created with CYCLONEDDS_URI (default: the loopback config).
/// Must outlive the publishers and subscribers made from it.
class CycloneParticipant {
 public:
  /// Throws std::runtime_error if the participant cannot be created (e.g. bad config).
  explicit CycloneParticipant(int domain);
  ~CycloneParticipant();
  CycloneParticipant(const CycloneParticipant&) = delete;
  CycloneParticipant& operator=(const CycloneParticipant&) = delete;

  template <class T>
  Publisher<T> publisher(const CycloneTopic<T>& topic) {
    return Publisher<T>(create_writer(topic.info, topic.descriptor));
  }
  template <class T>
  Subscriber<T> subscriber(const CycloneTopic<T>& topic) {
    return Subscriber<T>(create_reader(topic.info, topic.descriptor));
  }
  dds_entity_t handle() const { return participant_; }

  /// Type-erased endpoints (any descriptor with a fixed-size C type).
  std::unique_ptr<detail::WriterImpl> create_writer(const TopicInfo& info, const dds_topic_descriptor_t* desc);
  std::unique_ptr<detail::ReaderImpl> create_reader(const TopicInfo& info, const dds_topic_descriptor_t* desc);

 private:
  dds_entity_t topic_for(const TopicInfo& info, const dds_topic_descriptor_t* desc);

  dds_entity_t participant_;
  std::map<std::string, dds_entity_t, std::less<>> topics_;
};

}  // namespace antiswing::bus
