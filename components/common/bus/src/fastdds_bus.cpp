#include "antiswing/bus/fastdds_bus.hpp"

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <stdexcept>

#include "antiswing/bus/dds_profiles.hpp"

#if defined(__SANITIZE_ADDRESS__)
// libfastrtps 2.9.1 (Debian) itself trips ASan's new-delete-type-mismatch check inside
// RTPSReader::~RTPSReader() when any DataReader is deleted (sized delete of a different
// size, all frames inside the library). Every process that uses Fast DDS through this
// library gets that single check switched off; everything else ASan checks stays on.
extern "C" const char* __asan_default_options() { return "new_delete_type_mismatch=0"; }
#endif

namespace antiswing::bus {
namespace dds = eprosima::fastdds::dds;

namespace {

eprosima::fastrtps::Duration_t duration_of(std::int64_t ns) {
  if (ns <= 0) return eprosima::fastrtps::c_TimeInfinite;
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1'000'000'000),
                                        static_cast<std::uint32_t>(ns % 1'000'000'000));
}

template <class Qos>
void apply(const QosSpec& q, Qos& qos) {
  qos.reliability().kind = q.reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind = q.transient_local ? dds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::VOLATILE_DURABILITY_QOS;
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = q.depth;
  qos.deadline().period = duration_of(q.deadline_ns);
  qos.liveliness().kind = dds::AUTOMATIC_LIVELINESS_QOS;
  qos.liveliness().lease_duration = eprosima::fastrtps::c_TimeInfinite;
  qos.ownership().kind = dds::SHARED_OWNERSHIP_QOS;
  qos.destination_order().kind = dds::BY_RECEPTION_TIMESTAMP_DESTINATIONORDER_QOS;
  qos.data_sharing().off();
}

void check(eprosima::fastrtps::types::ReturnCode_t rc, const char* what) {
  if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(std::string("Fast DDS: ") + what + " failed");
}

class FastWriter final : public detail::WriterImpl {
 public:
  FastWriter(dds::Publisher* pub, dds::DataWriter* w) : pub_(pub), w_(w) {}
  ~FastWriter() override { pub_->delete_datawriter(w_); }
  FastWriter(const FastWriter&) = delete;
  FastWriter& operator=(const FastWriter&) = delete;
  void write(const void* sample) override { w_->write(const_cast<void*>(sample)); }
  bool wait_for_acks(std::chrono::nanoseconds timeout) override {
    const std::int64_t ns = timeout.count();
    return w_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<std::int32_t>(ns / 1'000'000'000), static_cast<std::uint32_t>(ns % 1'000'000'000))) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }
  int matched_readers() const override {
    dds::PublicationMatchedStatus st;
    w_->get_publication_matched_status(st);
    return st.current_count;
  }

 private:
  dds::Publisher* pub_;
  dds::DataWriter* w_;
};

class FastReader final : public detail::ReaderImpl {
 public:
  FastReader(dds::Subscriber* sub, dds::DataReader* r) : sub_(sub), r_(r) {}
  ~FastReader() override { sub_->delete_datareader(r_); }
  FastReader(const FastReader&) = delete;
  FastReader& operator=(const FastReader&) = delete;
  std::size_t take(void* scratch, const std::function<void()>& sink) override {
    std::size_t n = 0;
    dds::SampleInfo info;
    while (r_->take_next_sample(scratch, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      ++n;
      sink();
    }
    return n;
  }
  int matched_writers() const override {
    dds::SubscriptionMatchedStatus st;
    r_->get_subscription_matched_status(st);
    return st.current_count;
  }

 private:
  dds::Subscriber* sub_;
  dds::DataReader* r_;
};

}  // namespace

FastDdsBus::FastDdsBus(int domain, std::string_view participant_name) : domain_(domain) {
  apply_default_dds_profiles();
  auto* factory = dds::DomainParticipantFactory::get_instance();
  check(factory->load_profiles(), "loading FASTRTPS_DEFAULT_PROFILES_FILE");
  dds::DomainParticipantQos pqos;
  if (factory->get_participant_qos_from_profile(std::string(kFastDdsParticipantProfile), pqos) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw std::runtime_error("Fast DDS: profile '" + std::string(kFastDdsParticipantProfile) + "' not found in " +
                             std::string(apply_default_dds_profiles().fastdds_profiles_file));
  }
  pqos.name(std::string(participant_name));
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(domain), pqos);
  if (participant_ == nullptr)
    throw std::runtime_error("Fast DDS: cannot create participant on domain " + std::to_string(domain));
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw std::runtime_error("Fast DDS: cannot create publisher/subscriber");
  }
}

FastDdsBus::~FastDdsBus() {
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* FastDdsBus::topic_for(const detail::ErasedTopic& topic) {
  const auto it = topics_.find(topic.info->name);
  if (it != topics_.end()) return it->second;
  dds::TypeSupport ts(topic.make_fastdds_type());
  if (ts.get_type_name() != topic.info->type_name)
    throw std::logic_error("Fast DDS: type name mismatch for " + ts.get_type_name());
  check(participant_->register_type(ts), "register_type");
  dds::Topic* t = participant_->create_topic(std::string(topic.info->name), ts.get_type_name(), dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) throw std::runtime_error("Fast DDS: cannot create topic " + std::string(topic.info->name));
  topics_.emplace(std::string(topic.info->name), t);
  return t;
}

std::unique_ptr<detail::WriterImpl> FastDdsBus::create_writer(const detail::ErasedTopic& topic) {
  dds::DataWriterQos qos = publisher_->get_default_datawriter_qos();
  apply(topic.info->qos, qos);
  dds::DataWriter* w = publisher_->create_datawriter(topic_for(topic), qos);
  if (w == nullptr) throw std::runtime_error("Fast DDS: cannot create writer on " + std::string(topic.info->name));
  return std::make_unique<FastWriter>(publisher_, w);
}

std::unique_ptr<detail::ReaderImpl> FastDdsBus::create_reader(const detail::ErasedTopic& topic) {
  dds::DataReaderQos qos = subscriber_->get_default_datareader_qos();
  apply(topic.info->qos, qos);
  dds::DataReader* r = subscriber_->create_datareader(topic_for(topic), qos);
  if (r == nullptr) throw std::runtime_error("Fast DDS: cannot create reader on " + std::string(topic.info->name));
  return std::make_unique<FastReader>(subscriber_, r);
}

}  // namespace antiswing::bus
