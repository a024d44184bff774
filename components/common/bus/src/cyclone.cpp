#include "antiswing/bus/cyclone.hpp"

#include <stdexcept>

#include "antiswing/bus/dds_profiles.hpp"

namespace antiswing::bus {
namespace {

class CycloneWriterImpl final : public detail::WriterImpl {
 public:
  explicit CycloneWriterImpl(dds_entity_t w) : w_(w) {}
  ~CycloneWriterImpl() override { dds_delete(w_); }
  CycloneWriterImpl(const CycloneWriterImpl&) = delete;
  CycloneWriterImpl& operator=(const CycloneWriterImpl&) = delete;
  void write(const void* sample) override { dds_write(w_, sample); }
  bool wait_for_acks(std::chrono::nanoseconds timeout) override {
    return dds_wait_for_acks(w_, static_cast<dds_duration_t>(timeout.count())) == DDS_RETCODE_OK;
  }
  int matched_readers() const override {
    dds_publication_matched_status_t st{};
    if (dds_get_publication_matched_status(w_, &st) != DDS_RETCODE_OK) return 0;
    return static_cast<int>(st.current_count);
  }

 private:
  dds_entity_t w_;
};

class CycloneReaderImpl final : public detail::ReaderImpl {
 public:
  explicit CycloneReaderImpl(dds_entity_t r) : r_(r) {}
  ~CycloneReaderImpl() override { dds_delete(r_); }
  CycloneReaderImpl(const CycloneReaderImpl&) = delete;
  CycloneReaderImpl& operator=(const CycloneReaderImpl&) = delete;
  std::size_t take(void* scratch, const std::function<void()>& sink) override {
    std::size_t n = 0;
    void* samples[1] = {scratch};  // fixed-size types: Cyclone copies into our buffer
    dds_sample_info_t info{};
    while (dds_take(r_, samples, &info, 1, 1) > 0) {
      if (!info.valid_data) continue;
      ++n;
      sink();
    }
    return n;
  }
  int matched_writers() const override {
    dds_subscription_matched_status_t st{};
    if (dds_get_subscription_matched_status(r_, &st) != DDS_RETCODE_OK) return 0;
    return static_cast<int>(st.current_count);
  }

 private:
  dds_entity_t r_;
};

}  // namespace

dds_qos_t* make_cyclone_qos(const QosSpec& spec) {
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, spec.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT, DDS_MSECS(100));
  dds_qset_durability(q, spec.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, spec.depth);
  dds_qset_deadline(q, spec.deadline_ns > 0 ? spec.deadline_ns : DDS_INFINITY);
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_INFINITY);
  dds_qset_ownership(q, DDS_OWNERSHIP_SHARED);
  dds_qset_destination_order(q, DDS_DESTINATIONORDER_BY_RECEPTION_TIMESTAMP);
  return q;
}

CycloneParticipant::CycloneParticipant(int domain) {
  apply_default_dds_profiles();
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (participant_ < 0) {
    throw std::runtime_error(std::string("Cyclone DDS: cannot create participant: ") + dds_strretcode(participant_) +
                             " (CYCLONEDDS_URI=" + apply_default_dds_profiles().cyclonedds_uri + ")");
  }
}

CycloneParticipant::~CycloneParticipant() { dds_delete(participant_); }

dds_entity_t CycloneParticipant::topic_for(const TopicInfo& info, const dds_topic_descriptor_t* desc) {
  const auto it = topics_.find(info.name);
  if (it != topics_.end()) return it->second;
  if (std::string_view(desc->m_typename) != info.type_name) {
    throw std::logic_error("Cyclone DDS: descriptor " + std::string(desc->m_typename) + " used for topic " +
                           std::string(info.name));
  }
  const dds_entity_t t = dds_create_topic(participant_, desc, std::string(info.name).c_str(), nullptr, nullptr);
  if (t < 0)
    throw std::runtime_error("Cyclone DDS: cannot create topic " + std::string(info.name) + ": " + dds_strretcode(t));
  topics_.emplace(std::string(info.name), t);
  return t;
}

std::unique_ptr<detail::WriterImpl> CycloneParticipant::create_writer(const TopicInfo& info,
                                                                      const dds_topic_descriptor_t* desc) {
  dds_qos_t* q = make_cyclone_qos(info.qos);
  const dds_entity_t w = dds_create_writer(participant_, topic_for(info, desc), q, nullptr);
  dds_delete_qos(q);
  if (w < 0)
    throw std::runtime_error("Cyclone DDS: cannot create writer on " + std::string(info.name) + ": " +
                             dds_strretcode(w));
  return std::make_unique<CycloneWriterImpl>(w);
}

std::unique_ptr<detail::ReaderImpl> CycloneParticipant::create_reader(const TopicInfo& info,
                                                                      const dds_topic_descriptor_t* desc) {
  dds_qos_t* q = make_cyclone_qos(info.qos);
  const dds_entity_t r = dds_create_reader(participant_, topic_for(info, desc), q, nullptr);
  dds_delete_qos(q);
  if (r < 0)
    throw std::runtime_error("Cyclone DDS: cannot create reader on " + std::string(info.name) + ": " +
                             dds_strretcode(r));
  return std::make_unique<CycloneReaderImpl>(r);
}

}  // namespace antiswing::bus
