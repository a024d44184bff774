#include "antiswing/simulator/plant.hpp"

#include <Eigen/Cholesky>
#include <array>
#include <cmath>

#include "antiswing/math/rotation.hpp"

namespace antiswing::sim {
namespace {

using math::kGravity;
using Matrix32d = Eigen::Matrix<double, 3, 2>;

bool all_finite(const Vector3d& v) { return v.allFinite(); }

/// Replaces non-finite components by 0 (sets `rejected`), clamps the norm to `limit`
/// (sets `saturated`).
Vector3d sanitize(const Vector3d& v, double limit, bool& rejected, bool& saturated) {
  Vector3d out = v;
  if (!all_finite(out)) {
    rejected = true;
    for (int i = 0; i < 3; ++i)
      if (!std::isfinite(out[i])) out[i] = 0.0;
  }
  const double n = out.norm();
  if (n > limit) {
    saturated = true;
    out *= limit / n;
  }
  return out;
}

/// Quadratic-plus-linear drag on an air-relative velocity v_rel (m/s), N.
Vector3d drag(const Vector3d& v_rel, double k_lin, double k_quad) {
  return -k_lin * v_rel - k_quad * v_rel.norm() * v_rel;
}

/// dW/dphi and dW/dtheta of math::euler_rate_to_body_rate.
Matrix3d dW_dphi(double phi, double theta) {
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta);
  Matrix3d D;
  D << 0.0, 0.0, 0.0,     //
      0.0, -sf, cf * ct,  //
      0.0, -cf, -sf * ct;
  return D;
}
Matrix3d dW_dtheta(double phi, double theta) {
  const double cf = std::cos(phi), sf = std::sin(phi), ct = std::cos(theta), st = std::sin(theta);
  Matrix3d D;
  D << 0.0, 0.0, -ct,      //
      0.0, 0.0, -sf * st,  //
      0.0, 0.0, -cf * st;
  return D;
}

/// M(q) for vehicle mass Mq, payload mass m (0: detached), cable L, inertia J.
Matrix8d mass_matrix_impl(const Vector8d& q, double Mq, double m, double L, const Matrix3d& J) {
  Matrix8d M = Matrix8d::Zero();
  M.block<3, 3>(0, 0) = (Mq + m) * Matrix3d::Identity();
  const Matrix3d W = math::euler_rate_to_body_rate(q[idx::kPhi], q[idx::kTheta]);
  const Matrix3d Mr = W.transpose() * J * W;
  M.block<3, 3>(3, 3) = 0.5 * (Mr + Mr.transpose());  // exactly symmetric in floating point
  if (m > 0.0) {
    const Matrix32d Jr = payload_offset_jacobian(q[idx::kAlphaX], q[idx::kAlphaY], L);
    M.block<3, 2>(0, 6) = m * Jr;
    M.block<2, 3>(6, 0) = m * Jr.transpose();
    // m J_r^T J_r = diag(m L^2 c(ay)^2, m L^2): the off-diagonal terms cancel exactly.
    const double cy = std::cos(q[idx::kAlphaY]);
    M(6, 6) = m * L * L * cy * cy;
    M(7, 7) = m * L * L;
  } else {
    M.block<2, 2>(6, 6).setIdentity();  // alpha not integrated without payload
  }
  return M;
}

/// dM/dq_i for i = phi, theta, alpha_x, alpha_y (the only coordinates M depends on).
std::array<Matrix8d, 8> mass_matrix_partials(const Vector8d& q, double m, double L, const Matrix3d& J) {
  std::array<Matrix8d, 8> D;
  for (auto& d : D) d.setZero();
  const double phi = q[idx::kPhi], theta = q[idx::kTheta];
  const Matrix3d W = math::euler_rate_to_body_rate(phi, theta);
  const Matrix3d Wp = dW_dphi(phi, theta);
  const Matrix3d Wt = dW_dtheta(phi, theta);
  D[idx::kPhi].block<3, 3>(3, 3) = Wp.transpose() * J * W + W.transpose() * J * Wp;
  D[idx::kTheta].block<3, 3>(3, 3) = Wt.transpose() * J * W + W.transpose() * J * Wt;
  if (m > 0.0) {
    const double ax = q[idx::kAlphaX], ay = q[idx::kAlphaY];
    const double cx = std::cos(ax), sx = std::sin(ax), cy = std::cos(ay), sy = std::sin(ay);
    Matrix32d dJx, dJy;
    dJx << -sx * cy, -cx * sy,  //
        0.0, 0.0,               //
        cx * cy, -sx * sy;
    dJy << -cx * sy, -sx * cy,  //
        0.0, -sy,               //
        -sx * sy, cx * cy;
    dJx *= L;
    dJy *= L;
    D[idx::kAlphaX].block<3, 2>(0, 6) = m * dJx;
    D[idx::kAlphaX].block<2, 3>(6, 0) = m * dJx.transpose();
    D[idx::kAlphaY].block<3, 2>(0, 6) = m * dJy;
    D[idx::kAlphaY].block<2, 3>(6, 0) = m * dJy.transpose();
    D[idx::kAlphaY](6, 6) = -2.0 * m * L * L * cy * sy;
  }
  return D;
}

/// C(q, q') from the Christoffel symbols of the first kind:
///   C_kj = sum_i 1/2 (dM_kj/dq_i + dM_ki/dq_j - dM_ij/dq_k) q'_i
///        = 1/2 (M' + A - A^T)_kj,  column j of A = (dM/dq_j) q'.
Matrix8d coriolis_impl(const Vector8d& q, const Vector8d& qd, double m, double L, const Matrix3d& J) {
  const auto D = mass_matrix_partials(q, m, L, J);
  Matrix8d Mdot = Matrix8d::Zero();
  Matrix8d A = Matrix8d::Zero();
  for (int i : {idx::kPhi, idx::kTheta, idx::kAlphaX, idx::kAlphaY}) {
    const auto& Di = D[static_cast<std::size_t>(i)];
    Mdot += Di * qd[i];
    A.col(i) = Di * qd;
  }
  return 0.5 * (Mdot + A - A.transpose());
}

/// C(q, q') q' without forming C: sum_i q'_i (dM/dq_i) q' - 1/2 [q'^T (dM/dq_k) q']_k.
Vector8d coriolis_times_qd_impl(const Vector8d& q, const Vector8d& qd, double m, double L, const Matrix3d& J) {
  const auto D = mass_matrix_partials(q, m, L, J);
  Vector8d out = Vector8d::Zero();
  for (int i : {idx::kPhi, idx::kTheta, idx::kAlphaX, idx::kAlphaY}) {
    const Vector8d v = D[static_cast<std::size_t>(i)] * qd;
    out += qd[i] * v;
    out[i] -= 0.5 * qd.dot(v);
  }
  return out;
}

Vector8d gravity_impl(const Vector8d& q, double Mq, double m, double L) {
  Vector8d G = Vector8d::Zero();
  G[idx::kZ] = (Mq + m) * kGravity;
  if (m > 0.0) {
    const double ax = q[idx::kAlphaX], ay = q[idx::kAlphaY];
    G[idx::kAlphaX] = m * kGravity * L * std::sin(ax) * std::cos(ay);
    G[idx::kAlphaY] = m * kGravity * L * std::cos(ax) * std::sin(ay);
  }
  return G;
}

struct Derivative {
  Vector8d qd;
  Vector8d qdd;
  Vector4d rotor_dot;
};

bool state_valid(const State8& s, const Vector4d& rotor, bool attached) {
  if (!s.q.allFinite() || !s.qd.allFinite() || !rotor.allFinite()) return false;
  // Coordinate singularities: Euler gimbal lock and the alpha_y = +-90 deg pole.
  if (std::abs(std::cos(s.q[idx::kTheta])) < 1e-3) return false;
  if (attached && std::abs(std::cos(s.q[idx::kAlphaY])) < 1e-3) return false;
  return true;
}

}  // namespace

