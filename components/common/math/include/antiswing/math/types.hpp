#pragma once
/// Shared plain value types of the antiswing cores (no middleware, no clock).
///
/// Generalised coordinates (thesis eq. 2.1a):
///   q = [x y z phi theta psi alpha_x alpha_y]
/// x, y, z: position of the vehicle's centre of mass B in the world frame W
/// (X forward, Y left, Z up), m. phi, theta, psi: Z-Y-X Euler angles of B in W
/// (thesis eq. 2.2), rad. alpha_x, alpha_y: payload swing angles, rad (see
/// docs/model.md for the exact convention).
#include <Eigen/Core>

namespace antiswing {

using Vector2d = Eigen::Matrix<double, 2, 1>;
using Vector3d = Eigen::Matrix<double, 3, 1>;
using Vector4d = Eigen::Matrix<double, 4, 1>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Vector8d = Eigen::Matrix<double, 8, 1>;
using Matrix3d = Eigen::Matrix<double, 3, 3>;
using Matrix4d = Eigen::Matrix<double, 4, 4>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix8d = Eigen::Matrix<double, 8, 8>;

/// Indices into q and q' (thesis eq. 2.1a).
namespace idx {
inline constexpr int kX = 0;
inline constexpr int kY = 1;
inline constexpr int kZ = 2;
inline constexpr int kPhi = 3;
inline constexpr int kTheta = 4;
inline constexpr int kPsi = 5;
inline constexpr int kAlphaX = 6;
inline constexpr int kAlphaY = 7;
}  // namespace idx

/// Full 8-DoF state: generalised coordinates and their rates.
struct State8 {
  Vector8d q = Vector8d::Zero();   ///< [m m m rad rad rad rad rad]
  Vector8d qd = Vector8d::Zero();  ///< time derivative of q, [m/s ... rad/s]
};

/// Position and heading set-point (hover task of thesis section 2.2).
struct Setpoint {
  Vector3d p_WB = Vector3d::Zero();  ///< desired position of B in W, m
  double psi = 0.0;                  ///< desired yaw, rad
};

/// What a controller commands: collective thrust along body z and body torques.
struct Wrench {
  double u1 = 0.0;                    ///< collective thrust along +Z_B, N (thesis U = [0 0 u1])
  Vector3d tau_B = Vector3d::Zero();  ///< torques about the body axes X_B, Y_B, Z_B, N*m
};

}  // namespace antiswing
