#include "antiswing/tools/margins.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

#include "antiswing/control/attitude_pd.hpp"
#include "antiswing/control/cascade.hpp"
#include "antiswing/control/lqr.hpp"
#include "antiswing/math/rotation.hpp"

namespace antiswing::tools {
namespace {

constexpr double kStep = 1e-6;  // central-difference step, in the unit of each input

/// d(out)/d(in) at the hover point by central differences of `f`.
template <typename F>
double slope(F&& f) {
  return (f(kStep) - f(-kStep)) / (2.0 * kStep);
}

/// Closed loop of a discrete plant (Ad, Bd: one input), u_k = K y_{k - d_i} per measured
/// state (K, d: one entry per plant state; d < 0: not measured), applied `dc` ticks late.
/// Returns the eigenvalue of largest modulus as a growth rate.
Growth closed_loop_growth(const Eigen::MatrixXd& Ad, const Eigen::MatrixXd& Bd, const Eigen::RowVectorXd& K,
                          const std::vector<int>& delay, int dc, double T) {
  const auto n = static_cast<int>(Ad.rows());
  int D = 0;
  for (const int d : delay) D = std::max(D, d);
  const int N = n * (D + 1) + dc;  // [s_k, s_{k-1} .. s_{k-D}, u_{k-1} .. u_{k-dc}]
  Eigen::RowVectorXd Kc = Eigen::RowVectorXd::Zero(N);
  for (int i = 0; i < n; ++i)
    if (delay[static_cast<std::size_t>(i)] >= 0) Kc(n * delay[static_cast<std::size_t>(i)] + i) += K(i);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(N, N);
  A.topLeftCorner(n, n) = Ad;
  for (int l = 1; l <= D; ++l) A.block(n * l, n * (l - 1), n, n).setIdentity();
  if (dc == 0) {
    A.topRows(n) += Bd * Kc;
  } else {
    const int u0 = n * (D + 1);
    A.block(0, u0 + dc - 1, n, 1) = Bd;
    A.row(u0) = Kc;
    for (int j = 1; j < dc; ++j) A(u0 + j, u0 + j - 1) = 1.0;
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A, false);
  Growth g{-std::numeric_limits<double>::infinity(), 0.0};
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const std::complex<double> z = es.eigenvalues()(i);
    const double r = std::log(std::max(std::abs(z), 1e-300)) / T;
    if (r > g.rate) g = {r, std::abs(std::arg(z)) / T};
  }
  return g;
}

/// The ends of a range, once if they are equal.
std::vector<double> ends(const std::array<double, 2>& r) {
  return r[0] == r[1] ? std::vector<double>{r[0]} : std::vector<double>{r[0], r[1]};
}

int ticks(double s, double T) { return static_cast<int>(std::lround(std::max(0.0, s) / T)); }

void check_point(const LoopPoint& p) {
  if (!(p.rate_hz > 0.0 && p.rotor_tau > 0.0 && p.vehicle_mass > 0.0 && p.inertia > 0.0 && p.payload_mass >= 0.0 &&
        p.cable_length > 0.0))
    throw std::invalid_argument("margins: a rate, rotor lag, mass, inertia and cable must be > 0");
}

}  // namespace