Vector3d payload_offset(double ax, double ay, double L) {
  return L * Vector3d(std::sin(ax) * std::cos(ay), std::sin(ay), -std::cos(ax) * std::cos(ay));
}

Eigen::Matrix<double, 3, 2> payload_offset_jacobian(double ax, double ay, double L) {
  const double cx = std::cos(ax), sx = std::sin(ax), cy = std::cos(ay), sy = std::sin(ay);
  Eigen::Matrix<double, 3, 2> J;
  J << cx * cy, -sx * sy,  //
      0.0, cy,             //
      sx * cy, cx * sy;
  return L * J;
}

Plant::Plant(const VehicleParams& params) : params_(params) {
  params_.check();
  effectiveness_ = math::effectiveness(params_.rotor_geometry());
  inertia_ = params_.inertia_matrix();
  reset(State8{});
}

void Plant::reset(const State8& s) { reset(s, hover_rotor_speeds(params_, attached_)); }

void Plant::reset(const State8& s, const Vector4d& rotor_speeds) {
  state_ = s;
  if (!attached_) {
    state_.q.tail<2>().setZero();
    state_.qd.tail<2>().setZero();
  }
  rotor_ =
      rotor_speeds.allFinite() ? Vector4d(rotor_speeds.cwiseMax(0.0).cwiseMin(params_.omega_max)) : Vector4d::Zero();
  last_cmd_ = rotor_;
  qdd_ = forward_dynamics(state_, rotor_, Disturbance{});
  tension_ = tension(state_, qdd_, Disturbance{});
}

