#include "antiswing/evdev/abs_frame.hpp"

namespace antiswing::evdev {

void AbsFrameDecoder::reset() {
  value_ = {};
  pending_ = {};
  dropping_ = false;
  resync_needed_ = false;
}

void AbsFrameDecoder::set_value(int i, std::int32_t v) { value_[static_cast<std::size_t>(i)] = v; }

std::optional<AbsFrame> AbsFrameDecoder::feed(const InputEvent& e) {
  if (e.type == kEvSyn && e.code == kSynDropped) {
    ++counters_.syn_dropped;
    dropping_ = true;
    pending_ = {};
    return std::nullopt;
  }
  if (dropping_) {
    ++counters_.discarded_events;
    if (e.type == kEvSyn && e.code == kSynReport) {
      // The window closes; what we knew may be out of date: re-read or wait for new values.
      dropping_ = false;
      resync_needed_ = true;
      value_ = {};
    }
    return std::nullopt;
  }
  if (e.type == kEvAbs) {
    for (std::size_t i = 0; i < 2; ++i) {
      if (e.code == codes_[i]) {
        pending_[i] = e.value;
        return std::nullopt;
      }
    }
    ++counters_.ignored;
    return std::nullopt;
  }
  if (e.type == kEvSyn && e.code == kSynReport) {
    AbsFrame f;
    f.time_ns = e.time_ns;
    for (std::size_t i = 0; i < 2; ++i) {
      if (pending_[i]) {
        value_[i] = pending_[i];
        f.changed[i] = true;
      }
    }
    pending_ = {};
    if (!value_[0] || !value_[1]) {
      ++counters_.incomplete;
      return std::nullopt;
    }
    f.value = {*value_[0], *value_[1]};
    ++counters_.frames;
    return f;
  }
  ++counters_.ignored;
  return std::nullopt;
}

}  // namespace antiswing::evdev
