#include "antiswing/bench/pingpong.hpp"

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "antiswing/bus/dds_profiles.hpp"
#include "antiswing/bus/fastdds_bus.hpp"
#include "antiswing/msg/fastdds/vehicle_statePubSubTypes.h"

namespace antiswing::bench {
namespace {

namespace dds = eprosima::fastdds::dds;
using msg::VehicleState;
using Clock = std::chrono::steady_clock;

constexpr const char* kPingTopic = "bench/ping";
constexpr const char* kPongTopic = "bench/pong";
constexpr double kStopMarker = -1.0;  // q[1] of the sample that ends the pong

std::uint64_t now_ns() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count());
}

void check(eprosima::fastrtps::types::ReturnCode_t rc, const char* what) {
  if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
    throw std::runtime_error(std::string("Fast DDS: ") + what + " failed");
}

/// QoS of vehicle/state (sensor preset, topics.md) or of control/wrench (command preset).
template <class Qos>
void set_qos(Qos& q, bool reliable) {
  q.reliability().kind = reliable ? dds::RELIABLE_RELIABILITY_QOS : dds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
  q.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  q.data_sharing().off();
}

/// One participant (the project's profile), a writer on `out` and a reader on `in`.
class Endpoint {
 public:
  Endpoint(const PingPongOptions& opt, const char* out, const char* in, dds::DataReaderListener* listener)
      : type_(new msg::VehicleStatePubSubType()) {
    bus::apply_default_dds_profiles();
    auto* factory = dds::DomainParticipantFactory::get_instance();
    check(factory->load_profiles(), "loading FASTRTPS_DEFAULT_PROFILES_FILE");
    dds::DomainParticipantQos pqos;
    check(factory->get_participant_qos_from_profile(std::string(bus::kFastDdsParticipantProfile), pqos),
          "participant profile");
    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(opt.domain), pqos);
    if (participant_ == nullptr) throw std::runtime_error("Fast DDS: create_participant failed");
    check(type_.register_type(participant_), "register_type");
    auto* t_out = participant_->create_topic(out, type_.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    auto* t_in = participant_->create_topic(in, type_.get_type_name(), dds::TOPIC_QOS_DEFAULT);
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (t_out == nullptr || t_in == nullptr || publisher_ == nullptr || subscriber_ == nullptr)
      throw std::runtime_error("Fast DDS: topic/publisher/subscriber creation failed");
    dds::DataWriterQos wq = dds::DATAWRITER_QOS_DEFAULT;
    set_qos(wq, opt.reliable);
    writer_ = publisher_->create_datawriter(t_out, wq);
    dds::DataReaderQos rq = dds::DATAREADER_QOS_DEFAULT;
    set_qos(rq, opt.reliable);
    reader_ = subscriber_->create_datareader(t_in, rq, listener, dds::StatusMask::data_available());
    if (writer_ == nullptr || reader_ == nullptr) throw std::runtime_error("Fast DDS: writer/reader creation failed");
  }
  ~Endpoint() {
    participant_->delete_contained_entities();
    dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  bool matched() const {
    dds::PublicationMatchedStatus p;
    dds::SubscriptionMatchedStatus s;
    writer_->get_publication_matched_status(p);
    reader_->get_subscription_matched_status(s);
    return p.current_count > 0 && s.current_count > 0;
  }
  dds::DataWriter* writer() const { return writer_; }
  std::uint32_t payload_bytes() const { return type_->m_typeSize; }

 private:
  dds::TypeSupport type_;
  dds::DomainParticipant* participant_ = nullptr;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  dds::DataWriter* writer_ = nullptr;
  dds::DataReader* reader_ = nullptr;
};

/// Ping side: records each answer from the middleware's listener thread.
class PingListener final : public dds::DataReaderListener {
 public:
  void on_data_available(dds::DataReader* reader) override {
    VehicleState s;
    dds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const std::uint64_t t2 = now_ns();
      std::lock_guard lock(m_);
      const auto seq = static_cast<int>(s.q()[0]);
      if (seq != expected_) continue;  // a late answer of a ping already counted lost
      answered_ = true;
      if (counting_) {
        result_.rtt_ns.push_back(static_cast<double>(t2 - s.timestamp_sample()));
        result_.one_way_ns.push_back(static_cast<double>(s.timestamp() - s.timestamp_sample()));
        result_.one_way_ns.push_back(static_cast<double>(t2 - s.timestamp()));
      }
      cv_.notify_all();
    }
  }
  /// Before sending ping `seq`.
  void expect(int seq, bool counting) {
    std::lock_guard lock(m_);
    expected_ = seq;
    counting_ = counting;
    answered_ = false;
  }
  bool wait(std::chrono::nanoseconds timeout) {
    std::unique_lock lock(m_);
    return cv_.wait_for(lock, timeout, [this] { return answered_; });
  }
  bool answered() {
    std::lock_guard lock(m_);
    return answered_;
  }
  PingPongResult take() {
    std::lock_guard lock(m_);
    return std::move(result_);
  }