void Plant::set_payload_attached(bool attached, const Vector3d& v_WL0) {
  if (attached == attached_) return;
  if (!attached) {
    // Unclasp: the vehicle keeps its velocity; the payload leaves with its own.
    attached_ = false;
    state_.q.tail<2>().setZero();
    state_.qd.tail<2>().setZero();
  } else {
    // Clasp: inelastic pick-up of a payload at v_WL0 hanging straight below B.
    const Vector3d v0 = v_WL0.allFinite() ? v_WL0 : Vector3d::Zero();
    const double Mq = params_.mass_vehicle, m = params_.mass_payload;
    const Vector3d v_common = (Mq * state_.qd.head<3>() + m * v0) / (Mq + m);
    attached_ = true;
    state_.q.tail<2>().setZero();
    state_.qd.tail<2>().setZero();
    state_.qd.head<3>() = v_common;
  }
  qdd_ = forward_dynamics(state_, rotor_, Disturbance{});
  tension_ = tension(state_, qdd_, Disturbance{});
}

Matrix8d Plant::mass_matrix(const Vector8d& q) const {
  return mass_matrix_impl(q, params_.mass_vehicle, payload_mass(), params_.cable_length, inertia_);
}

Matrix8d Plant::coriolis(const Vector8d& q, const Vector8d& qd) const {
  return coriolis_impl(q, qd, payload_mass(), params_.cable_length, inertia_);
}

Vector8d Plant::coriolis_times_qd(const Vector8d& q, const Vector8d& qd) const {
  return coriolis_times_qd_impl(q, qd, payload_mass(), params_.cable_length, inertia_);
}

Vector8d Plant::gravity(const Vector8d& q) const {
  return gravity_impl(q, params_.mass_vehicle, payload_mass(), params_.cable_length);
}

Vector3d Plant::payload_force(const State8& s, const Disturbance& d) const {
  const Eigen::Matrix<double, 3, 2> Jr =
      payload_offset_jacobian(s.q[idx::kAlphaX], s.q[idx::kAlphaY], params_.cable_length);
  const Vector3d v_L = s.qd.head<3>() + Jr * s.qd.tail<2>();
  return d.f_payload_W + drag(v_L - d.wind_W, 0.0, params_.drag_quad_payload);
}

