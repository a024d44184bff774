#include "antiswing/mixer/arming.hpp"

#include <fmt/format.h>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace antiswing::mixer {
namespace {

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

double age_s(std::int64_t t_ns, std::int64_t then_ns) { return static_cast<double>(t_ns - then_ns) * 1e-9; }

SafetyLevel level_of(std::uint8_t v) {
  switch (v) {
    case 0: return SafetyLevel::kNominal;
    case 1: return SafetyLevel::kWarning;
    case 3: return SafetyLevel::kKill;
    default: return SafetyLevel::kFailsafe;  // FAILSAFE and any unknown value: the cautious reading
  }
}

}  // namespace

const char* to_string(ArmingState s) {
  switch (s) {
    case ArmingState::kDisarmed: return "DISARMED";
    case ArmingState::kArmed: return "ARMED";
    case ArmingState::kFailsafe: return "FAILSAFE";
    case ArmingState::kKilled: return "KILLED";
  }
  return "?";
}

const char* to_string(SafetyLevel s) {
  switch (s) {
    case SafetyLevel::kNominal: return "NOMINAL";
    case SafetyLevel::kWarning: return "WARNING";
    case SafetyLevel::kFailsafe: return "FAILSAFE";
    case SafetyLevel::kKill: return "KILL";
  }
  return "?";
}

ArmingStateMachine::ArmingStateMachine(const ArmingParams& params)
    : params_(params),
      command_timeout_ns_(to_ns(params.command_timeout_s)),
      monitor_timeout_ns_(to_ns(params.monitor_timeout_s)) {
  if (!(std::isfinite(params.command_timeout_s) && params.command_timeout_s > 0.0 &&
        std::isfinite(params.monitor_timeout_s) && params.monitor_timeout_s > 0.0))
    throw std::invalid_argument("ArmingStateMachine: timeouts must be finite and > 0");
}

void ArmingStateMachine::transition(ArmingState to, std::int64_t t_ns, std::string reason) {
  last_ = ArmingEvent{t_ns, state_, to, false, std::move(reason)};
  previous_ = state_;
  state_ = to;
  entered_ns_ = t_ns;
  ++transitions_;
  events_.push_back(last_);
}

void ArmingStateMachine::refuse(std::int64_t t_ns, std::string reason) {
  last_ = ArmingEvent{t_ns, state_, state_, true, std::move(reason)};
  ++refusals_;
  events_.push_back(last_);
}

bool ArmingStateMachine::wrench_fresh(std::int64_t t_ns) const {
  return wrench_ns_ && t_ns - *wrench_ns_ <= command_timeout_ns_;
}

std::optional<std::string> ArmingStateMachine::arm_blocker(std::int64_t t_ns) const {
  if (params_.require_monitor) {
    if (!safety_ns_) return std::string("ARM refused: no safety/status received");
    if (t_ns - *safety_ns_ > monitor_timeout_ns_)
      return fmt::format("ARM refused: safety/status silent for {:.3f} s", age_s(t_ns, *safety_ns_));
  }
  if (safety_ns_) {
    const bool ok = safety_ == SafetyLevel::kNominal || (safety_ == SafetyLevel::kWarning && params_.arm_on_warning);
    if (!ok) return fmt::format("ARM refused: safety state {}", to_string(safety_));
  }
  if (!wrench_fresh(t_ns)) return std::string("ARM refused: no fresh control/wrench");
  return std::nullopt;
}

const ArmingEvent& ArmingStateMachine::command(std::uint8_t kind, std::int64_t t_ns) {
  switch (kind) {
    case static_cast<std::uint8_t>(ArmingRequest::kArm):
      if (state_ != ArmingState::kDisarmed) {
        refuse(t_ns, fmt::format("ARM refused: state {}", to_string(state_)));
      } else if (auto why = arm_blocker(t_ns)) {
        refuse(t_ns, *why);
      } else {
        transition(ArmingState::kArmed, t_ns, "ARM command");
      }
      break;
    case static_cast<std::uint8_t>(ArmingRequest::kDisarm):
      if (state_ == ArmingState::kArmed || state_ == ArmingState::kFailsafe) {
        transition(ArmingState::kDisarmed, t_ns, "DISARM command");
      } else if (state_ == ArmingState::kKilled) {
        refuse(t_ns, "DISARM refused: KILLED, only RESET leaves it");
      } else {
        refuse(t_ns, "DISARM refused: already DISARMED");
      }
      break;
    case static_cast<std::uint8_t>(ArmingRequest::kKill):
      if (state_ == ArmingState::kKilled) {
        refuse(t_ns, "KILL refused: already KILLED");
      } else {
        transition(ArmingState::kKilled, t_ns, "KILL command");
      }
      break;
    case static_cast<std::uint8_t>(ArmingRequest::kReset):
      if (state_ != ArmingState::kKilled) {
        refuse(t_ns, fmt::format("RESET refused: state {} (RESET only leaves KILLED)", to_string(state_)));
      } else if (safety_ns_ && safety_ == SafetyLevel::kKill) {
        refuse(t_ns, "RESET refused: safety state KILL");
      } else {
        transition(ArmingState::kDisarmed, t_ns, "RESET command");
      }
      break;
    default: refuse(t_ns, fmt::format("command refused: unknown kind {}", static_cast<int>(kind)));
  }
  return last_;
}

void ArmingStateMachine::safety(std::uint8_t level, std::int64_t t_ns) {
  safety_ = level_of(level);
  safety_ns_ = t_ns;
  if (safety_ == SafetyLevel::kKill && state_ != ArmingState::kKilled) {
    transition(ArmingState::kKilled, t_ns, "safety/status KILL");
  } else if (safety_ == SafetyLevel::kFailsafe && state_ == ArmingState::kArmed) {
    transition(ArmingState::kFailsafe, t_ns,
               level <= 3 ? "safety/status FAILSAFE" : fmt::format("safety/status unknown state {}", level));
  }
}

void ArmingStateMachine::wrench(std::int64_t t_ns) { wrench_ns_ = t_ns; }

void ArmingStateMachine::update(std::int64_t t_ns) {
  if (state_ != ArmingState::kArmed) return;
  // Armed implies a fresh wrench (and a fresh safety/status if required) at entry.
  const std::int64_t w = wrench_ns_.value_or(entered_ns_);
  if (t_ns - w > command_timeout_ns_) {
    transition(ArmingState::kFailsafe, t_ns,
               fmt::format("command timeout: no control/wrench for {:.3f} s", age_s(t_ns, w)));
    return;
  }
  if (params_.require_monitor) {
    const std::int64_t s = safety_ns_.value_or(entered_ns_);
    if (t_ns - s > monitor_timeout_ns_)
      transition(ArmingState::kFailsafe, t_ns, fmt::format("safety monitor silent for {:.3f} s", age_s(t_ns, s)));
  }
}

void ArmingStateMachine::descent_complete(std::int64_t t_ns) {
  if (state_ == ArmingState::kFailsafe) transition(ArmingState::kDisarmed, t_ns, "failsafe descent complete");
}

std::vector<ArmingEvent> ArmingStateMachine::take_events() { return std::exchange(events_, {}); }

std::optional<double> DescentProfile::thrust(double t_s) const {
  if (!(t_s >= 0.0)) t_s = 0.0;
  const double u0 = thrust_fraction * hover_thrust_n;
  if (t_s < hold_s) return u0;
  if (t_s < hold_s + ramp_s) return u0 * (1.0 - (t_s - hold_s) / ramp_s);
  return std::nullopt;
}

}  // namespace antiswing::mixer
