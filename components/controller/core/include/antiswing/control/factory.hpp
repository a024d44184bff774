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

struct ControllerConfig {
  std::string type = "anti_swing";
  double rate_hz = 500.0;  ///< control rate used by the node and the eval, Hz
  AntiSwingParams anti_swing;
  AdaptiveBaselineParams adaptive_baseline;
  PidParams pid;
  LqrParams lqr;
};
void visit_config(config::Visitor& v, ControllerConfig& c);

/// Builds the controller of cfg.type; `name` is what status/name() report.
/// @throws std::invalid_argument on invalid gains.
std::unique_ptr<Controller> make_controller(const std::string& name, const ControllerConfig& cfg);

}  // namespace antiswing::control
