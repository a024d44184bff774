#include "antiswing/evdev/input_event.hpp"

#include <linux/input.h>

#include <cstring>

namespace antiswing::evdev {

static_assert(kEvSyn == EV_SYN && kEvKey == EV_KEY && kEvAbs == EV_ABS);
static_assert(kSynReport == SYN_REPORT && kSynDropped == SYN_DROPPED);
static_assert(kAbsX == ABS_X && kAbsY == ABS_Y && kAbsMax == ABS_MAX);

namespace {

InputEvent from_native(const struct input_event& n) {
  InputEvent e;
  e.time_ns = static_cast<std::int64_t>(n.input_event_sec) * 1'000'000'000LL +
              static_cast<std::int64_t>(n.input_event_usec) * 1'000LL;
  e.type = n.type;
  e.code = n.code;
  e.value = n.value;
  return e;
}

}  // namespace

std::size_t event_size() { return sizeof(struct input_event); }

void append_event(std::vector<std::uint8_t>& out, const InputEvent& e) {
  struct input_event n {};
  const std::int64_t t = e.time_ns < 0 ? 0 : e.time_ns;
  n.input_event_sec = static_cast<decltype(n.input_event_sec)>(t / 1'000'000'000LL);
  n.input_event_usec = static_cast<decltype(n.input_event_usec)>((t % 1'000'000'000LL) / 1'000LL);
  n.type = e.type;
  n.code = e.code;
  n.value = e.value;
  const auto* p = reinterpret_cast<const std::uint8_t*>(&n);
  out.insert(out.end(), p, p + sizeof(n));
}

std::vector<std::uint8_t> encode_events(std::span<const InputEvent> events) {
  std::vector<std::uint8_t> out;
  out.reserve(events.size() * sizeof(struct input_event));
  for (const auto& e : events) append_event(out, e);
  return out;
}

namespace {
/// A record that can come from the kernel: microseconds below 1e6, a type up to EV_MAX.
/// Garbage or a stream that lost its alignment fails this for almost every offset.
bool plausible(const struct input_event& ev) { return ev.input_event_usec < 1'000'000 && ev.type <= EV_MAX; }
}  // namespace

std::size_t EventAssembler::feed(std::span<const std::uint8_t> bytes, std::vector<InputEvent>& out) {
  constexpr std::size_t kSize = sizeof(struct input_event);
  tail_.insert(tail_.end(), bytes.begin(), bytes.end());
  std::size_t n = 0;
  std::size_t pos = 0;
  while (tail_.size() - pos >= kSize) {
    struct input_event ev {};
    std::memcpy(&ev, tail_.data() + pos, kSize);
    if (!plausible(ev)) {
      ++pos;  // resynchronise byte by byte
      ++skipped_;
      continue;
    }
    out.push_back(from_native(ev));
    ++n;
    pos += kSize;
  }
  tail_.erase(tail_.begin(), tail_.begin() + static_cast<std::ptrdiff_t>(pos));
  return n;
}

std::size_t EventAssembler::clear() {
  const std::size_t n = tail_.size();
  tail_.clear();
  return n;
}

}  // namespace antiswing::evdev
