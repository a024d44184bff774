#include "antiswing/control/factory.hpp"

#include <cmath>
#include <stdexcept>

namespace antiswing::control {

bool inputs_finite(const State8& x, const Setpoint& sp, double dt) {
  return x.q.allFinite() && x.qd.allFinite() && sp.p_WB.allFinite() && std::isfinite(sp.psi) && std::isfinite(dt) &&
         dt > 0.0;
}

void visit_config(config::Visitor& v, ControllerConfig& c) {
  using config::field;
  config::choice(v, "type", c.type, kControllerTypeNames, "which control law the settings below feed");
  field(v, "rate_hz", c.rate_hz, {.unit = "Hz", .min = 10.0, .max = 5000.0, .description = "control rate"});
  field(v, "anti_swing", c.anti_swing, "thesis law (chapter 2), used when type = anti_swing");
  field(v, "adaptive_baseline", c.adaptive_baseline, "reconstructed adaptive [50], used when type = adaptive_baseline");
  field(v, "pid", c.pid, "cascaded PID, used when type = pid");
  field(v, "lqr", c.lqr, "full-state discrete LQR on the wrench, used when type = lqr");
}

void check_config(const ControllerConfig& c) {
  check_schedule(c.anti_swing.swing_schedule, "anti_swing.swing_schedule");
}

std::string to_string(ControllerType t) { return std::string(config::name_of(t, kControllerTypeNames)); }

std::unique_ptr<Controller> make_controller(const std::string& name, const ControllerConfig& cfg) {
  switch (cfg.type) {
    case ControllerType::kAntiSwing: return std::make_unique<AntiSwingController>(name, cfg.anti_swing);
    case ControllerType::kAdaptiveBaseline: return std::make_unique<AdaptiveBaselineController>(cfg.adaptive_baseline);
    case ControllerType::kPid: return std::make_unique<PidController>(cfg.pid);
    case ControllerType::kLqr: {
      LqrParams p = cfg.lqr;
      p.rate_hz = cfg.rate_hz;  // designed at the rate it runs at (L.3)
      return std::make_unique<LqrController>(p);
    }
  }
  throw std::invalid_argument("unknown controller type");
}

}  // namespace antiswing::control