Vector8d Plant::generalized_force(const Vector8d& q, const Vector8d& qd, const Vector4d& omega,
                                  const Disturbance& d) const {
  const Vector4d w = effectiveness_ * omega.cwiseAbs2();  // [u1 tau_B]
  const Matrix3d R = math::R_WB(q[idx::kPhi], q[idx::kTheta], q[idx::kPsi]);
  const Matrix3d W = math::euler_rate_to_body_rate(q[idx::kPhi], q[idx::kTheta]);
  Vector8d Q = Vector8d::Zero();
  // Rotors (thesis 2.1b): thrust along +Z_B at the CoM, torques through W^T.
  Q.head<3>() = R.col(2) * w[0];
  Q.segment<3>(3) = W.transpose() * (w.tail<3>() + d.tau_body_B);
  // Force at the CoM: external plus vehicle drag on the air-relative velocity.
  Q.head<3>() += d.f_body_W + drag(qd.head<3>() - d.wind_W, params_.drag_lin_vehicle, params_.drag_quad_vehicle);
  if (attached_) {
    State8 s;
    s.q = q;
    s.qd = qd;
    const Vector3d F = payload_force(s, d);
    const Eigen::Matrix<double, 3, 2> Jr =
        payload_offset_jacobian(q[idx::kAlphaX], q[idx::kAlphaY], params_.cable_length);
    Q.head<3>() += F;
    Q.tail<2>() += Jr.transpose() * F;
  }
  return Q;
}

Vector8d Plant::forward_dynamics(const State8& s, const Vector4d& omega, const Disturbance& d) const {
  const Matrix8d M = mass_matrix(s.q);
  const Vector8d rhs = generalized_force(s.q, s.qd, omega, d) - coriolis_times_qd(s.q, s.qd) - gravity(s.q);
  Vector8d qdd = M.ldlt().solve(rhs);
  if (!attached_) qdd.tail<2>().setZero();
  return qdd;
}

double Plant::tension(const State8& s, const Vector8d& qdd, const Disturbance& d) const {
  if (!attached_) return 0.0;
  // Payload: m a_L = m g_W + F_ext - T n, n = unit vector from B to the payload.
  // n . a_L = n . p_WB'' - |r'|^2 / L since r . r' = 0 for |r| = L.
  const double L = params_.cable_length, m = params_.mass_payload;
  const double ax = s.q[idx::kAlphaX], ay = s.q[idx::kAlphaY];
  const Vector3d n = payload_offset(ax, ay, L) / L;
  const Vector3d r_dot = payload_offset_jacobian(ax, ay, L) * s.qd.tail<2>();
  const Vector3d g_W(0.0, 0.0, -kGravity);
  return n.dot(m * g_W + payload_force(s, d) - m * qdd.head<3>()) + m * r_dot.squaredNorm() / L;
}

