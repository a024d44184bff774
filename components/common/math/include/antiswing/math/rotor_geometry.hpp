#pragma once
/// Rotor geometry and the effectiveness matrix of a quadrotor (thesis eq. 1.1).
///
/// Rotor i sits at distance `arm_length` from the CoM, at angle angle_i (rad) measured
/// counter-clockwise from +X_B seen from above (Z up). Its thrust is f_i = C_T * omega_i^2
/// along +Z_B, and its reaction torque about +Z_B is spin_i * C_M * f_i (spin_i = +1 or -1).
///
///   [u1; tau_x; tau_y; tau_z] = B * [omega_1^2 ... omega_4^2]
///   B(0, i) = C_T
///   B(1, i) = C_T * l * sin(angle_i)          (torque about X_B: y_i * f_i)
///   B(2, i) = -C_T * l * cos(angle_i)         (torque about Y_B: -x_i * f_i)
///   B(3, i) = C_T * C_M * spin_i
///
/// With angles {0, 90, 180, 270} deg and spins {-1, +1, -1, +1} this is exactly thesis
/// eq. (1.1) (rotor 1 front, 2 left, 3 back, 4 right). The Q450 "x" frame uses
/// {45, 135, 225, 315} deg with the same spins (rotor 1 front-left, then counter-clockwise).
#include <array>
#include <cmath>

#include "antiswing/math/types.hpp"

namespace antiswing::math {

struct RotorGeometry {
  double arm_length = 0.225;      ///< CoM to rotor axis, m
  double thrust_coeff = 1.16e-5;  ///< C_T, N/(rad/s)^2
  double moment_coeff = 0.016;    ///< C_M, m (yaw reaction torque per unit thrust)
  std::array<double, 4> angle{};  ///< rotor azimuths, rad (see above)
  std::array<double, 4> spin{};   ///< +1 / -1, sign of the reaction torque about +Z_B
};

/// B, the 4x4 effectiveness matrix mapping rotor speeds squared to [u1 tau_B].
inline Matrix4d effectiveness(const RotorGeometry& g) {
  Matrix4d B;
  for (int i = 0; i < 4; ++i) {
    B(0, i) = g.thrust_coeff;
    B(1, i) = g.thrust_coeff * g.arm_length * std::sin(g.angle[static_cast<std::size_t>(i)]);
    B(2, i) = -g.thrust_coeff * g.arm_length * std::cos(g.angle[static_cast<std::size_t>(i)]);
    B(3, i) = g.thrust_coeff * g.moment_coeff * g.spin[static_cast<std::size_t>(i)];
  }
  // Round the exact zeros of sin/cos at multiples of 90 deg.
  for (int r = 1; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      if (std::abs(B(r, c)) < 1e-15 * g.thrust_coeff * g.arm_length) B(r, c) = 0.0;
  return B;
}

}  // namespace antiswing::math
