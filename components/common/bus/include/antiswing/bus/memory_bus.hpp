#pragma once
/// In-memory Bus for the lockstep runner (components/launch/lockstep): a sibling of FakeBus
/// that records nothing (a 60 s flight does not grow memory) and delivers on a simulated
/// clock. Single-threaded and deterministic.
///
/// Delivery: the runner sets the bus time with set_now(t_ns) before it steps a node. A sample
/// published at time t_pub on a topic with latency d (set_latency, 0 by default) becomes
/// visible to a subscriber at its first poll with now > t_pub + d: at the subscriber's next
/// tick at the earliest, whatever the order in which nodes are stepped at one instant (a law
/// without delay margin fails here as it would in the air). Readers keep the topic's history
/// depth of visible samples (keep-last); transient-local topics hand their last `depth`
/// samples to readers created later, like DDS.
///
/// A tap (set_tap) sees every sample as it is published, with its topic and publish time: the
/// eval's MCAP writer serialises them.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "antiswing/bus/bus.hpp"

namespace antiswing::bus {

class MemoryBus final : public Bus {
 public:
  /// Called for every published sample: its topic (type erased), the sample (a T of the
  /// topic), the bus time of the publication, ns.
  using Tap = std::function<void(const detail::ErasedTopic& topic, const void* sample, std::int64_t t_ns)>;

  MemoryBus();
  ~MemoryBus() override;

  std::string_view vendor() const override { return "memory"; }

  /// The bus time, ns: samples published now are stamped with it; polls see what is visible at it.
  void set_now(std::int64_t t_ns) { now_ns_ = t_ns; }
  [[nodiscard]] std::int64_t now() const { return now_ns_; }
  /// Extra delivery delay of the topic named `topic`, ns (>= 0).
  void set_latency(std::string_view topic, std::int64_t latency_ns);
  void set_tap(Tap tap) { tap_ = std::move(tap); }
  /// Samples published on the topic named `name` so far (a count, not a record).
  [[nodiscard]] std::uint64_t publish_count(std::string_view name) const;

  struct Channel;

 protected:
  std::unique_ptr<detail::WriterImpl> create_writer(const detail::ErasedTopic& topic) override;
  std::unique_ptr<detail::ReaderImpl> create_reader(const detail::ErasedTopic& topic) override;

 private:
  Channel& channel(const detail::ErasedTopic& topic);

  std::map<std::string, std::unique_ptr<Channel>, std::less<>> channels_;
  std::map<std::string, std::int64_t, std::less<>> latency_ns_;
  std::int64_t now_ns_ = 0;
  Tap tap_;
};

}  // namespace antiswing::bus
