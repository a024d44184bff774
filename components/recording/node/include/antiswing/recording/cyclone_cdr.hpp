#pragma once
/// Cyclone DDS side of the recorder and the live view: an observer that joins any running
/// graph and takes each sample's serialized CDR (dds_takecdr: encapsulation header + payload
/// as it came off the wire), and a writer for client publishes on sim/command.
#include <dds/dds.h>

#include <memory>
#include <string>
#include <vector>

#include "antiswing/bus/cyclone.hpp"
#include "antiswing/recording/cdr_port.hpp"
#include "antiswing/recording/idl.hpp"

namespace antiswing::recording {

/// The Cyclone topic descriptor of a topic of the graph (by DDS type name), or nullptr.
const dds_topic_descriptor_t* cyclone_descriptor_for(const bus::TopicInfo& topic);

/// Readers on `topics` with the topics' QoS presets (so they match the graph's writers), a
/// history of at least `depth` samples so a poll at the loop rate loses none.
class CycloneCdrSource final : public CdrSource {
 public:
  /// Throws std::runtime_error if a topic has no descriptor or a reader cannot be made.
  CycloneCdrSource(bus::CycloneParticipant& participant, std::vector<bus::TopicInfo> topics, int depth);
  ~CycloneCdrSource() override;
  CycloneCdrSource(const CycloneCdrSource&) = delete;
  CycloneCdrSource& operator=(const CycloneCdrSource&) = delete;
  const std::vector<bus::TopicInfo>& topics() const override { return topics_; }
  std::size_t poll(const std::function<void(std::size_t, std::span<const std::uint8_t>)>& sink) override;
  /// Writers matched on topic i (for "waiting for the graph" logs and tests).
  int matched_writers(std::size_t i) const;

 private:
  std::vector<bus::TopicInfo> topics_;
  std::vector<dds_entity_t> readers_;
  std::vector<std::uint8_t> buf_;
};

/// Client publishes from the live view: sim/command only. Each sample is decoded with the
/// topic's IDL schema (a sample that does not decode is refused with the reason) and written
/// with the topic's QoS.
class CycloneSimCommandSink final : public CdrSink {
 public:
  CycloneSimCommandSink(bus::CycloneParticipant& participant, const std::string& sim_command_idl);
  std::optional<std::string> write(const std::string& topic, std::span<const std::uint8_t> cdr) override;

 private:
  bus::Publisher<antiswing_msg_SimCommand> writer_;
  IdlSchema schema_;
};

}  // namespace antiswing::recording
