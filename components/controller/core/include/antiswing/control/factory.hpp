#pragma once
/// Controller settings by name and the file layout of config/controller/<name>.yaml:
///   type: anti_swing | adaptive_baseline | pid | lqr
///   anti_swing: {...}         (AntiSwingParams, when type = anti_swing)
///   adaptive_baseline: {...}  (AdaptiveBaselineParams)
///   pid: {...}                (PidParams)
///   lqr: {...}                (LqrParams; its rate_hz is set from the top-level rate_hz)
/// The core does no file I/O: the caller loads ControllerConfig with
/// antiswing::config::load_file<ControllerConfig>(path).
#include <memory>
#include <string>

#include "antiswing/control/adaptive_baseline.hpp"
#include "antiswing/control/anti_swing.hpp"
#include "antiswing/control/lqr.hpp"
#include "antiswing/control/pid.hpp"

namespace antiswing::control {

/// The control law a setting feeds: "anti_swing", "adaptive_baseline" or "pid" in the file.
enum class ControllerType { kAntiSwing, kAdaptiveBaseline, kPid, kLqr };
inline constexpr std::array<config::EnumName<ControllerType>, 4> kControllerTypeNames{
    {{ControllerType::kAntiSwing, "anti_swing"},
     {ControllerType::kAdaptiveBaseline, "adaptive_baseline"},
     {ControllerType::kPid, "pid"},
     {ControllerType::kLqr, "lqr"}}};
/// The name of `t` in a file ("anti_swing", ...).
std::string to_string(ControllerType t);

/// The product's control rate, Hz: the one default of ControllerConfig::rate_hz and of the
/// controller node's loop rate (config/controller_node.yaml states it too).
inline constexpr double kProductRateHz = 250.0;

struct ControllerConfig {
  ControllerType type = ControllerType::kAntiSwing;
  double rate_hz = kProductRateHz;  ///< control rate used by the node and the eval, Hz
  AntiSwingParams anti_swing;
  AdaptiveBaselineParams adaptive_baseline;
  PidParams pid;
  LqrParams lqr;
};
void visit_config(config::Visitor& v, ControllerConfig& c);
/// Cross-key rules (run by config::load_file): the anti_swing swing schedule's table and bounds.
/// @throws config::RuleViolation naming the key.
void check_config(const ControllerConfig& c);

/// Builds the controller of cfg.type; `name` is what status/name() report.
/// @throws std::invalid_argument on invalid gains.
std::unique_ptr<Controller> make_controller(const std::string& name, const ControllerConfig& cfg);

}  // namespace antiswing::control
