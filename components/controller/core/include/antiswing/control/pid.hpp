#pragma once
/// Cascaded PID of the PX4 multicopter kind (position P -> velocity PID -> acceleration /
/// thrust vector -> attitude P -> rate PID), on the 8-DoF state:
///   v_sp  = clamp(Kp_pos (p_sp - p), v_max)
///   a_sp  = Kp_vel (v_sp - v) + Ki_vel int(v_sp - v) - Kd_vel v'_filtered
///           + k_swing s_sign [alpha_x', alpha_y', 0]      (optional, k_swing = 0 default:
///                                                          no swing feedback)
///   F_W   = m_hat (a_sp + g e3)  -> u1, phi_d, theta_d (cascade.hpp)
///   eta'_sp = clamp(Kp_att (eta_d - eta), rate_max)     (Euler rates)
///   eta''_sp = Kp_rate (eta'_sp - eta') + Ki_rate int(...)
///   tau_B = J_hat W eta''_sp + omega_B x J_hat omega_B
/// Integrators have a limit and do not integrate while the mixer saturates (anti-windup).
/// The velocity derivative term uses a first-order filtered difference of v (time constant
/// d_filter), 0 by default.
#include "antiswing/control/cascade.hpp"
#include "antiswing/control/controller.hpp"

namespace antiswing::control {

struct PidParams {
  std::array<double, 3> pos_p{1.0, 1.0, 1.5};            ///< 1/s
  std::array<double, 3> vel_p{2.0, 2.0, 4.0};            ///< 1/s
  std::array<double, 3> vel_i{0.4, 0.4, 2.0};            ///< 1/s^2
  std::array<double, 3> vel_d{0.0, 0.0, 0.0};            ///< -
  double vel_max = 2.0;                                  ///< m/s
  double vel_i_limit = 3.0;                              ///< m/s^2 limit of the integral term
  double d_filter = 0.02;                                ///< s
  std::array<double, 3> att_p{8.0, 8.0, 4.0};            ///< 1/s
  double rate_max = 4.0;                                 ///< rad/s
  std::array<double, 3> rate_p{25.0, 25.0, 12.0};        ///< 1/s
  std::array<double, 3> rate_i{2.0, 2.0, 1.0};           ///< 1/s^2
  double rate_i_limit = 5.0;                             ///< rad/s^2
  double mass = 1.7;                                     ///< m_hat = M_q + m_L nominal, kg
  std::array<double, 3> inertia{0.0125, 0.0125, 0.023};  ///< J_hat diagonal, kg m^2
  double swing_rate_gain = 0.0;                          ///< k_swing, m/(s rad); 0 = no swing feedback
  double swing_sign = 1.0;                               ///< sign s_sign (+1 damps with the plant's alpha convention)
  CascadeParams cascade;
};
void visit_config(config::Visitor& v, PidParams& c);

class PidController final : public Controller {
 public:
  explicit PidController(const PidParams& p);
  std::optional<Wrench> update(const State8& x, const Setpoint& sp, double dt, const SaturationFeedback& sat) override;
  void reset() override;
  [[nodiscard]] ControllerStatus status() const override { return status_; }
  [[nodiscard]] std::string name() const override { return "pid"; }

 private:
  PidParams p_;
  Vector3d vel_int_ = Vector3d::Zero();   // m/s^2
  Vector3d rate_int_ = Vector3d::Zero();  // rad/s^2
  Vector3d v_prev_ = Vector3d::Zero();    // m/s
  Vector3d dv_filt_ = Vector3d::Zero();   // m/s^2
  bool first_ = true;
  ControllerStatus status_;
};

}  // namespace antiswing::control
