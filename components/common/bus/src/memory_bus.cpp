#include "antiswing/bus/memory_bus.hpp"

#include <algorithm>
#include <deque>
#include <stdexcept>
#include <vector>

namespace antiswing::bus {

class MemoryReader;

struct MemoryBus::Channel {
  Channel(MemoryBus& b, const detail::ErasedTopic& t) : bus(b), topic(t), info(*t.info) {}
  MemoryBus& bus;
  detail::ErasedTopic topic;
  TopicInfo info;
  std::int64_t latency_ns = 0;
  std::uint64_t published = 0;
  struct Stamped {
    std::int64_t visible_after_ns;  // visible once now > this
    std::shared_ptr<const void> sample;
  };
  std::deque<Stamped> retained;  // last `depth` samples (transient-local)
  std::vector<MemoryReader*> readers;
  int writers = 0;
};

namespace {
std::size_t depth_of(const TopicInfo& info) { return static_cast<std::size_t>(std::max(info.qos.depth, 1)); }
}  // namespace

class MemoryReader final : public detail::ReaderImpl {
 public:
  explicit MemoryReader(MemoryBus::Channel& ch) : ch_(ch) {
    ch_.readers.push_back(this);
    if (ch_.info.qos.transient_local) pending_.assign(ch_.retained.begin(), ch_.retained.end());
  }
  ~MemoryReader() override { std::erase(ch_.readers, this); }
  MemoryReader(const MemoryReader&) = delete;
  MemoryReader& operator=(const MemoryReader&) = delete;

  void deliver(const MemoryBus::Channel::Stamped& s) { pending_.push_back(s); }

  std::size_t take(void* scratch, const std::function<void()>& sink) override {
    const std::int64_t now = ch_.bus.now();
    // Pending samples are in publication order; with one latency per topic also in visibility order.
    while (!pending_.empty() && pending_.front().visible_after_ns < now) {
      visible_.push_back(std::move(pending_.front().sample));
      pending_.pop_front();
      while (visible_.size() > depth_of(ch_.info)) visible_.pop_front();  // keep-last
    }
    const std::size_t n = visible_.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::shared_ptr<const void> s = std::move(visible_.front());
      visible_.pop_front();
      ch_.topic.copy(scratch, s.get());
      sink();
    }
    return n;
  }
  int matched_writers() const override { return ch_.writers; }

 private:
  MemoryBus::Channel& ch_;
  std::deque<MemoryBus::Channel::Stamped> pending_;
  std::deque<std::shared_ptr<const void>> visible_;
};

namespace {
class MemoryWriter final : public detail::WriterImpl {
 public:
  MemoryWriter(MemoryBus::Channel& ch, MemoryBus::Tap* tap) : ch_(ch), tap_(tap) { ++ch_.writers; }
  ~MemoryWriter() override { --ch_.writers; }
  MemoryWriter(const MemoryWriter&) = delete;
  MemoryWriter& operator=(const MemoryWriter&) = delete;
  void write(const void* sample) override {
    const std::int64_t now = ch_.bus.now();
    ++ch_.published;
    if (*tap_) (*tap_)(ch_.topic, sample, now);
    if (ch_.readers.empty() && !ch_.info.qos.transient_local) return;
    const MemoryBus::Channel::Stamped s{now + ch_.latency_ns, ch_.topic.clone(sample)};
    if (ch_.info.qos.transient_local) {
      ch_.retained.push_back(s);
      while (ch_.retained.size() > depth_of(ch_.info)) ch_.retained.pop_front();
    }
    for (MemoryReader* r : ch_.readers) r->deliver(s);
  }
  int matched_readers() const override { return static_cast<int>(ch_.readers.size()); }
  bool wait_for_acks(std::chrono::nanoseconds /*timeout*/) override { return true; }

 private:
  MemoryBus::Channel& ch_;
  MemoryBus::Tap* tap_;
};
}  // namespace

MemoryBus::MemoryBus() = default;
MemoryBus::~MemoryBus() = default;

MemoryBus::Channel& MemoryBus::channel(const detail::ErasedTopic& topic) {
  auto it = channels_.find(topic.info->name);
  if (it == channels_.end()) {
    it = channels_.emplace(std::string(topic.info->name), std::make_unique<Channel>(*this, topic)).first;
    if (const auto l = latency_ns_.find(topic.info->name); l != latency_ns_.end()) it->second->latency_ns = l->second;
  } else if (it->second->topic.type != topic.type) {
    throw std::logic_error("MemoryBus: topic '" + std::string(topic.info->name) + "' used with two message types");
  }
  return *it->second;
}

void MemoryBus::set_latency(std::string_view topic, std::int64_t latency_ns) {
  if (latency_ns < 0) throw std::invalid_argument("MemoryBus: negative latency on " + std::string(topic));
  latency_ns_[std::string(topic)] = latency_ns;
  if (const auto it = channels_.find(topic); it != channels_.end()) it->second->latency_ns = latency_ns;
}

std::uint64_t MemoryBus::publish_count(std::string_view name) const {
  const auto it = channels_.find(name);
  return it == channels_.end() ? 0 : it->second->published;
}

std::unique_ptr<detail::WriterImpl> MemoryBus::create_writer(const detail::ErasedTopic& topic) {
  return std::make_unique<MemoryWriter>(channel(topic), &tap_);
}

std::unique_ptr<detail::ReaderImpl> MemoryBus::create_reader(const detail::ErasedTopic& topic) {
  return std::make_unique<MemoryReader>(channel(topic));
}

}  // namespace antiswing::bus