LinearisedAntiSwing linearise(const control::AntiSwingParams& params, double cable_length) {
  if (params.attitude_loop != control::AttitudeLoop::kInnerPd)
    throw std::invalid_argument("margins: only an anti_swing setting with attitude_loop: inner_pd is linearised");
  control::AntiSwingParams p = params;
  p.robust_adaptive = false;  // the linear part: Delta_tau = 0, no adaptation
  control::AntiSwingController law("margins", p);
  if (cable_length > 0.0) law.assume_cable_length(cable_length);
  const auto tau = [&](int row, int coord, bool rate, double h) {
    State8 x;
    (rate ? x.qd : x.q)(coord) = h;
    return law.evaluate(x, Vector6d::Zero()).tau(row);
  };
  const double f_hover = law.evaluate(State8{}, Vector6d::Zero()).tau(idx::kZ);
  const auto tilt = [&](int axis, double h) {
    Vector3d F(0.0, 0.0, f_hover);
    F(axis) = h;
    const auto c = control::force_to_attitude(F, 0.0, Matrix3d::Identity(), p.cascade);
    return axis == 0 ? c.theta_d : -c.phi_d;  // y in the frame a = -phi
  };
  const auto torque = [&](int axis, bool rate, double h) {
    State8 x;
    Vector3d eta_d = Vector3d::Zero();
    if (rate) x.qd(idx::kPhi + axis) = h;
    else eta_d(axis) = h;
    return control::attitude_pd(x, eta_d, p.attitude)(axis);
  };
  LinearisedAntiSwing out;
  for (int a = 0; a < 2; ++a) {
    LateralLaw& l = a == 0 ? out.x : out.y;
    const int alpha = a == 0 ? idx::kAlphaX : idx::kAlphaY;
    l.kp = -slope([&](double h) { return tau(a, a, false, h); });
    l.kd = -slope([&](double h) { return tau(a, a, true, h); });
    l.k_swing = slope([&](double h) { return tau(a, alpha, false, h); });
    l.k_swing_rate = slope([&](double h) { return tau(a, alpha, true, h); });
    l.tilt_per_newton = slope([&](double h) { return tilt(a, h); });
    // roll: a = -phi and tau_a = -tau_phi, so the slopes read the same
    l.torque_kp = slope([&](double h) { return torque(a == 0 ? 1 : 0, false, h); });
    l.torque_kd = -slope([&](double h) { return torque(a == 0 ? 1 : 0, true, h); });
  }
  out.z.kp = -slope([&](double h) { return tau(idx::kZ, idx::kZ, false, h); });
  out.z.kd = -slope([&](double h) { return tau(idx::kZ, idx::kZ, true, h); });
  out.yaw.kp = slope([&](double h) { return torque(2, false, h); });
  out.yaw.kd = -slope([&](double h) { return torque(2, true, h); });
  return out;
}

Growth lateral_growth(const LateralLaw& law, const LoopPoint& p) {
  check_point(p);
  const double g = math::kGravity, T = 1.0 / p.rate_hz;
  const double mL = p.payload_mass, L = p.cable_length, m = p.vehicle_mass + mL;
  const bool swing = mL > 0.0;
  const int nq = swing ? 3 : 2, n = 2 * nq + 1;  // q = [x, a, (alpha)], q', rotor torque
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nq, nq), Kq = Eigen::MatrixXd::Zero(nq, nq);
  M(0, 0) = m;
  M(1, 1) = p.inertia;
  Kq(0, 1) = -m * g;  // the hover thrust m g tilted by a
  if (swing) {
    M(0, 2) = mL * L;
    M(2, 0) = 1.0;  // the pendulum row over m L: x'' + L alpha'' + g alpha = 0
    M(2, 2) = L;
    Kq(2, 2) = g;
  }
  Eigen::VectorXd F = Eigen::VectorXd::Zero(nq);
  F(1) = 1.0;
  const Eigen::MatrixXd Mi = M.inverse();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n), B = Eigen::MatrixXd::Zero(n, 1);
  A.block(0, nq, nq, nq).setIdentity();
  A.block(nq, 0, nq, nq) = -Mi * Kq;
  A.block(nq, n - 1, nq, 1) = Mi * F;
  A(n - 1, n - 1) = -1.0 / p.rotor_tau;
  B(n - 1, 0) = 1.0 / p.rotor_tau;
  Eigen::MatrixXd Ad, Bd;
  control::discretise_zoh(A, B, T, Ad, Bd);
  // torque command = torque_kp (tilt_per_newton F - a) - torque_kd a'
  const double s = law.torque_kp * law.tilt_per_newton;
  Eigen::RowVectorXd K = Eigen::RowVectorXd::Zero(n);
  std::vector<int> d(static_cast<std::size_t>(n), -1);
  const int ds = ticks(p.state_latency, T), dw = ticks(p.swing_latency, T);
  K(0) = -s * law.kp;
  K(nq) = -s * law.kd;
  K(1) = -law.torque_kp;
  K(nq + 1) = -law.torque_kd;
  const auto nqs = static_cast<std::size_t>(nq);
  d[0] = d[1] = d[nqs] = d[nqs + 1] = ds;
  if (swing) {
    K(2) = s * law.k_swing;
    K(nq + 2) = s * law.k_swing_rate;
    d[2] = d[nqs + 2] = dw;
  }
  return closed_loop_growth(Ad, Bd, K, d, ticks(p.command_latency, T), T);
}

