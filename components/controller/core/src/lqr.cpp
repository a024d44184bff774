#include "antiswing/control/lqr.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "antiswing/math/rotation.hpp"

namespace antiswing::control {

void visit_config(config::Visitor& v, LqrParams& c) {
  using config::field;
  field(v, "mass_vehicle", c.mass_vehicle,
        {.unit = "kg", .min = 0.01, .max = 50.0, .description = "nominal M_q of the model (L.1)"});
  field(v, "mass_payload", c.mass_payload,
        {.unit = "kg", .min = 0.001, .max = 50.0, .description = "nominal m_L of the model (L.1)"});
  field(v, "cable_length", c.cable_length,
        {.unit = "m", .min = 0.01, .max = 10.0, .description = "nominal L of the model (L.1)"});
  field(v, "inertia", c.inertia, {.unit = "kg m^2", .min = 1e-6, .max = 10.0, .description = "nominal J diagonal"});
  field(v, "rotor_time_constant", c.rotor_time_constant,
        {.unit = "s", .min = 1e-4, .max = 1.0, .description = "nominal rotor lag of the delivered wrench (L.2)"});
  field(v, "rate_hz", c.rate_hz,
        {.unit = "Hz",
         .min = 10.0,
         .max = 5000.0,
         .description = "design rate of (L.3); set from the top-level rate_hz"});
  const config::Meta w{.unit = "-", .min = 1e-9, .max = 1e9, .description = "LQR weight (L.4)"};
  field(v, "q_pos_xy", c.q_pos_xy, w);
  field(v, "q_pos_z", c.q_pos_z, w);
  field(v, "q_att_rp", c.q_att_rp, w);
  field(v, "q_yaw", c.q_yaw, w);
  field(v, "q_swing", c.q_swing, w);
  field(v, "q_vel_xy", c.q_vel_xy, w);
  field(v, "q_vel_z", c.q_vel_z, w);
  field(v, "q_rate_rp", c.q_rate_rp, w);
  field(v, "q_rate_yaw", c.q_rate_yaw, w);
  field(v, "q_swing_rate", c.q_swing_rate, w);
  field(v, "q_int_xy", c.q_int_xy, w);
  field(v, "q_int_z", c.q_int_z, w);
  field(v, "q_wrench", c.q_wrench, w);
  field(v, "r_thrust", c.r_thrust, w);
  field(v, "r_torque_rp", c.r_torque_rp, w);
  field(v, "r_torque_yaw", c.r_torque_yaw, w);
  field(v, "max_position_error", c.max_position_error,
        {.unit = "m", .min = 0.01, .max = 100.0, .description = "position error clamp before the gain"});
  field(v, "integral_limit", c.integral_limit,
        {.unit = "m s", .min = 0.0, .max = 100.0, .description = "clamp of the position integral"});
  field(v, "u1_max", c.u1_max, {.unit = "N", .min = 0.0, .max = 1000.0, .description = "thrust limit"});
}

void lqr_model(const LqrParams& p, LqrMatrix& A, LqrInput& B) {
  const double g = math::kGravity;
  const double mL = p.mass_payload, L = p.cable_length, m = p.mass_vehicle + mL;
  Matrix8d M = Matrix8d::Zero(), K = Matrix8d::Zero();
  Eigen::Matrix<double, 8, 4> F = Eigen::Matrix<double, 8, 4>::Zero();
  M(0, 0) = M(1, 1) = M(2, 2) = m;
  for (int i = 0; i < 3; ++i) M(3 + i, 3 + i) = p.inertia[static_cast<std::size_t>(i)];
  M(0, 6) = M(6, 0) = mL * L;
  M(1, 7) = M(7, 1) = mL * L;
  M(6, 6) = M(7, 7) = mL * L * L;
  K(0, 4) = -m * g;  // x row: thrust tilted by theta
  K(1, 3) = m * g;   // y row: -m g phi
  K(6, 6) = K(7, 7) = mL * g * L;
  F(2, 0) = 1.0;
  F(3, 1) = F(4, 2) = F(5, 3) = 1.0;
  const Matrix8d Minv = M.inverse();
  A.setZero();
  B.setZero();
  A.block<8, 8>(0, 8).setIdentity();
  A.block<8, 8>(8, 0) = -Minv * K;
  A.block<8, 4>(8, 16) = Minv * F;
  A.block<4, 4>(16, 16) = -Eigen::Matrix4d::Identity() / p.rotor_time_constant;
  B.block<4, 4>(16, 0) = Eigen::Matrix4d::Identity() / p.rotor_time_constant;
  A.block<3, 3>(20, 0).setIdentity();  // i' = p - p_sp
}

Eigen::MatrixXd matrix_exp(const Eigen::MatrixXd& M) {
  const double norm = M.cwiseAbs().rowwise().sum().maxCoeff();
  int s = 0;
  if (norm > 0.5) s = static_cast<int>(std::ceil(std::log2(norm / 0.5)));
  const Eigen::MatrixXd Ms = M / std::pow(2.0, s);
  const auto n = M.rows();
  Eigen::MatrixXd E = Eigen::MatrixXd::Identity(n, n), term = Eigen::MatrixXd::Identity(n, n);
  for (int k = 1; k <= 20; ++k) {
    term = term * Ms / static_cast<double>(k);
    E += term;
  }
  for (int i = 0; i < s; ++i) E = E * E;
  return E;
}

void discretise_zoh(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double T, Eigen::MatrixXd& Ad,
                    Eigen::MatrixXd& Bd) {
  const auto n = A.rows(), m = B.cols();
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(n + m, n + m);
  Z.topLeftCorner(n, n) = A * T;
  Z.topRightCorner(n, m) = B * T;
  const Eigen::MatrixXd E = matrix_exp(Z);
  Ad = E.topLeftCorner(n, n);
  Bd = E.topRightCorner(n, m);
}

Eigen::MatrixXd solve_dare(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                           const Eigen::MatrixXd& R, int max_iter) {
  // Structure-preserving doubling (Chu, Fan, Lin 2005): A_0 = A, G_0 = B R^-1 B^T, H_0 = Q;
  //   W = I + G_k H_k,  A_{k+1} = A_k W^-1 A_k,  G_{k+1} = G_k + A_k W^-1 G_k A_k^T,
  //   H_{k+1} = H_k + A_k^T H_k W^-1 A_k;  H_k -> X quadratically.
  const auto n = A.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Ak = A, Gk = B * R.ldlt().solve(B.transpose()), Hk = Q;
  for (int k = 0; k < max_iter; ++k) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> W(I + Gk * Hk);
    const Eigen::MatrixXd WA = W.solve(Ak), WG = W.solve(Gk);
    const Eigen::MatrixXd H_next = Hk + Ak.transpose() * Hk * WA;
    Gk = Gk + Ak * WG * Ak.transpose();
    Ak = Ak * WA;
    const double change = (H_next - Hk).norm(), size = H_next.norm();
    Hk = 0.5 * (H_next + H_next.transpose());
    if (!std::isfinite(size)) break;
    if (change <= 1e-12 * std::max(1.0, size)) return Hk;
  }
  throw std::runtime_error("solve_dare: no convergence");
}

