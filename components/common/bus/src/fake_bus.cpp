#include "antiswing/bus/fake_bus.hpp"

#include <algorithm>
#include <deque>
#include <stdexcept>

namespace antiswing::bus {

class FakeReader;

struct FakeBus::Channel {
  explicit Channel(const detail::ErasedTopic& t) : info(*t.info), type(t.type), copy(t.copy) {}
  TopicInfo info;
  std::type_index type;
  void (*copy)(void*, const void*);
  std::vector<std::shared_ptr<const void>> history;  // every sample, for the test
  std::deque<std::shared_ptr<const void>> retained;  // last `depth` samples (transient-local)
  std::vector<FakeReader*> readers;
  int writers = 0;
};

namespace {
const std::vector<std::shared_ptr<const void>> kNoHistory;

std::size_t depth_of(const TopicInfo& info) { return static_cast<std::size_t>(std::max(info.qos.depth, 1)); }
}  // namespace

class FakeReader final : public detail::ReaderImpl {
 public:
  explicit FakeReader(FakeBus::Channel& ch) : ch_(ch) {
    ch_.readers.push_back(this);
    if (ch_.info.qos.transient_local) queue_.assign(ch_.retained.begin(), ch_.retained.end());
  }
  ~FakeReader() override { std::erase(ch_.readers, this); }
  FakeReader(const FakeReader&) = delete;
  FakeReader& operator=(const FakeReader&) = delete;

  void deliver(std::shared_ptr<const void> sample) {
    queue_.push_back(std::move(sample));
    while (queue_.size() > depth_of(ch_.info)) queue_.pop_front();  // keep-last
  }

  std::size_t take(void* scratch, const std::function<void()>& sink) override {
    // Only what is queued now: a sample published from inside sink() waits for the next poll.
    const std::size_t n = queue_.size();
    for (std::size_t i = 0; i < n; ++i) {
      const std::shared_ptr<const void> s = std::move(queue_.front());
      queue_.pop_front();
      ch_.copy(scratch, s.get());
      sink();
    }
    return n;
  }
  int matched_writers() const override { return ch_.writers; }

 private:
  FakeBus::Channel& ch_;
  std::deque<std::shared_ptr<const void>> queue_;
};

namespace {
void deliver(FakeBus::Channel& ch, const detail::ErasedTopic& t, const void* sample) {
  std::shared_ptr<const void> copy = t.clone(sample);
  ch.history.push_back(copy);
  if (ch.info.qos.transient_local) {
    ch.retained.push_back(copy);
    while (ch.retained.size() > depth_of(ch.info)) ch.retained.pop_front();
  }
  for (FakeReader* r : ch.readers) r->deliver(copy);
}

class FakeWriter final : public detail::WriterImpl {
 public:
  FakeWriter(FakeBus::Channel& ch, const detail::ErasedTopic& t) : ch_(ch), topic_(t) { ++ch_.writers; }
  ~FakeWriter() override { --ch_.writers; }
  FakeWriter(const FakeWriter&) = delete;
  FakeWriter& operator=(const FakeWriter&) = delete;
  void write(const void* sample) override { deliver(ch_, topic_, sample); }
  int matched_readers() const override { return static_cast<int>(ch_.readers.size()); }
  bool wait_for_acks(std::chrono::nanoseconds /*timeout*/) override { return true; }  // delivery is immediate

 private:
  FakeBus::Channel& ch_;
  detail::ErasedTopic topic_;
};
}  // namespace

FakeBus::FakeBus() = default;
FakeBus::~FakeBus() = default;

FakeBus::Channel& FakeBus::channel(const detail::ErasedTopic& topic) {
  auto it = channels_.find(topic.info->name);
  if (it == channels_.end()) {
    it = channels_.emplace(std::string(topic.info->name), std::make_unique<Channel>(topic)).first;
  } else if (it->second->type != topic.type) {
    throw std::logic_error("FakeBus: topic '" + std::string(topic.info->name) + "' used with two message types");
  }
  return *it->second;
}

std::unique_ptr<detail::WriterImpl> FakeBus::create_writer(const detail::ErasedTopic& topic) {
  return std::make_unique<FakeWriter>(channel(topic), topic);
}

std::unique_ptr<detail::ReaderImpl> FakeBus::create_reader(const detail::ErasedTopic& topic) {
  return std::make_unique<FakeReader>(channel(topic));
}

void FakeBus::inject_erased(const detail::ErasedTopic& topic, const void* sample) {
  deliver(channel(topic), topic, sample);
}

const std::vector<std::shared_ptr<const void>>& FakeBus::history(std::string_view name) const {
  const auto it = channels_.find(name);
  return it == channels_.end() ? kNoHistory : it->second->history;
}

void FakeBus::clear_history() {
  for (auto& [name, ch] : channels_) ch->history.clear();
}

}  // namespace antiswing::bus