Growth axis_growth(const AxisLaw& law, double moment, const LoopPoint& p) {
  check_point(p);
  if (!(moment > 0.0)) throw std::invalid_argument("margins: a loop's mass or inertia must be > 0");
  const double T = 1.0 / p.rate_hz;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(3, 3), B = Eigen::MatrixXd::Zero(3, 1);  // [e, e', u]
  A(0, 1) = 1.0;
  A(1, 2) = 1.0 / moment;
  A(2, 2) = -1.0 / p.rotor_tau;
  B(2, 0) = 1.0 / p.rotor_tau;
  Eigen::MatrixXd Ad, Bd;
  control::discretise_zoh(A, B, T, Ad, Bd);
  Eigen::RowVectorXd K(3);
  K << -law.kp, -law.kd, 0.0;
  const int ds = ticks(p.state_latency, T);
  return closed_loop_growth(Ad, Bd, K, {ds, ds, -1}, ticks(p.command_latency, T), T);
}

std::vector<double> margin_cables(const EnvelopeConfig& env, const MarginOptions& opt) {
  const auto& c = env.ranges.cable_length;
  std::vector<double> cables;
  cables.reserve(static_cast<std::size_t>(opt.cable_points));
  for (int i = 0; i < opt.cable_points; ++i)
    cables.push_back(opt.cable_points == 1 ? c[0] : c[0] + (c[1] - c[0]) * i / (opt.cable_points - 1));
  return cables;
}

std::vector<MarginRow> envelope_margins(const LinearisedAntiSwing& law, const EnvelopeConfig& env,
                                        const sim::VehicleParams& nominal, const MarginOptions& opt) {
  if (opt.cable_points < 1) throw std::invalid_argument("margins: hops >= 0, cable_points >= 1");
  return envelope_margins(std::vector<LinearisedAntiSwing>(static_cast<std::size_t>(opt.cable_points), law), env,
                          nominal, opt);
}

std::vector<MarginRow> envelope_margins(const std::vector<LinearisedAntiSwing>& laws, const EnvelopeConfig& env,
                                        const sim::VehicleParams& nominal, const MarginOptions& opt) {
  if (opt.hops < 0 || opt.cable_points < 1) throw std::invalid_argument("margins: hops >= 0, cable_points >= 1");
  const auto& r = env.ranges;
  const std::vector<double> cables = margin_cables(env, opt);
  if (laws.size() != cables.size()) throw std::invalid_argument("margins: one linearised law per cable");
  const LinearisedAntiSwing& law = laws.front();
  std::vector<double> payloads = ends(r.payload_mass);
  payloads.insert(payloads.begin(), 0.0);
  const std::vector<double> extra = ends({std::floor(r.extra_periods[0]), std::floor(r.extra_periods[1])});
  const std::vector<double> swing_latencies = ends(r.swing_latency), mass_scales = ends(r.vehicle_mass_scale),
                            inertia_scales = ends(r.inertia_scale), rotor_taus = ends(r.rotor_time_constant),
                            imu_latencies = ends(r.imu_latency), command_latencies = ends(r.command_latency);
  std::vector<MarginRow> rows(4);
  rows[0].loop = "lateral x";
  rows[1].loop = "lateral y";
  rows[2].loop = "vertical";
  rows[3].loop = "yaw";
  for (auto& row : rows) {
    row.worst.rate = -std::numeric_limits<double>::infinity();
    row.worst_by_rate.assign(r.rates_hz.size(), -std::numeric_limits<double>::infinity());
  }
  for (int a = 0; a < 2; ++a)
    rows[static_cast<std::size_t>(a)].worst_by_cable.assign(cables.size(), -std::numeric_limits<double>::infinity());
  const auto note = [](MarginRow& row, std::size_t rate_index, const Growth& g, const LoopPoint& p) {
    ++row.corners;
    if (g.rate > 0.0) ++row.growing;
    if (g.rate > row.worst.rate) {
      row.worst = g;
      row.worst_point = p;
    }
    row.worst_by_rate[rate_index] = std::max(row.worst_by_rate[rate_index], g.rate);
  };
  for (std::size_t ri = 0; ri < r.rates_hz.size(); ++ri) {
    const double rate = r.rates_hz[ri];
    for (const double ms : mass_scales)
      for (const double js : inertia_scales)
        for (const double tau : rotor_taus)
          for (const double imu : imu_latencies)
            for (const double cmd : command_latencies)
              for (const double ex : extra) {
                LoopPoint p;
                p.rate_hz = rate;
                p.vehicle_mass = nominal.mass_vehicle * ms;
                p.rotor_tau = tau;
                p.state_latency = imu;
                p.command_latency = cmd + (ex + opt.hops) / rate;
                for (const double mL : payloads) {
                  p.payload_mass = mL;
                  p.inertia = nominal.inertia[2] * js;
                  if (mL == payloads.front() || mL == payloads.back())  // the vertical loop: the total mass only
                    note(rows[2], ri, axis_growth(law.z, p.vehicle_mass + mL, p), p);
                  if (mL == 0.0) note(rows[3], ri, axis_growth(law.yaw, p.inertia, p), p);
                  for (std::size_t ci = 0; ci < (mL > 0.0 ? cables.size() : 1); ++ci) {
                    p.cable_length = cables[ci];
                    for (std::size_t si = 0; si < (mL > 0.0 ? swing_latencies.size() : 1); ++si) {
                      p.swing_latency = swing_latencies[si];
                      for (int a = 0; a < 2; ++a) {
                        p.inertia = nominal.inertia[a == 0 ? 1 : 0] * js;
                        auto& row = rows[static_cast<std::size_t>(a)];
                        Growth g = lateral_growth(a == 0 ? laws[ci].x : laws[ci].y, p);
                        // No payload: the estimate holds wherever the last swing left it, so the
                        // corner is flown with every cable's law (one corner, the worst of them).
                        for (std::size_t cj = 1; mL == 0.0 && cj < laws.size(); ++cj) {
                          const Growth gj = lateral_growth(a == 0 ? laws[cj].x : laws[cj].y, p);
                          if (gj.rate > g.rate) g = gj;
                        }
                        note(row, ri, g, p);
                        if (mL > 0.0) row.worst_by_cable[ci] = std::max(row.worst_by_cable[ci], g.rate);
                      }
                    }
                  }
                }
              }
  }
  return rows;
}

