#pragma once
/// Ports of the recorder and the live view: where serialized samples come from (a Cyclone
/// DDS observer in the process, a queue in tests) and where client publishes go.
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "antiswing/bus/topic_names.hpp"

namespace antiswing::recording {

/// Serialized samples of a fixed list of topics.
class CdrSource {
 public:
  virtual ~CdrSource() = default;
  /// The topics, in a fixed order; poll() reports samples by index into this list.
  virtual const std::vector<bus::TopicInfo>& topics() const = 0;
  /// Hands every sample received since the last poll to `sink` (topic index, CDR bytes with
  /// their 4-byte encapsulation header, exactly as received). Returns the number handed.
  virtual std::size_t poll(const std::function<void(std::size_t topic, std::span<const std::uint8_t> cdr)>& sink) = 0;
};

/// Writes serialized samples on a topic; returns an error text to refuse.
class CdrSink {
 public:
  virtual ~CdrSink() = default;
  virtual std::optional<std::string> write(const std::string& topic, std::span<const std::uint8_t> cdr) = 0;
};

/// In-memory CdrSource (tests, lockstep runs).
class QueueCdrSource final : public CdrSource {
 public:
  explicit QueueCdrSource(std::vector<bus::TopicInfo> topics) : topics_(std::move(topics)) {}
  const std::vector<bus::TopicInfo>& topics() const override { return topics_; }
  void push(std::size_t topic, std::vector<std::uint8_t> cdr) { queue_.emplace_back(topic, std::move(cdr)); }
  std::size_t poll(const std::function<void(std::size_t, std::span<const std::uint8_t>)>& sink) override {
    std::size_t n = 0;
    while (!queue_.empty()) {
      sink(queue_.front().first, queue_.front().second);
      queue_.pop_front();
      ++n;
    }
    return n;
  }

 private:
  std::vector<bus::TopicInfo> topics_;
  std::deque<std::pair<std::size_t, std::vector<std::uint8_t>>> queue_;
};

}  // namespace antiswing::recording
