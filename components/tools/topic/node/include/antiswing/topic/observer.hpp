#pragma once
/// The Cyclone DDS half of antiswing-topic (docs/tools.md): an observer participant that
/// reads the built-in topics DCPSPublication / DCPSSubscription, generic CDR readers created
/// with a discovered writer's QoS, and the QoS-status checks that say why a reader did not
/// match. Cyclone DDS, not Fast DDS: the tools share no middleware code with the graph.
#include <dds/dds.h>

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "antiswing/bus/cyclone.hpp"
#include "antiswing/config/schema.hpp"
#include "antiswing/topic/topic_core.hpp"

namespace antiswing::topic {

/// config/topic.yaml: timeouts and windows of the topic tools (every one also a flag).
struct TopicToolConfig {
  double discovery_s = 1.5;      ///< time to wait for the built-in topics before `list` prints, s
  double timeout_s = 5.0;        ///< echo/hz/delay/safety: no sample for this long -> exit 1, s
  double answer_s = 5.0;         ///< arm/disarm/kill/push...: wait this long for a subscriber and an answer, s
  int window = 100;              ///< hz/delay: samples in the statistics window
  double report_period_s = 1.0;  ///< hz/delay: one line per period, s
};
void visit_config(config::Visitor& v, TopicToolConfig& c);

/// Endpoints of other participants on the domain, from the built-in topics.
class Discovery {
 public:
  explicit Discovery(bus::CycloneParticipant& dp);
  ~Discovery();
  Discovery(const Discovery&) = delete;
  Discovery& operator=(const Discovery&) = delete;
  /// Takes what the built-in readers received (new, changed and gone endpoints).
  void poll();
  std::vector<Endpoint> endpoints() const;
  /// Writers of `topic` seen so far.
  std::vector<Endpoint> writers(const std::string& topic) const;

 private:
  void take(dds_entity_t reader, bool writer);
  dds_guid_t self_{};
  dds_entity_t pubs_ = 0;
  dds_entity_t subs_ = 0;
  std::map<dds_instance_handle_t, Endpoint> endpoints_;
};

/// The QoS of a built-in endpoint sample in the tools' terms.
EndpointQos endpoint_qos(const dds_qos_t* q);

/// DDS name of a QoS policy id ("RELIABILITY", "DURABILITY", "DEADLINE", ...).
std::string policy_name(dds_qos_policy_id_t id);

/// A reader of serialized samples of one topic of the project's types, with a chosen QoS.
class CdrReader {
 public:
  /// Throws std::runtime_error if the type has no Cyclone descriptor in this build.
  CdrReader(bus::CycloneParticipant& dp, const std::string& topic, const std::string& type, const EndpointQos& qos);
  ~CdrReader();
  CdrReader(const CdrReader&) = delete;
  CdrReader& operator=(const CdrReader&) = delete;
  /// Hands every sample taken to sink (CDR bytes with their encapsulation header); returns how many.
  std::size_t take(const std::function<void(std::span<const std::uint8_t>)>& sink);
  int matched_writers() const;
  /// The policy of the last requested-incompatible-QoS event and the event count (0: none).
  std::pair<std::uint32_t, std::string> incompatible() const;

 private:
  dds_entity_t reader_ = 0;
  std::vector<std::uint8_t> buf_;
};

/// The Cyclone descriptor of a project type name, or nullptr.
const dds_topic_descriptor_t* descriptor_for_type(const std::string& type);

}  // namespace antiswing::topic
