#pragma once
/// Full-state discrete LQR on the wrench: the strongest linear baseline (docs/controller.md,
/// "LQR", eqs. (L.1)-(L.6)).
///
/// Model: the 8-DoF plant of the thesis (2.1a) linearised at hover (q = [0 0 z 0 0 0 0 0],
/// q' = 0, psi = 0, u1 = m g) with NOMINAL parameters (config values, never the plant's):
///   M0 q'' + K0 q = F0 w,   w = [du1 tau_x tau_y tau_z]                          (L.1)
///   M0 = [m I3, 0, 0; 0, J, 0; mL L [e1 e2]^T, 0, mL L^2 I2] (symmetric, m = M_q + m_L,
///        M0(x, ax) = M0(y, ay) = mL L),
///   K0(x, theta) = -m g, K0(y, phi) = +m g, K0(ax, ax) = K0(ay, ay) = mL g L,
///   F0 = [0 0 1 0; 0 0 0 0 ...]: du1 on z, tau on phi, theta, psi (W = I at hover).
/// Augmented with the rotor lag of the delivered wrench, w' = (w_cmd - w) / T_m, and the
/// integral of the position error i' = p - p_sp (against wind):
///   s = [e_q (8); q' (8); w (4); i (3)]  (23 states),  s' = A s + B w_cmd             (L.2)
/// Discretised with a zero-order hold at the control period T (exact, matrix exponential):
///   Ad = e^{A T}, Bd = int_0^T e^{A t} dt B                                          (L.3)
/// Q = diag(weights), R = diag(weights); X solves the DARE
///   X = Ad^T X Ad - Ad^T X Bd (R + Bd^T X Bd)^-1 Bd^T X Ad + Q                       (L.4)
/// (structure-preserving doubling, solve_dare), K = (R + Bd^T X Bd)^-1 Bd^T X Ad       (L.5)
///   w_cmd = -K s;  u1 = m_nom g + du1 (clamped to [0, u1_max]);  tau_B = W^-T tau    (L.6)
/// The controller keeps its own model of w (the lag driven by its own commands). Position
/// errors are clamped to +-max_position_error before use; the integral does not grow while
/// the mixer saturates and is clamped to +-integral_limit. The design is redone when the
/// step dt differs from the design period by more than 10 %.
#include <Eigen/Core>

#include "antiswing/config/schema.hpp"
#include "antiswing/control/controller.hpp"

namespace antiswing::control {

struct LqrParams {
  // Nominal model (config values; the plant's own are unknown to the controller).
  double mass_vehicle = 1.5;                              ///< M_q nominal, kg
  double mass_payload = 0.2;                              ///< m_L nominal, kg
  double cable_length = 0.6;                              ///< L nominal, m
  std::array<double, 3> inertia{0.0125, 0.0125, 0.0244};  ///< J nominal diagonal, kg m^2
  double rotor_time_constant = 0.03;                      ///< T_m nominal, s
  double rate_hz = 250.0;                                 ///< design rate (the factory sets it from rate_hz), Hz
  // Weights of Q (per state group) and R.
  double q_pos_xy = 10.0, q_pos_z = 20.0;          ///< 1/m^2
  double q_att_rp = 1.0, q_yaw = 1.0;              ///< 1/rad^2
  double q_swing = 2.0;                            ///< 1/rad^2
  double q_vel_xy = 1.0, q_vel_z = 2.0;            ///< s^2/m^2
  double q_rate_rp = 0.05, q_rate_yaw = 0.05;      ///< s^2/rad^2
  double q_swing_rate = 0.2;                       ///< s^2/rad^2
  double q_int_xy = 2.0, q_int_z = 4.0;            ///< 1/(m s)^2
  double q_wrench = 1e-6;                          ///< on the lag states (regularisation)
  double r_thrust = 0.05;                          ///< 1/N^2
  double r_torque_rp = 50.0, r_torque_yaw = 50.0;  ///< 1/(N m)^2
  double max_position_error = 1.0;                 ///< m
  double integral_limit = 1.0;                     ///< m s
  double u1_max = 40.0;                            ///< N
};
void visit_config(config::Visitor& v, LqrParams& c);

inline constexpr int kLqrStates = 23;
using LqrMatrix = Eigen::Matrix<double, kLqrStates, kLqrStates>;
using LqrInput = Eigen::Matrix<double, kLqrStates, 4>;
using LqrGain = Eigen::Matrix<double, 4, kLqrStates>;

/// Continuous-time (A, B) of (L.1)-(L.2) for the nominal parameters of p.
void lqr_model(const LqrParams& p, LqrMatrix& A, LqrInput& B);

/// e^{M} by scaling and squaring with a Taylor series (exact to ~1e-15 relative).
Eigen::MatrixXd matrix_exp(const Eigen::MatrixXd& M);

/// ZOH discretisation (L.3) of (A, B) at period T (s): Ad, Bd.
void discretise_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T, Eigen::MatrixXd& Ad,
                    Eigen::MatrixXd& Bd);

/// Stabilising solution of the DARE (L.4) by the structure-preserving doubling algorithm.
/// @throws std::runtime_error if it does not converge in max_iter doublings.
Eigen::MatrixXd solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                           const Eigen::MatrixXd& R, int max_iter = 100);

/// K of (L.5) for p at period T (s).
LqrGain lqr_gain(const LqrParams& p, double T);

class LqrController final : public Controller {
 public:
  /// @throws std::invalid_argument on non-positive masses, lengths, inertias or weights.
  explicit LqrController(const LqrParams& p);
  std::optional<Wrench> update(const State8& x, const Setpoint& sp, double dt, const SaturationFeedback& sat) override;
  void reset() override;
  [[nodiscard]] ControllerStatus status() const override { return status_; }
  [[nodiscard]] std::string name() const override { return "lqr"; }
  [[nodiscard]] const LqrGain& gain() const { return K_; }
  [[nodiscard]] double design_period() const { return design_dt_; }

 private:
  LqrParams p_;
  LqrGain K_;
  double design_dt_ = 0.0;                             // s
  Eigen::Vector4d w_model_ = Eigen::Vector4d::Zero();  // delivered wrench deviation (model), N / N m
  Vector3d integral_ = Vector3d::Zero();               // m s
  ControllerStatus status_;
};

}  // namespace antiswing::control
