#pragma once
/// The step from a desired world force to thrust and desired roll/pitch of an
/// underactuated quadrotor (the standard cascade; the thesis is silent here, see
/// docs/controller.md, "From tau_p to u1 and roll/pitch").
///
/// Given the desired force F_W (N, world; for the thesis law F_W = tau_p of eq. 2.8),
/// the heading psi (rad) and the current attitude R_WB:
///   1. direction f = F_W / ||F_W||; if the tilt acos(f_z) exceeds max_tilt (or F_W points
///      down) the horizontal part is kept and the tilt set to max_tilt; F_W = 0 gives f = e3.
///   2. f' = Rz(-psi) f = [s_theta c_phi, -s_phi, c_theta c_phi] (Z-Y-X, thesis eq. 2.2):
///        theta_d = atan2(f'_x, f'_z),  phi_d = atan2(-f'_y, sqrt(f'_x^2 + f'_z^2)).
///   3. thrust: u1 = F_W . (R_WB e3) ("body_z": the part of F_W the current attitude can
///      deliver, PX4 practice) or u1 = ||F_W|| ("norm"); clamped to [0, u1_max].
#include "antiswing/config/schema.hpp"
#include "antiswing/math/types.hpp"

namespace antiswing::control {

/// How u1 is taken from F_W (step 3): "body_z" or "norm" in the file.
enum class ThrustProjection { kBodyZ, kNorm };
inline constexpr std::array<config::EnumName<ThrustProjection>, 2> kThrustProjectionNames{
    {{ThrustProjection::kBodyZ, "body_z"}, {ThrustProjection::kNorm, "norm"}}};

struct CascadeParams {
  double max_tilt_deg = 35.0;  ///< limit of the desired tilt, deg
  ThrustProjection thrust_projection = ThrustProjection::kBodyZ;
  double u1_max = 40.0;  ///< N
};
void visit_config(config::Visitor& v, CascadeParams& c);

struct CascadeOutput {
  double u1 = 0.0;       ///< N
  double phi_d = 0.0;    ///< rad
  double theta_d = 0.0;  ///< rad
};

/// Steps 1-3 above. `R_WB` is the current attitude.
CascadeOutput force_to_attitude(const Vector3d& F_W, double psi, const Matrix3d& R_WB, const CascadeParams& p);

}  // namespace antiswing::control
