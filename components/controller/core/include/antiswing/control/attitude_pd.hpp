#pragma once
/// Inner attitude loop shared by the baselines: PD on Z-Y-X Euler angles with a nominal
/// inertia,
///   a_e = Kp (eta_d - eta) - Kd eta',   eta = [phi theta psi] (psi error wrapped),
///   tau_B = J_hat W a_e + omega_B x (J_hat omega_B),  omega_B = W eta'
/// (W = euler_rate_to_body_rate; the W' eta' term is neglected near hover).
#include "antiswing/config/schema.hpp"
#include "antiswing/math/types.hpp"

namespace antiswing::control {

struct AttitudePdParams {
  std::array<double, 3> kp{200.0, 200.0, 60.0};          ///< 1/s^2
  std::array<double, 3> kd{28.0, 28.0, 15.0};            ///< 1/s
  std::array<double, 3> inertia{0.0125, 0.0125, 0.023};  ///< nominal J diagonal, kg m^2
};
void visit_config(config::Visitor& v, AttitudePdParams& c);

/// Body torques (N m) for desired Euler angles eta_d (rad) at state x.
Vector3d attitude_pd(const State8& x, const Vector3d& eta_d, const AttitudePdParams& p);

}  // namespace antiswing::control
