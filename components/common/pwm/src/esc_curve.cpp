#include "antiswing/pwm/esc_curve.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace antiswing::pwm {

void EscCurve::check() const {
  if (!(std::isfinite(pwm_disarmed_us) && pwm_disarmed_us > 0.0 && pwm_disarmed_us < pwm_min_us &&
        pwm_min_us < pwm_max_us && std::isfinite(pwm_max_us)))
    throw std::invalid_argument("esc: expected 0 < pwm_disarmed_us < pwm_min_us < pwm_max_us");
  if (!(thrust_model_factor >= 0.0 && thrust_model_factor <= 1.0))
    throw std::invalid_argument("esc: expected thrust_model_factor in [0, 1]");
}

void visit_config(config::Visitor& v, EscCurve& c) {
  using config::field;
  field(v, "pwm_min_us", c.pwm_min_us,
        {.unit = "us", .min = 500.0, .max = 2500.0, .description = "ESC pulse for zero thrust (armed)"});
  field(v, "pwm_max_us", c.pwm_max_us,
        {.unit = "us", .min = 500.0, .max = 2500.0, .description = "ESC pulse for full thrust (omega_max)"});
  field(v, "pwm_disarmed_us", c.pwm_disarmed_us,
        {.unit = "us", .min = 100.0, .max = 2500.0, .description = "ESC pulse of a stopped rotor (disarmed, killed)"});
  field(v, "thrust_model_factor", c.thrust_model_factor,
        {.unit = "1",
         .min = 0.0,
         .max = 1.0,
         .description = "a of thrust = a u^2 + (1 - a) u, u the normalised pulse (PX4 THR_MDL_FAC)"});
}

double pulse_us(const EscCurve& c, double t) {
  if (std::isnan(t)) return c.pwm_disarmed_us;
  t = std::clamp(t, 0.0, 1.0);
  const double a = c.thrust_model_factor;
  double u = t;
  if (a > 0.0) u = (-(1.0 - a) + std::sqrt((1.0 - a) * (1.0 - a) + 4.0 * a * t)) / (2.0 * a);
  u = std::clamp(u, 0.0, 1.0);
  return c.pwm_min_us + u * (c.pwm_max_us - c.pwm_min_us);
}

double thrust_fraction(const EscCurve& c, double p) {
  const double u = std::clamp((p - c.pwm_min_us) / (c.pwm_max_us - c.pwm_min_us), 0.0, 1.0);
  const double a = c.thrust_model_factor;
  return a * u * u + (1.0 - a) * u;
}

bool is_stop_pulse(const EscCurve& c, double p) { return !(p >= 0.5 * (c.pwm_disarmed_us + c.pwm_min_us)); }

}  // namespace antiswing::pwm
