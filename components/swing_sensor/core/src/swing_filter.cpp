#include "antiswing/swing/swing_filter.hpp"

#include <cmath>
#include <stdexcept>

namespace antiswing::swing {

void visit_config(config::Visitor& v, SwingFilterConfig& c) {
  using config::field;
  field(v, "accel_psd", c.accel_psd,
        {.unit = "rad^2/s^3",
         .min = 1e-6,
         .max = 1e6,
         .description = "q: power spectral density of the white angular acceleration (larger: faster, noisier)"});
  field(v, "measurement_std", c.measurement_std,
        {.unit = "rad",
         .min = 1e-6,
         .max = 1.0,
         .description = "sqrt(r): noise of one angle measurement incl. ADC quantisation and attitude noise"});
  field(v, "initial_rate_std", c.initial_rate_std,
        {.unit = "rad/s", .min = 1e-3, .max = 100.0, .description = "rate uncertainty at (re)initialisation"});
  field(v, "max_gap_s", c.max_gap_s,
        {.unit = "s",
         .min = 1e-3,
         .max = 10.0,
         .description = "a longer gap between readings re-initialises the filter"});
}

SwingFilter::SwingFilter(const SwingFilterConfig& c) : c_(c) {
  const bool ok = std::isfinite(c.accel_psd) && c.accel_psd > 0.0 && std::isfinite(c.measurement_std) &&
                  c.measurement_std > 0.0 && std::isfinite(c.initial_rate_std) && c.initial_rate_std > 0.0 &&
                  std::isfinite(c.max_gap_s) && c.max_gap_s > 0.0;
  if (!ok)
    throw std::invalid_argument("SwingFilter: accel_psd, measurement_std, initial_rate_std, max_gap_s must be > 0");
}

void SwingFilter::init(std::int64_t t_ns, const Vector2d& z) {
  t_ns_ = t_ns;
  x0_ = z;
  x1_.setZero();
  const double r = c_.measurement_std * c_.measurement_std;
  p00_.setConstant(r);
  p01_.setZero();
  p11_.setConstant(c_.initial_rate_std * c_.initial_rate_std);
  initialised_ = true;
}

bool SwingFilter::update(std::int64_t t_ns, const Vector2d& z) {
  if (!z.allFinite()) return false;
  if (!initialised_) {
    init(t_ns, z);
    return true;
  }
  if (t_ns <= t_ns_) return false;
  const double dt = static_cast<double>(t_ns - t_ns_) * 1e-9;  // s
  if (dt > c_.max_gap_s) {
    ++gap_resets_;
    init(t_ns, z);
    return true;
  }
  const double q = c_.accel_psd;
  const double r = c_.measurement_std * c_.measurement_std;
  for (int i = 0; i < 2; ++i) {
    // Predict.
    double a = x0_[i] + dt * x1_[i];
    double b = x1_[i];
    double p00 = p00_[i] + 2.0 * dt * p01_[i] + dt * dt * p11_[i] + q * dt * dt * dt / 3.0;
    double p01 = p01_[i] + dt * p11_[i] + q * dt * dt / 2.0;
    double p11 = p11_[i] + q * dt;
    // Update.
    const double s = p00 + r;
    const double k0 = p00 / s;
    const double k1 = p01 / s;
    const double y = z[i] - a;
    a += k0 * y;
    b += k1 * y;
    const double n00 = (1.0 - k0) * p00;
    const double n01 = (1.0 - k0) * p01;
    const double n11 = p11 - k1 * p01;
    x0_[i] = a;
    x1_[i] = b;
    p00_[i] = n00;
    p01_[i] = n01;
    p11_[i] = n11;
  }
  t_ns_ = t_ns;
  return true;
}

SwingEstimate SwingFilter::estimate() const {
  SwingEstimate e;
  e.t_ns = t_ns_;
  e.alpha = x0_;
  e.rate = x1_;
  e.alpha_std = p00_.cwiseMax(0.0).cwiseSqrt();
  e.rate_std = p11_.cwiseMax(0.0).cwiseSqrt();
  return e;
}

}  // namespace antiswing::swing
