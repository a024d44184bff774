#include "antiswing/control/cascade.hpp"

#include <algorithm>
#include <cmath>

#include "antiswing/math/rotation.hpp"

namespace antiswing::control {

void visit_config(config::Visitor& v, CascadeParams& c) {
  using config::field;
  field(v, "max_tilt_deg", c.max_tilt_deg,
        {.unit = "deg", .min = 1.0, .max = 80.0, .description = "limit of the desired roll/pitch tilt"});
  config::choice(v, "thrust_projection", c.thrust_projection, kThrustProjectionNames,
                 "u1 = F_W . (R_WB e3) (body_z) or ||F_W|| (norm)");
  field(v, "u1_max", c.u1_max, {.unit = "N", .min = 0.1, .max = 500.0, .description = "thrust command limit"});
}

CascadeOutput force_to_attitude(const Vector3d& F_W, double psi, const Matrix3d& R_WB, const CascadeParams& p) {
  CascadeOutput out;
  const double n = F_W.norm();
  Vector3d f = n > 1e-9 ? Vector3d(F_W / n) : Vector3d::UnitZ();
  const double max_tilt = p.max_tilt_deg * math::kDegToRad;
  const double h = std::hypot(f.x(), f.y());
  if (f.z() <= 0.0 || std::atan2(h, f.z()) > max_tilt) {
    if (h > 1e-12) {
      f = Vector3d(f.x() / h * std::sin(max_tilt), f.y() / h * std::sin(max_tilt), std::cos(max_tilt));
    } else {
      f = Vector3d::UnitZ();
    }
  }
  const double c = std::cos(psi), s = std::sin(psi);
  const Vector3d fp(c * f.x() + s * f.y(), -s * f.x() + c * f.y(), f.z());  // Rz(-psi) f
  out.theta_d = std::atan2(fp.x(), fp.z());
  out.phi_d = std::atan2(-fp.y(), std::hypot(fp.x(), fp.z()));
  const double u1 = p.thrust_projection == ThrustProjection::kNorm ? n : F_W.dot(R_WB.col(2));
  out.u1 = std::clamp(u1, 0.0, p.u1_max);
  return out;
}

}  // namespace antiswing::control
