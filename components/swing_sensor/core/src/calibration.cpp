#include "antiswing/swing/calibration.hpp"

#include <algorithm>
#include <cmath>

namespace antiswing::swing {

void visit_config(config::Visitor& v, AxisCalibration& c) {
  using config::field;
  field(v, "axis", c.axis,
        {.unit = "-",
         .min = 0,
         .max = 1,
         .description = "device axis of this angle: 0 = code_x / adc_x, 1 = code_y / adc_y"});
  field(v, "centre_counts", c.centre_counts,
        {.unit = "counts", .min = -1e9, .max = 1e9, .description = "reading at zero angle (cable along -Z_B)"});
  field(v, "counts_per_rad", c.counts_per_rad,
        {.unit = "counts/rad", .min = 1e-3, .max = 1e9, .description = "scale of the axis"});
  field(v, "inverted", c.inverted, "true: counts grow toward a negative angle");
}

void visit_config(config::Visitor& v, SwingCalibration& c) {
  using config::field;
  field(v, "beta_x", c.beta_x, "body-frame angle beta_x (toward +X_B, the alpha_x convention in body axes)");
  field(v, "beta_y", c.beta_y, "body-frame angle beta_y (toward +Y_B, the alpha_y convention in body axes)");
  field(v, "max_angle", c.max_angle,
        {.unit = "rad", .min = 0.01, .max = 1.5, .description = "a reading with |beta| above this is out of range"});
}

BodyAngles counts_to_body(const std::array<std::int64_t, 2>& counts, const SwingCalibration& cal,
                          const CountRange& range) {
  BodyAngles out;
  for (std::size_t i = 0; i < 2; ++i) {
    if (counts[i] < range.min[i] || counts[i] > range.max[i]) {
      out.check = CountCheck::kOutOfRange;
      return out;
    }
  }
  for (std::size_t i = 0; i < 2; ++i) {
    if (counts[i] == range.min[i] || counts[i] == range.max[i]) {
      out.check = CountCheck::kAtRail;
      return out;
    }
  }
  const AxisCalibration* axes[2] = {&cal.beta_x, &cal.beta_y};
  for (int i = 0; i < 2; ++i) {
    const AxisCalibration& a = *axes[i];
    const double c = static_cast<double>(counts[static_cast<std::size_t>(std::clamp<std::int64_t>(a.axis, 0, 1))]);
    const double sign = a.inverted ? -1.0 : 1.0;
    out.beta[i] = sign * (c - a.centre_counts) / a.counts_per_rad;
  }
  if (!out.beta.allFinite() || out.beta.cwiseAbs().maxCoeff() > cal.max_angle) out.check = CountCheck::kAngleTooLarge;
  return out;
}

Vector3d cable_direction(const Vector2d& beta) {
  const double cx = std::cos(beta.x()), sx = std::sin(beta.x());
  const double cy = std::cos(beta.y()), sy = std::sin(beta.y());
  return Vector3d(sx * cy, sy, -cx * cy);
}

Vector2d body_to_world(const Vector2d& beta, const Matrix3d& R_WB) {
  const Vector3d n_W = R_WB * cable_direction(beta);
  return Vector2d(std::atan2(n_W.x(), -n_W.z()), std::asin(std::clamp(n_W.y(), -1.0, 1.0)));
}

std::array<double, 2> body_to_counts(const Vector2d& beta, const SwingCalibration& cal) {
  std::array<double, 2> counts{0.0, 0.0};
  const AxisCalibration* axes[2] = {&cal.beta_x, &cal.beta_y};
  for (int i = 0; i < 2; ++i) {
    const AxisCalibration& a = *axes[i];
    const double sign = a.inverted ? -1.0 : 1.0;
    counts[static_cast<std::size_t>(std::clamp<std::int64_t>(a.axis, 0, 1))] =
        a.centre_counts + sign * beta[i] * a.counts_per_rad;
  }
  return counts;
}

}  // namespace antiswing::swing
