#include "antiswing/topic/observer.hpp"

#include <dds/ddsi/ddsi_serdata.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "antiswing/recording/cyclone_cdr.hpp"

namespace antiswing::topic {

void visit_config(config::Visitor& v, TopicToolConfig& c) {
  using config::field;
  field(v, "discovery_s", c.discovery_s,
        {.unit = "s", .min = 0.1, .max = 60.0, .description = "topic list: time to collect the built-in topics"});
  field(
      v, "timeout_s", c.timeout_s,
      {.unit = "s", .min = 0.1, .max = 3600.0, .description = "echo/hz/delay/safety: no sample for this long: exit 1"});
  field(v, "answer_s", c.answer_s,
        {.unit = "s",
         .min = 0.1,
         .max = 60.0,
         .description = "arm/disarm/kill/push/wind/clasp/unclasp: time for a subscriber to match and to answer"});
  field(v, "window", c.window, {.unit = "", .min = 2, .max = 100000, .description = "hz/delay: samples in the window"});
  field(v, "report_period_s", c.report_period_s,
        {.unit = "s", .min = 0.05, .max = 60.0, .description = "hz/delay: one statistics line per period"});
}

EndpointQos endpoint_qos(const dds_qos_t* q) {
  EndpointQos out;
  dds_reliability_kind_t rk = DDS_RELIABILITY_BEST_EFFORT;
  dds_duration_t blocking = 0;
  if (dds_qget_reliability(q, &rk, &blocking)) out.reliable = rk == DDS_RELIABILITY_RELIABLE;
  dds_durability_kind_t dk = DDS_DURABILITY_VOLATILE;
  if (dds_qget_durability(q, &dk)) out.transient_local = dk != DDS_DURABILITY_VOLATILE;
  dds_history_kind_t hk = DDS_HISTORY_KEEP_LAST;
  int32_t depth = 1;
  if (dds_qget_history(q, &hk, &depth)) {
    out.keep_all = hk == DDS_HISTORY_KEEP_ALL;
    out.depth = depth;
  } else {
    out.depth = 0;  // SEDP carries no history: a remote endpoint's is unknown
  }
  dds_duration_t deadline = DDS_INFINITY;
  if (dds_qget_deadline(q, &deadline)) out.deadline_ns = deadline == DDS_INFINITY ? 0 : deadline;
  return out;
}

std::string policy_name(dds_qos_policy_id_t id) {
  switch (id) {
    case DDS_DURABILITY_QOS_POLICY_ID: return "DURABILITY";
    case DDS_PRESENTATION_QOS_POLICY_ID: return "PRESENTATION";
    case DDS_DEADLINE_QOS_POLICY_ID: return "DEADLINE";
    case DDS_LATENCYBUDGET_QOS_POLICY_ID: return "LATENCY_BUDGET";
    case DDS_OWNERSHIP_QOS_POLICY_ID: return "OWNERSHIP";
    case DDS_LIVELINESS_QOS_POLICY_ID: return "LIVELINESS";
    case DDS_PARTITION_QOS_POLICY_ID: return "PARTITION";
    case DDS_RELIABILITY_QOS_POLICY_ID: return "RELIABILITY";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID: return "DESTINATION_ORDER";
    case DDS_HISTORY_QOS_POLICY_ID: return "HISTORY";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID: return "DATA_REPRESENTATION";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID: return "TYPE_CONSISTENCY_ENFORCEMENT";
    default: return "policy " + std::to_string(static_cast<int>(id));
  }
}

Discovery::Discovery(bus::CycloneParticipant& dp) {
  if (dds_get_guid(dp.handle(), &self_) != DDS_RETCODE_OK) std::memset(&self_, 0, sizeof self_);
  pubs_ = dds_create_reader(dp.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  subs_ = dds_create_reader(dp.handle(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr);
  if (pubs_ < 0 || subs_ < 0) throw std::runtime_error("Cyclone DDS: cannot read the built-in topics");
}

Discovery::~Discovery() {
  dds_delete(pubs_);
  dds_delete(subs_);
}

void Discovery::take(dds_entity_t reader, bool writer) {
  constexpr std::size_t kBatch = 32;
  void* buf[kBatch] = {};
  dds_sample_info_t info[kBatch];
  for (;;) {
    const dds_return_t n = dds_take(reader, buf, info, kBatch, kBatch);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      const auto& si = info[i];
      if (!si.valid_data || si.instance_state != DDS_IST_ALIVE) {
        endpoints_.erase(si.instance_handle);
        continue;
      }
      const auto* e = static_cast<const dds_builtintopic_endpoint_t*>(buf[i]);
      // Our own participant (its prefix: the first 12 bytes of the GUID) is not part of the graph.
      if (std::memcmp(e->participant_key.v, self_.v, 12) == 0) continue;
      Endpoint ep;
      ep.topic = e->topic_name ? e->topic_name : "";
      ep.type = e->type_name ? e->type_name : "";
      static constexpr char kHex[] = "0123456789abcdef";
      for (int b = 0; b < 12; ++b) {
        ep.participant += kHex[e->participant_key.v[b] >> 4];
        ep.participant += kHex[e->participant_key.v[b] & 0xf];
      }
      ep.writer = writer;
      if (e->qos) ep.qos = endpoint_qos(e->qos);
      endpoints_[si.instance_handle] = std::move(ep);
    }
    dds_return_loan(reader, buf, n);
  }
}

void Discovery::poll() {
  take(pubs_, true);
  take(subs_, false);
}

std::vector<Endpoint> Discovery::endpoints() const {
  std::vector<Endpoint> out;
  out.reserve(endpoints_.size());
  for (const auto& [h, e] : endpoints_) out.push_back(e);
  return out;
}

std::vector<Endpoint> Discovery::writers(const std::string& topic) const {
  std::vector<Endpoint> out;
  for (const auto& [h, e] : endpoints_) {
    if (e.writer && e.topic == topic) out.push_back(e);
  }
  return out;
}

const dds_topic_descriptor_t* descriptor_for_type(const std::string& type) {
  for (const auto& t : bus::topic_info::kAll) {
    if (t.type_name == type) return recording::cyclone_descriptor_for(t);
  }
  return nullptr;
}

CdrReader::CdrReader(bus::CycloneParticipant& dp, const std::string& topic, const std::string& type,
                     const EndpointQos& qos) {
  const dds_topic_descriptor_t* desc = descriptor_for_type(type);
  if (!desc) throw std::runtime_error("type " + type + " is not a type of this build's idl/");
  const dds_entity_t t = dds_create_topic(dp.handle(), desc, topic.c_str(), nullptr, nullptr);
  if (t < 0) throw std::runtime_error("cannot create topic " + topic + ": " + dds_strretcode(t));
  bus::QosSpec spec;
  spec.reliable = qos.reliable;
  spec.transient_local = qos.transient_local;
  spec.depth = std::max(qos.depth, 64);  // a history deep enough that a 1 kHz poll loses nothing
  spec.deadline_ns = qos.deadline_ns;
  dds_qos_t* q = bus::make_cyclone_qos(spec);
  reader_ = dds_create_reader(dp.handle(), t, q, nullptr);
  dds_delete_qos(q);
  if (reader_ < 0) throw std::runtime_error("cannot create a reader on " + topic + ": " + dds_strretcode(reader_));
}

CdrReader::~CdrReader() { dds_delete(reader_); }

std::size_t CdrReader::take(const std::function<void(std::span<const std::uint8_t>)>& sink) {
  std::size_t n = 0;
  struct ddsi_serdata* sd = nullptr;
  dds_sample_info_t info{};
  while (dds_takecdr(reader_, &sd, 1, &info, DDS_ANY_STATE) > 0) {
    if (info.valid_data) {
      const std::uint32_t size = ddsi_serdata_size(sd);
      buf_.resize(size);
      ddsi_serdata_to_ser(sd, 0, size, buf_.data());
      sink(buf_);
      ++n;
    }
    ddsi_serdata_unref(sd);
    sd = nullptr;
  }
  return n;
}

int CdrReader::matched_writers() const {
  dds_subscription_matched_status_t st{};
  if (dds_get_subscription_matched_status(reader_, &st) != DDS_RETCODE_OK) return 0;
  return static_cast<int>(st.current_count);
}

std::pair<std::uint32_t, std::string> CdrReader::incompatible() const {
  dds_requested_incompatible_qos_status_t st{};
  if (dds_get_requested_incompatible_qos_status(reader_, &st) != DDS_RETCODE_OK || st.total_count == 0) return {0, ""};
  return {st.total_count, policy_name(static_cast<dds_qos_policy_id_t>(st.last_policy_id))};
}

}  // namespace antiswing::topic
