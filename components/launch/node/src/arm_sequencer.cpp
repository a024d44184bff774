#include "antiswing/launch/arm_sequencer.hpp"

#include <array>
#include <utility>

#include <fmt/format.h>

namespace antiswing::launch {
namespace {

constexpr int kSafetyNominal = 0;  // SAFETY_NOMINAL (idl/safety_status.idl)
constexpr int kMixerDisarmed = 0;  // MIXER_DISARMED (idl/mixer_status.idl)
constexpr int kMixerArmed = 1;     // MIXER_ARMED

std::string safety_name(int s) {
  constexpr std::array<const char*, 4> kNames{"NOMINAL", "WARNING", "FAILSAFE", "KILL"};
  return s >= 0 && s < 4 ? kNames[static_cast<std::size_t>(s)] : fmt::format("state {}", s);
}

std::string mixer_name(int s) {
  constexpr std::array<const char*, 4> kNames{"DISARMED", "ARMED", "FAILSAFE", "KILLED"};
  return s >= 0 && s < 4 ? kNames[static_cast<std::size_t>(s)] : fmt::format("state {}", s);
}

}  // namespace

void ArmSequencer::on_safety(int state, std::string reason) {
  safety_ = state;
  safety_reason_ = std::move(reason);
}

void ArmSequencer::on_mixer(int state, std::string reason) {
  mixer_ = state;
  mixer_reason_ = std::move(reason);
}

bool ArmSequencer::step(double t_s) {
  if (phase_ == Phase::kArmed || phase_ == Phase::kFailed) return false;
  if (!t0_) t0_ = t_s;
  if (mixer_ && *mixer_ == kMixerArmed) {
    phase_ = Phase::kArmed;
    armed_at_ = t_s;
    return false;
  }
  if (t_s - *t0_ > timeout_s_) {
    phase_ = Phase::kFailed;
    if (!safety_ || *safety_ != kSafetyNominal) {
      why_ = fmt::format("safety never NOMINAL within {} s (last: {})", timeout_s_,
                         safety_ ? safety_name(*safety_) + (safety_reason_.empty() ? "" : ": " + safety_reason_)
                                 : "no safety/status received");
    } else {
      why_ = fmt::format("the mixer did not arm within {} s (last: {}{})", timeout_s_,
                         mixer_ ? mixer_name(*mixer_) : "no actuators/status received",
                         mixer_reason_.empty() ? "" : ": " + mixer_reason_);
    }
    return false;
  }
  const bool can_arm = safety_ && *safety_ == kSafetyNominal && mixer_ && *mixer_ == kMixerDisarmed;
  if (!can_arm) return false;
  if (last_sent_ && t_s - *last_sent_ < retry_s_) return false;
  last_sent_ = t_s;
  phase_ = Phase::kArming;
  ++sent_;
  return true;
}

}  // namespace antiswing::launch