LqrGain lqr_gain(const LqrParams& p, double T) {
  LqrMatrix A;
  LqrInput B;
  lqr_model(p, A, B);
  Eigen::MatrixXd Ad, Bd;
  discretise_zoh(A, B, T, Ad, Bd);
  Eigen::VectorXd q(kLqrStates);
  q << p.q_pos_xy, p.q_pos_xy, p.q_pos_z, p.q_att_rp, p.q_att_rp, p.q_yaw, p.q_swing, p.q_swing,  //
      p.q_vel_xy, p.q_vel_xy, p.q_vel_z, p.q_rate_rp, p.q_rate_rp, p.q_rate_yaw, p.q_swing_rate, p.q_swing_rate,
      p.q_wrench, p.q_wrench, p.q_wrench, p.q_wrench, p.q_int_xy, p.q_int_xy, p.q_int_z;
  const Eigen::Vector4d r(p.r_thrust, p.r_torque_rp, p.r_torque_rp, p.r_torque_yaw);
  const Eigen::MatrixXd Q = q.asDiagonal(), R = r.asDiagonal();
  const Eigen::MatrixXd X = solve_dare(Ad, Bd, Q, R);
  const Eigen::MatrixXd S = R + Bd.transpose() * X * Bd;
  return S.ldlt().solve(Bd.transpose() * X * Ad);
}

