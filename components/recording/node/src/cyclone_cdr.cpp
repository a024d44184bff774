#include "antiswing/recording/cyclone_cdr.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace antiswing::recording {

namespace ct = bus::cyclone_topics;

const dds_topic_descriptor_t* cyclone_descriptor_for(const bus::TopicInfo& topic) {
  // clang-format off
  const std::pair<const bus::TopicInfo*, const dds_topic_descriptor_t*> table[] = {
      {&ct::kMocapPose.info, ct::kMocapPose.descriptor}, {&ct::kImu.info, ct::kImu.descriptor},
      {&ct::kSwingRaw.info, ct::kSwingRaw.descriptor}, {&ct::kSwing.info, ct::kSwing.descriptor},
      {&ct::kVehicleState.info, ct::kVehicleState.descriptor}, {&ct::kSetpoint.info, ct::kSetpoint.descriptor},
      {&ct::kControlWrench.info, ct::kControlWrench.descriptor}, {&ct::kControlStatus.info, ct::kControlStatus.descriptor},
      {&ct::kMotors.info, ct::kMotors.descriptor}, {&ct::kSafetyStatus.info, ct::kSafetyStatus.descriptor},
      {&ct::kComponentStatus.info, ct::kComponentStatus.descriptor}, {&ct::kSimCommand.info, ct::kSimCommand.descriptor},
      {&ct::kSimGroundTruth.info, ct::kSimGroundTruth.descriptor}, {&ct::kAllocation.info, ct::kAllocation.descriptor},
      {&ct::kArming.info, ct::kArming.descriptor}, {&ct::kMixerStatus.info, ct::kMixerStatus.descriptor},
      {&ct::kMocapStatus.info, ct::kMocapStatus.descriptor},
  };
  // clang-format on
  for (const auto& [info, desc] : table) {
    if (info->name == topic.name && info->type_name == topic.type_name) return desc;
  }
  return nullptr;
}

CycloneCdrSource::CycloneCdrSource(bus::CycloneParticipant& participant, std::vector<bus::TopicInfo> topics, int depth)
    : topics_(std::move(topics)) {
  for (const auto& t : topics_) {
    const dds_topic_descriptor_t* desc = cyclone_descriptor_for(t);
    if (!desc) throw std::runtime_error("recorder: no Cyclone type for topic " + std::string(t.name));
    const dds_entity_t topic =
        dds_create_topic(participant.handle(), desc, std::string(t.name).c_str(), nullptr, nullptr);
    if (topic < 0)
      throw std::runtime_error("recorder: cannot create topic " + std::string(t.name) + ": " + dds_strretcode(topic));
    bus::QosSpec q = t.qos;
    q.depth = std::max(q.depth, depth);
    dds_qos_t* qos = bus::make_cyclone_qos(q);
    const dds_entity_t r = dds_create_reader(participant.handle(), topic, qos, nullptr);
    dds_delete_qos(qos);
    if (r < 0)
      throw std::runtime_error("recorder: cannot create reader on " + std::string(t.name) + ": " + dds_strretcode(r));
    readers_.push_back(r);
  }
}

CycloneCdrSource::~CycloneCdrSource() {
  for (const auto r : readers_) dds_delete(r);
}

std::size_t CycloneCdrSource::poll(const std::function<void(std::size_t, std::span<const std::uint8_t>)>& sink) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < readers_.size(); ++i) {
    struct ddsi_serdata* sd = nullptr;
    dds_sample_info_t info{};
    while (dds_takecdr(readers_[i], &sd, 1, &info, DDS_ANY_STATE) > 0) {
      if (info.valid_data) {
        const std::uint32_t size = ddsi_serdata_size(sd);
        buf_.resize(size);
        ddsi_serdata_to_ser(sd, 0, size, buf_.data());
        sink(i, buf_);
        ++n;
      }
      ddsi_serdata_unref(sd);
      sd = nullptr;
    }
  }
  return n;
}

int CycloneCdrSource::matched_writers(std::size_t i) const {
  dds_subscription_matched_status_t st{};
  if (i >= readers_.size() || dds_get_subscription_matched_status(readers_[i], &st) != DDS_RETCODE_OK) return 0;
  return static_cast<int>(st.current_count);
}

CycloneSimCommandSink::CycloneSimCommandSink(bus::CycloneParticipant& participant, const std::string& sim_command_idl)
    : writer_(participant.publisher(ct::kSimCommand)), schema_(IdlSchema::parse(sim_command_idl)) {}

std::optional<std::string> CycloneSimCommandSink::write(const std::string& topic, std::span<const std::uint8_t> cdr) {
  if (topic != ct::kSimCommand.info.name) return "only " + std::string(ct::kSimCommand.info.name) + " is writable";
  try {
    const CdrSample s = decode_cdr(schema_, std::string(ct::kSimCommand.info.type_name), cdr);
    antiswing_msg_SimCommand m{};
    m.timestamp_sample = s.get("timestamp_sample")->u64;
    m.timestamp = s.get("timestamp")->u64;
    m.command_id = static_cast<std::uint32_t>(s.get("command_id")->u64);
    m.kind = static_cast<std::uint8_t>(s.get("kind")->u64);
    for (int i = 0; i < 3; ++i) {
      m.force_W[i] = s.number("force_W[" + std::to_string(i) + "]");
      m.wind_W[i] = s.number("wind_W[" + std::to_string(i) + "]");
    }
    m.duration_s = s.number("duration_s");
    for (const double v :
         {m.force_W[0], m.force_W[1], m.force_W[2], m.wind_W[0], m.wind_W[1], m.wind_W[2], m.duration_s}) {
      if (!std::isfinite(v)) return std::string("non-finite value in SimCommand");
    }
    writer_.publish(m);
  } catch (const CdrError& e) {
    return std::string("not a SimCommand: ") + e.what();
  }
  return std::nullopt;
}

}  // namespace antiswing::recording
