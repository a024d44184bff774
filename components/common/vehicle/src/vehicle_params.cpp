#include "antiswing/vehicle/vehicle_params.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <Eigen/LU>

#include "antiswing/math/rotation.hpp"

namespace antiswing::vehicle {

math::RotorGeometry VehicleParams::rotor_geometry() const {
  math::RotorGeometry g;
  g.arm_length = arm_length;
  g.thrust_coeff = thrust_coeff;
  g.moment_coeff = moment_coeff;
  for (std::size_t i = 0; i < 4; ++i) {
    g.angle[i] = rotor_angle_deg[i] * math::kDegToRad;
    g.spin[i] = rotor_spin[i];
  }
  return g;
}

Matrix3d VehicleParams::inertia_matrix() const { return Vector3d(inertia[0], inertia[1], inertia[2]).asDiagonal(); }

void VehicleParams::check() const {
  auto fail = [](const char* key, double value, const std::string& expected) {
    throw config::RuleViolation(key, fmt::format("{}", value), expected);
  };
  auto positive = [&](double x, const char* name) {
    if (!std::isfinite(x) || x <= 0.0) fail(name, x, "a finite number > 0");
  };
  positive(mass_vehicle, "mass_vehicle");
  positive(mass_payload, "mass_payload");
  positive(cable_length, "cable_length");
  positive(arm_length, "arm_length");
  positive(thrust_coeff, "thrust_coeff");
  positive(moment_coeff, "moment_coeff");
  positive(rotor_time_constant, "rotor_time_constant");
  for (double j : inertia) positive(j, "inertia");
  for (double s : rotor_spin)
    if (s != 1.0 && s != -1.0) fail("rotor_spin", s, "one of {-1, 1}");
  if (!(omega_min >= 0.0 && omega_min < omega_max && std::isfinite(omega_max)))
    fail("omega_min", omega_min, fmt::format(">= 0 and < omega_max ({})", omega_max));
  for (double k : {drag_lin_vehicle, drag_quad_vehicle, drag_quad_payload})
    if (!std::isfinite(k) || k < 0.0) fail("drag_lin_vehicle/drag_quad_vehicle/drag_quad_payload", k, ">= 0");
  // The allocation must be invertible (four independent rotors).
  const Matrix4d B = math::effectiveness(rotor_geometry());
  if (std::abs(B.determinant()) < 1e-30)
    fail("rotor_angle_deg", rotor_angle_deg[0], "rotor azimuths and spins with an invertible effectiveness matrix");
  try {
    esc.check();
  } catch (const std::invalid_argument& e) {
    fail("esc", 0.0, e.what());
  }
}

void check_config(const VehicleParams& p) { p.check(); }

void visit_config(config::Visitor& v, VehicleParams& p) {
  using config::field;
  field(v, "mass_vehicle", p.mass_vehicle, {.unit = "kg", .min = 0.1, .max = 20.0, .description = "M_q, vehicle mass"});
  field(v, "inertia", p.inertia,
        {.unit = "kg m^2", .min = 1e-5, .max = 10.0, .description = "diag(J_xx, J_yy, J_zz) about the CoM, body axes"});
  field(v, "arm_length", p.arm_length, {.unit = "m", .min = 0.01, .max = 2.0, .description = "CoM to rotor axis"});
  field(v, "thrust_coeff", p.thrust_coeff,
        {.unit = "N/(rad/s)^2", .min = 1e-9, .max = 1e-2, .description = "C_T: rotor thrust f = C_T omega^2"});
  field(v, "moment_coeff", p.moment_coeff,
        {.unit = "m", .min = 1e-5, .max = 1.0, .description = "C_M: yaw reaction torque per unit thrust"});
  field(v, "rotor_angle_deg", p.rotor_angle_deg,
        {.unit = "deg", .min = -360.0, .max = 360.0, .description = "rotor azimuths from +X_B, counter-clockwise"});
  field(v, "rotor_spin", p.rotor_spin,
        {.unit = "-",
         .description = "sign (+1/-1) of each rotor's reaction torque about +Z_B",
         .allowed = config::kSigns});
  field(v, "rotor_time_constant", p.rotor_time_constant,
        {.unit = "s", .min = 1e-4, .max = 1.0, .description = "first-order rotor speed time constant"});
  field(v, "omega_min", p.omega_min, {.unit = "rad/s", .min = 0.0, .max = 5000.0, .description = "idle rotor speed"});
  field(v, "omega_max", p.omega_max,
        {.unit = "rad/s", .min = 1.0, .max = 5000.0, .description = "maximum rotor speed"});
  field(v, "mass_payload", p.mass_payload,
        {.unit = "kg", .min = 0.001, .max = 10.0, .description = "m_L, payload mass"});
  field(v, "cable_length", p.cable_length, {.unit = "m", .min = 0.05, .max = 10.0, .description = "L, cable length"});
  field(
      v, "drag_lin_vehicle", p.drag_lin_vehicle,
      {.unit = "N s/m", .min = 0.0, .max = 10.0, .description = "linear drag of the vehicle on air-relative velocity"});
  field(v, "drag_quad_vehicle", p.drag_quad_vehicle,
        {.unit = "N s^2/m^2", .min = 0.0, .max = 10.0, .description = "quadratic drag 0.5 rho C_d A of the vehicle"});
  field(v, "drag_quad_payload", p.drag_quad_payload,
        {.unit = "N s^2/m^2", .min = 0.0, .max = 10.0, .description = "quadratic drag 0.5 rho C_d A of the payload"});
  field(v, "esc", p.esc, "ESC thrust-to-pulse curve of the PWM sink (docs/mixer.md)");
}

Vector4d hover_rotor_speeds(const VehicleParams& p, bool payload_attached) {
  const double m = p.mass_vehicle + (payload_attached ? p.mass_payload : 0.0);
  const Matrix4d B = math::effectiveness(p.rotor_geometry());
  const Vector4d w2 = B.lu().solve(Vector4d(m * math::kGravity, 0.0, 0.0, 0.0));
  return w2.cwiseMax(0.0).cwiseSqrt();
}

}  // namespace antiswing::vehicle
