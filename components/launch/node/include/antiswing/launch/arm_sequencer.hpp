#pragma once
/// `antiswing launch --arm`: when to publish command/arming ARM. The launcher arms the mixer
/// once the safety monitor reports NOMINAL and the mixer reports DISARMED; it re-sends ARM
/// every `retry_s` while the mixer does not report ARMED (a refusal, e.g. "ARM refused: no
/// fresh control/wrench", or a lost sample), and gives up after `timeout_s`. Pure: states and
/// time in, decisions out (main wires the Cyclone reader of safety/status and actuators/status
/// and the writer of command/arming).
#include <optional>
#include <string>

namespace antiswing::launch {

class ArmSequencer {
 public:
  enum class Phase { kWaitNominal, kArming, kArmed, kFailed };

  /// `retry_s`: seconds between ARM commands while not armed; `timeout_s`: seconds from the
  /// first step() to give up.
  ArmSequencer(double retry_s, double timeout_s) : retry_s_(retry_s), timeout_s_(timeout_s) {}

  /// The newest safety/status state (SAFETY_*) and its reason.
  void on_safety(int state, std::string reason);
  /// The newest actuators/status state (MIXER_*) and its reason.
  void on_mixer(int state, std::string reason);

  /// Advances to time `t_s` (s, any monotonic origin); true when an ARM must be published now.
  bool step(double t_s);

  [[nodiscard]] Phase phase() const { return phase_; }
  /// Time of the step that saw the mixer ARMED, s.
  [[nodiscard]] double armed_at() const { return armed_at_; }
  /// Why arming failed (kFailed), e.g. "safety never NOMINAL within 30 s (last: FAILSAFE: ...)".
  [[nodiscard]] const std::string& why() const { return why_; }
  [[nodiscard]] int commands_sent() const { return sent_; }

 private:
  double retry_s_, timeout_s_;
  Phase phase_ = Phase::kWaitNominal;
  std::optional<double> t0_, last_sent_;
  std::optional<int> safety_, mixer_;
  std::string safety_reason_, mixer_reason_, why_;
  double armed_at_ = 0.0;
  int sent_ = 0;
};

}  // namespace antiswing::launch