 private:
  std::mutex m_;
  std::condition_variable cv_;
  int expected_ = -1;
  bool counting_ = false;
  bool answered_ = false;
  PingPongResult result_;
};

/// Pong side: answers every ping from the listener thread.
class PongListener final : public dds::DataReaderListener {
 public:
  void on_data_available(dds::DataReader* reader) override {
    VehicleState s;
    dds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      s.timestamp(now_ns());
      if (s.q()[1] == kStopMarker) stop_ = true;
      if (auto* w = writer_.load(); w != nullptr) w->write(&s);
      last_ns_ = now_ns();
    }
  }
  std::atomic<dds::DataWriter*> writer_{nullptr};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> last_ns_{0};
};

}  // namespace

PingPongResult run_ping(const PingPongOptions& opt) {
  PingListener listener;
  Endpoint ep(opt, kPingTopic, kPongTopic, &listener);
  const auto deadline = Clock::now() + std::chrono::duration<double>(opt.match_timeout_s);
  while (!ep.matched()) {
    if (Clock::now() > deadline) throw std::runtime_error("ping: no pong matched within the timeout");
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  VehicleState s;
  const auto period = opt.rate_hz > 0.0 ? std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / opt.rate_hz))
                                        : std::chrono::nanoseconds(0);
  // An answer later than this counts as lost (best effort drops samples).
  const auto answer_timeout = std::chrono::milliseconds(200);
  int sent = 0, lost = 0;
  auto next = Clock::now();
  for (int k = 0; k < opt.warmup + opt.count; ++k) {
    const bool counting = k >= opt.warmup;
    if (period.count() > 0) {
      next += period;
      std::this_thread::sleep_until(next);  // the loop wakes from idle, like a control loop
    }
    listener.expect(k, counting);
    s.q()[0] = static_cast<double>(k);
    s.timestamp_sample(now_ns());
    ep.writer()->write(&s);
    if (counting) ++sent;
    // Wait for the answer within the period (periodic) or before the next ping (back-to-back).
    const auto wait = period.count() > 0 ? std::min<std::chrono::nanoseconds>(period, answer_timeout) : answer_timeout;
    if (!listener.wait(wait) && counting) ++lost;
    if (period.count() > 0 && Clock::now() > next + period) next = Clock::now();  // no catch-up burst
  }
  // Stop the pong (a few times: best effort may drop one).
  s.q()[0] = -1.0;
  s.q()[1] = kStopMarker;
  for (int k = 0; k < 5; ++k) {
    ep.writer()->write(&s);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  PingPongResult r = listener.take();
  r.sent = sent;
  r.lost = lost;
  r.payload_bytes = ep.payload_bytes();
  return r;
}

void run_pong(const PingPongOptions& opt, double idle_timeout_s) {
  PongListener listener;
  Endpoint ep(opt, kPongTopic, kPingTopic, &listener);
  listener.writer_ = ep.writer();
  const auto start = now_ns();
  listener.last_ns_ = start;
  const auto idle_ns = static_cast<std::uint64_t>(idle_timeout_s * 1e9);
  while (!listener.stop_) {
    if (now_ns() - listener.last_ns_ > idle_ns) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace antiswing::bench
