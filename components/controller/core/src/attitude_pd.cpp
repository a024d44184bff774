#include "antiswing/control/attitude_pd.hpp"

#include <Eigen/Geometry>

#include "antiswing/math/rotation.hpp"

namespace antiswing::control {

void visit_config(config::Visitor& v, AttitudePdParams& c) {
  using config::field;
  field(v, "kp", c.kp, {.unit = "1/s^2", .min = 0.0, .max = 1e5, .description = "attitude stiffness per axis"});
  field(v, "kd", c.kd, {.unit = "1/s", .min = 0.0, .max = 1e4, .description = "attitude damping per axis"});
  field(v, "inertia", c.inertia,
        {.unit = "kg m^2", .min = 1e-5, .max = 10.0, .description = "nominal inertia diagonal"});
}

Vector3d attitude_pd(const State8& x, const Vector3d& eta_d, const AttitudePdParams& p) {
  const Vector3d eta = x.q.segment<3>(idx::kPhi);
  const Vector3d etad = x.qd.segment<3>(idx::kPhi);
  Vector3d e = eta_d - eta;
  e(2) = math::wrap_pi(e(2));
  Vector3d a;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    a(i) = p.kp[k] * e(i) - p.kd[k] * etad(i);
  }
  const Matrix3d W = math::euler_rate_to_body_rate(eta(0), eta(1));
  const Vector3d J(p.inertia[0], p.inertia[1], p.inertia[2]);
  const Vector3d w = W * etad;
  return J.cwiseProduct(W * a) + w.cross(J.cwiseProduct(w));
}

}  // namespace antiswing::control
