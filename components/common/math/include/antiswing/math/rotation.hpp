#pragma once
/// Z-Y-X Euler-angle kinematics (thesis eq. 2.2, with the bottom-left -s_eta read
/// as -s_theta). Frames: world W (X forward, Y left, Z up), body B at the CoM.
#include <cmath>

#include "antiswing/math/types.hpp"

namespace antiswing::math {

/// R_WB: rotation taking body-frame vectors to the world frame (thesis R_B^W, eq. 2.2),
/// R_WB = Rz(psi) * Ry(theta) * Rx(phi). Angles in rad.
inline Matrix3d R_WB(double phi, double theta, double psi) {
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  const double cp = std::cos(psi), sp = std::sin(psi);
  Matrix3d R;
  R << cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf,  //
      sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf,   //
      -st, sf * ct, ct * cf;
  return R;
}

/// W(phi, theta): body angular velocity from Euler rates, omega_B = W * [phi' theta' psi']^T.
inline Matrix3d euler_rate_to_body_rate(double phi, double theta) {
  const double cf = std::cos(phi), sf = std::sin(phi);
  const double ct = std::cos(theta), st = std::sin(theta);
  Matrix3d W;
  W << 1.0, 0.0, -st,    //
      0.0, cf, sf * ct,  //
      0.0, -sf, cf * ct;
  return W;
}

/// Wraps an angle to (-pi, pi], rad.
inline double wrap_pi(double a) {
  constexpr double kPi = 3.14159265358979323846;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

inline constexpr double kGravity = 9.80665;  ///< standard gravity, m/s^2
inline constexpr double kRadToDeg = 57.29577951308232;
inline constexpr double kDegToRad = 1.0 / kRadToDeg;

}  // namespace antiswing::math