LqrController::LqrController(const LqrParams& p) : p_(p) {
  const bool ok = p.mass_vehicle > 0 && p.mass_payload > 0 && p.cable_length > 0 && p.rotor_time_constant > 0 &&
                  p.rate_hz > 0 && std::all_of(p.inertia.begin(), p.inertia.end(), [](double j) { return j > 0; });
  if (!ok) throw std::invalid_argument("lqr: masses, cable length, inertia, rotor time constant and rate must be > 0");
  design_dt_ = 1.0 / p.rate_hz;
  K_ = lqr_gain(p_, design_dt_);
  reset();
}

void LqrController::reset() {
  w_model_.setZero();
  integral_.setZero();
  const auto rejected = status_.rejected_inputs;
  status_ = ControllerStatus{};
  status_.rejected_inputs = rejected;
}

std::optional<Wrench> LqrController::update(const State8& x, const Setpoint& sp, double dt,
                                            const SaturationFeedback& sat) {
  if (!inputs_finite(x, sp, dt)) {
    ++status_.rejected_inputs;
    return std::nullopt;
  }
  if (std::abs(dt - design_dt_) > 0.1 * design_dt_) {
    design_dt_ = dt;
    K_ = lqr_gain(p_, design_dt_);
  }
  Eigen::Matrix<double, kLqrStates, 1> s;
  Vector8d e = x.q;
  e.head<3>() = (x.q.head<3>() - sp.p_WB).cwiseMax(-p_.max_position_error).cwiseMin(p_.max_position_error);
  e(idx::kPsi) = math::wrap_pi(x.q(idx::kPsi) - sp.psi);
  s << e, x.qd, w_model_, integral_;
  const Eigen::Vector4d w_cmd = -K_ * s;  // (L.6)

  const double phi = x.q(idx::kPhi), theta = x.q(idx::kTheta);
  const double m_nom = p_.mass_vehicle + p_.mass_payload;
  Wrench w;
  w.u1 = std::clamp(m_nom * math::kGravity + w_cmd(0), 0.0, p_.u1_max);
  const Matrix3d W = math::euler_rate_to_body_rate(phi, theta);
  w.tau_B = W.transpose().lu().solve(Vector3d(w_cmd.tail<3>()));

  // The controller's own model of the delivered wrench (the lag states of L.2), exact step.
  const double a = std::exp(-dt / p_.rotor_time_constant);
  Eigen::Vector4d applied = w_cmd;
  applied(0) = w.u1 - m_nom * math::kGravity;
  w_model_ = a * w_model_ + (1.0 - a) * applied;
  const bool freeze = sat.any();
  if (!freeze) {
    integral_ = (integral_ + e.head<3>() * dt).cwiseMax(-p_.integral_limit).cwiseMin(p_.integral_limit);
  }
  ++status_.steps;
  status_.adaptation_frozen = freeze;
  status_.attitude_desired = Vector3d(0.0, 0.0, sp.psi);
  status_.gravity_estimate = m_nom * math::kGravity;
  return w;
}

}  // namespace antiswing::control
