#include "antiswing/mixer/mixer.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace antiswing::mixer {
namespace {

bool finite(const Wrench& w) { return std::isfinite(w.u1) && w.tau_B.allFinite(); }

Vector4d to_vec(const Wrench& w) { return Vector4d(w.u1, w.tau_B.x(), w.tau_B.y(), w.tau_B.z()); }

Wrench to_wrench(const Vector4d& v) {
  Wrench w;
  w.u1 = v(0);
  w.tau_B = v.tail<3>();
  return w;
}

}  // namespace

Mixer::Mixer(const MixerParams& params) : params_(params), B_(math::effectiveness(params.geometry)) {
  if (!(params.omega_min >= 0.0 && params.omega_max > params.omega_min) || !std::isfinite(params.omega_max))
    throw std::invalid_argument("Mixer: expected 0 <= omega_min < omega_max");
  Eigen::FullPivLU<Matrix4d> lu(B_);
  if (!lu.isInvertible()) throw std::invalid_argument("Mixer: effectiveness matrix is singular");
  B_inv_ = lu.inverse();
  for (int i = 0; i < 4; ++i)
    if (!(B_inv_(i, 0) > 0.0)) throw std::invalid_argument("Mixer: collective thrust must raise every rotor");
  s_min_ = params.omega_min * params.omega_min;
  s_max_ = params.omega_max * params.omega_max;
  last_.omega_sq.setConstant(s_min_);
  last_.omega.setConstant(params.omega_min);
  last_.achieved = to_wrench(B_ * last_.omega_sq);
}

double Mixer::max_thrust() const { return (B_ * Vector4d::Constant(s_max_))(0); }

const Allocation& Mixer::allocate(const Wrench& w, bool* accepted) {
  if (!finite(w)) {
    ++status_.rejected_inputs;
    if (accepted) *accepted = false;
    return last_;
  }
  if (accepted) *accepted = true;
  ++status_.allocations;
  const Vector4d req = to_vec(w);
  const Vector4d d = B_inv_.col(0);  // rotor speeds squared per newton of collective
  const Vector4d a = B_inv_.col(1) * req(1) + B_inv_.col(2) * req(2);
  const Vector4d y = B_inv_.col(3) * req(3);

  Saturation sat;
  // 1. Largest roll/pitch scale k for which some collective t keeps k*a + t*d inside the limits:
  //    for all i, j: (s_min - k a_i)/d_i <= (s_max - k a_j)/d_j.
  double k_rp = 1.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const double coef = a(j) / d(j) - a(i) / d(i);
      const double rhs = s_max_ / d(j) - s_min_ / d(i);
      if (coef > 0.0) k_rp = std::min(k_rp, rhs / coef);
    }
  }
  k_rp = std::clamp(k_rp, 0.0, 1.0);
  if (k_rp < 1.0) {
    sat.roll_pitch_reduced = true;
    sat.roll_pitch_scale = k_rp;
  }
  // 2. Collective shifted into the interval that keeps roll/pitch (airmode).
  const Vector4d a_k = k_rp * a;
  double t_lo = -1e300, t_hi = 1e300;
  for (int i = 0; i < 4; ++i) {
    t_lo = std::max(t_lo, (s_min_ - a_k(i)) / d(i));
    t_hi = std::min(t_hi, (s_max_ - a_k(i)) / d(i));
  }
  if (t_hi < t_lo) t_hi = t_lo;  // numerical round-off only (k_rp makes the interval non-empty)
  const double t = std::clamp(req(0), t_lo, t_hi);
  const Vector4d s0 = a_k + t * d;
  // 3. Yaw with the remaining headroom.
  double k_y = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (y(i) > 0.0) k_y = std::min(k_y, (s_max_ - s0(i)) / y(i));
    if (y(i) < 0.0) k_y = std::min(k_y, (s_min_ - s0(i)) / y(i));
  }
  k_y = std::clamp(k_y, 0.0, 1.0);
  if (k_y < 1.0) {
    sat.yaw_reduced = true;
    sat.yaw_scale = k_y;
  }
  Vector4d s = s0 + k_y * y;
  s = s.cwiseMax(s_min_).cwiseMin(s_max_);  // round-off only

  last_.omega_sq = s;
  last_.omega = s.cwiseSqrt();
  last_.requested = w;
  last_.achieved = to_wrench(B_ * s);
  sat.thrust_delta = last_.achieved.u1 - w.u1;
  sat.thrust_changed = std::abs(sat.thrust_delta) > 1e-9 * std::max(1.0, std::abs(w.u1));
  // Per axis, signed: [roll pitch yaw thrust] = req([1 2 3 0]) - achieved.
  const Vector4d ach = B_ * s;
  constexpr std::array<int, 4> kRow{1, 2, 3, 0};  // row of B (w = [u1 tau_x tau_y tau_z]) per axis
  for (std::size_t ax = 0; ax < 4; ++ax) {
    const int r = kRow[ax];
    const double d_ax = req(r) - ach(r);
    const bool limited = std::abs(d_ax) > 1e-9 * std::max(1.0, std::abs(req(r)));
    sat.unallocated(static_cast<int>(ax)) = limited ? d_ax : 0.0;
    sat.limit[ax] = !limited ? AxisLimit::kFree : (d_ax > 0.0 ? AxisLimit::kUpper : AxisLimit::kLower);
  }
  last_.saturation = sat;
  if (sat.any()) ++status_.saturated;
  return last_;
}

}  // namespace antiswing::mixer