StepReport Plant::step(double dt, const Vector4d& omega_cmd, const Disturbance& d_in) {
  StepReport rep;
  ++counters_.steps;
  if (!std::isfinite(dt) || dt <= 0.0 || dt > 0.1) {
    rep.dt_rejected = true;
    ++counters_.dt_rejected;
    rep.cable_tension = tension_;
    return rep;
  }
  // Rotor command: reject non-finite (hold previous), clamp to [omega_min, omega_max].
  Vector4d cmd = omega_cmd;
  if (!cmd.allFinite()) {
    rep.command_rejected = true;
    ++counters_.commands_rejected;
    cmd = last_cmd_;
  }
  for (int i = 0; i < 4; ++i) {
    const double c = std::min(std::max(cmd[i], params_.omega_min), params_.omega_max);
    if (c != cmd[i]) ++rep.rotors_saturated;
    cmd[i] = c;
  }
  if (rep.rotors_saturated > 0) ++counters_.commands_saturated;
  last_cmd_ = cmd;
  // Disturbances.
  Disturbance d;
  d.f_payload_W = sanitize(d_in.f_payload_W, kMaxForce, rep.disturbance_rejected, rep.disturbance_saturated);
  d.f_body_W = sanitize(d_in.f_body_W, kMaxForce, rep.disturbance_rejected, rep.disturbance_saturated);
  d.tau_body_B = sanitize(d_in.tau_body_B, kMaxTorque, rep.disturbance_rejected, rep.disturbance_saturated);
  d.wind_W = sanitize(d_in.wind_W, kMaxWind, rep.disturbance_rejected, rep.disturbance_saturated);
  if (rep.disturbance_rejected) ++counters_.disturbances_rejected;
  if (rep.disturbance_saturated) ++counters_.disturbances_saturated;

  // RK4 on (q, q', omega).
  const double tau_m = params_.rotor_time_constant;
  auto f = [&](const State8& s, const Vector4d& w) {
    Derivative k;
    k.qd = s.qd;
    k.qdd = forward_dynamics(s, w, d);
    k.rotor_dot = (cmd - w) / tau_m;
    return k;
  };
  auto advance = [](const State8& s, const Vector4d& w, const Derivative& k, double h, State8& s_out, Vector4d& w_out) {
    s_out.q = s.q + h * k.qd;
    s_out.qd = s.qd + h * k.qdd;
    w_out = w + h * k.rotor_dot;
  };
  const State8 s0 = state_;
  const Vector4d w0 = rotor_;
  State8 s1, s2, s3;
  Vector4d w1, w2, w3;
  const Derivative k1 = f(s0, w0);
  advance(s0, w0, k1, 0.5 * dt, s1, w1);
  const Derivative k2 = f(s1, w1);
  advance(s0, w0, k2, 0.5 * dt, s2, w2);
  const Derivative k3 = f(s2, w2);
  advance(s0, w0, k3, dt, s3, w3);
  const Derivative k4 = f(s3, w3);
  State8 s_new;
  s_new.q = s0.q + dt / 6.0 * (k1.qd + 2.0 * k2.qd + 2.0 * k3.qd + k4.qd);
  s_new.qd = s0.qd + dt / 6.0 * (k1.qdd + 2.0 * k2.qdd + 2.0 * k3.qdd + k4.qdd);
  Vector4d w_new = w0 + dt / 6.0 * (k1.rotor_dot + 2.0 * k2.rotor_dot + 2.0 * k3.rotor_dot + k4.rotor_dot);
  w_new = w_new.cwiseMax(0.0).cwiseMin(params_.omega_max);

  if (!state_valid(s_new, w_new, attached_)) {
    rep.state_rejected = true;
    ++counters_.states_rejected;
    rep.cable_tension = tension_;
    return rep;
  }
  state_ = s_new;
  rotor_ = w_new;
  qdd_ = forward_dynamics(state_, rotor_, d);
  tension_ = tension(state_, qdd_, d);
  rep.cable_tension = tension_;
  if (attached_ && tension_ <= 0.0) {
    rep.cable_slack = true;
    ++counters_.slack_steps;
  }
  return rep;
}

Wrench Plant::rotor_wrench() const {
  const Vector4d w = effectiveness_ * rotor_.cwiseAbs2();
  Wrench out;
  out.u1 = w[0];
  out.tau_B = w.tail<3>();
  return out;
}

double Plant::energy() const {
  const double kinetic = 0.5 * state_.qd.dot(mass_matrix(state_.q) * state_.qd);
  double potential = params_.mass_vehicle * kGravity * state_.q[idx::kZ];
  if (attached_) potential += params_.mass_payload * kGravity * p_WL()[2];
  return kinetic + potential;
}

Vector3d Plant::momentum() const {
  Vector3d p = params_.mass_vehicle * state_.qd.head<3>();
  if (attached_) p += params_.mass_payload * v_WL();
  return p;
}

Vector3d Plant::p_WL() const {
  if (!attached_) return state_.q.head<3>() - Vector3d(0.0, 0.0, params_.cable_length);
  return state_.q.head<3>() + payload_offset(state_.q[idx::kAlphaX], state_.q[idx::kAlphaY], params_.cable_length);
}

Vector3d Plant::v_WL() const {
  if (!attached_) return state_.qd.head<3>();
  return state_.qd.head<3>() +
         payload_offset_jacobian(state_.q[idx::kAlphaX], state_.q[idx::kAlphaY], params_.cable_length) *
             state_.qd.tail<2>();
}

}  // namespace antiswing::sim
