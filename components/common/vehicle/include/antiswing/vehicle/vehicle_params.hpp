#pragma once
/// Physical parameters of the quadrotor with its cable-suspended payload
/// (thesis section 3.0.1; values and their sources in config/vehicle/q450.yaml
/// and docs/model.md). SI units throughout; angles in the YAML file are degrees.
#include <array>

#include "antiswing/config/schema.hpp"
#include "antiswing/math/rotor_geometry.hpp"
#include "antiswing/math/types.hpp"
#include "antiswing/pwm/esc_curve.hpp"

namespace antiswing::vehicle {

struct VehicleParams {
  double mass_vehicle = 1.5;                                         ///< M_q, kg (thesis 3.0.1, "~1.5 kg")
  std::array<double, 3> inertia{0.0125, 0.0125, 0.0244};             ///< diag(J_xx, J_yy, J_zz) about B, kg m^2
  double arm_length = 0.225;                                         ///< CoM to rotor axis, m
  double thrust_coeff = 1.16e-5;                                     ///< C_T, N/(rad/s)^2
  double moment_coeff = 0.016;                                       ///< C_M, m (yaw torque per unit thrust)
  std::array<double, 4> rotor_angle_deg{45.0, 135.0, 225.0, 315.0};  ///< rotor azimuths, deg
  std::array<double, 4> rotor_spin{-1.0, 1.0, -1.0, 1.0};            ///< +1/-1 reaction-torque sign
  double rotor_time_constant = 0.03;                                 ///< first-order rotor speed lag, s
  double omega_min = 100.0;                                          ///< idle rotor speed, rad/s
  double omega_max = 900.0;                                          ///< maximum rotor speed, rad/s
  double mass_payload = 0.2;                                         ///< m_L, kg (thesis 3.0.1, "~0.2 kg")
  double cable_length = 0.6;                                         ///< L, m (not given by the thesis; chosen)
  double drag_lin_vehicle = 0.0;                                     ///< linear drag of the vehicle, N s/m
  double drag_quad_vehicle = 0.03;                                   ///< quadratic drag of the vehicle, N s^2/m^2
  double drag_quad_payload = 0.006;                                  ///< quadratic drag of the payload, N s^2/m^2
  pwm::EscCurve esc;  ///< ESC thrust-to-pulse curve (mixer PWM sink, docs/mixer.md)

  /// Rotor geometry for antiswing::math::effectiveness (angles converted to rad).
  math::RotorGeometry rotor_geometry() const;
  /// J = diag(inertia), kg m^2.
  Matrix3d inertia_matrix() const;
  /// Throws config::RuleViolation (a std::invalid_argument) naming the key (spins not +-1,
  /// omega_min >= omega_max, a singular rotor geometry, ...).
  void check() const;
};

void visit_config(config::Visitor& v, VehicleParams& p);
/// The cross-key rules (check()), run by config::load_file: a bad file exits 2 with one line.
void check_config(const VehicleParams& p);

/// Rotor speeds (rad/s) whose thrust balances gravity of the vehicle plus, if
/// `payload_attached`, the payload, with zero body torque: omega^2 = B^-1 [m g 0 0 0]
/// (B of thesis eq. 1.1). For the symmetric quad-X: sqrt((M_q [+ m_L]) g / (4 C_T)) each.
Vector4d hover_rotor_speeds(const VehicleParams& p, bool payload_attached);

}  // namespace antiswing::vehicle