std::string margins_table(const std::vector<MarginRow>& rows, const std::vector<double>& rates_hz,
                          const std::vector<double>& cables) {
  std::string s =
      "| loop | corners growing | worst growth (1/s) | at (rad/s) | worst corner |\n|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    const auto& p = r.worst_point;
    std::string at = fmt::format("{:.0f} Hz", p.rate_hz);
    if (r.loop == "yaw") {
      at += fmt::format(", J_zz {:.4f} kg m^2", p.inertia);
    } else {
      at += fmt::format(", M_q {:.2f} kg, payload {:.2f} kg", p.vehicle_mass, p.payload_mass);
      if (r.loop != "vertical") {
        if (p.payload_mass > 0.0) at += fmt::format(", L {:.2f} m", p.cable_length);
        at += fmt::format(", J {:.4f} kg m^2", p.inertia);
      }
    }
    at += fmt::format(", T_m {:.0f} ms, state {:.1f} ms", p.rotor_tau * 1e3, p.state_latency * 1e3);
    if (r.loop.starts_with("lateral") && p.payload_mass > 0.0)
      at += fmt::format(", swing {:.1f} ms", p.swing_latency * 1e3);
    at += fmt::format(", command {:.1f} ms", p.command_latency * 1e3);
    s += fmt::format("| {} | {}/{} | {:.3f} | {:.1f} | {} |\n", r.loop, r.growing, r.corners, r.worst.rate,
                     r.worst.frequency, at);
  }
  // A table of growth rates, one column per value (its header `fmt_column` of the value), one row
  // per loop with values (`of` gives a row's; empty: no row).
  const auto grid = [&](const std::string& title, const std::vector<double>& columns, const char* fmt_column,
                        const auto& of) {
    s += "\n" + title + "\n\n| loop |";
    for (const double c : columns) s += " " + fmt::format(fmt::runtime(fmt_column), c) + " |";
    s += "\n|---|";
    for (std::size_t i = 0; i < columns.size(); ++i) s += "---|";
    s += "\n";
    for (const auto& r : rows) {
      const std::vector<double>& values = of(r);
      if (values.empty()) continue;
      s += "| " + r.loop + " |";
      for (const double g : values) s += fmt::format(" {:.3f} |", g);
      s += "\n";
    }
  };
  grid("Worst growth (1/s) by control rate:", rates_hz, "{:.0f} Hz",
       [](const MarginRow& r) -> const std::vector<double>& { return r.worst_by_rate; });
  grid("Lateral loops, worst growth (1/s) by cable length (payload attached):", cables, "{:.2f} m",
       [](const MarginRow& r) -> const std::vector<double>& { return r.worst_by_cable; });
  return s;
}

}  // namespace antiswing::tools
