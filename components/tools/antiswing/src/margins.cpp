#include "antiswing/tools/margins.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <random>
#include <stdexcept>

#include "antiswing/control/attitude_pd.hpp"
#include "antiswing/control/cascade.hpp"
#include "antiswing/control/lqr.hpp"
#include "antiswing/math/rotation.hpp"
#include "antiswing/tools/cmaes.hpp"

namespace antiswing::tools {
namespace {

constexpr double kStep = 1e-6;  // central-difference step, in the unit of each input

/// d(out)/d(in) at the hover point by central differences of `f`.
template <typename F>
double slope(F&& f) {
  return (f(kStep) - f(-kStep)) / (2.0 * kStep);
}

/// Closed loop of a discrete plant (Ad, Bd: one input), u_k = K y_{k - d_i} per measured
/// state (K, d: one entry per plant state; d < 0: not measured), applied `dc` ticks late:
/// the transition matrix over [s_k, s_{k-1} .. s_{k-D}, u_{k-1} .. u_{k-dc}].
Eigen::MatrixXd closed_loop(const Eigen::MatrixXd& Ad, const Eigen::MatrixXd& Bd, const Eigen::RowVectorXd& K,
                            const std::vector<int>& delay, int dc) {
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
  return A;
}

/// The eigenvalue of largest modulus of a closed loop (closed_loop) as a growth rate.
Growth growth_of(const Eigen::MatrixXd& A, double T) {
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

namespace {

/// The lateral plant's state with a payload, [x, a, alpha, x', a', alpha', rotor torque]:
/// its size and the indices read by lateral_push_settling and lateral_swing_share.
constexpr int kLateralStates = 7, kLateralX = 0, kLateralSwing = 2, kLateralSwingRate = 5;

/// The lateral loop of lateral_growth closed (closed_loop); the plant's state as above (without
/// a payload, no alpha and alpha').
Eigen::MatrixXd lateral_loop(const LateralLaw& law, const LoopPoint& p) {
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
  return closed_loop(Ad, Bd, K, d, ticks(p.command_latency, T));
}

}  // namespace

Growth lateral_growth(const LateralLaw& law, const LoopPoint& p) {
  return growth_of(lateral_loop(law, p), 1.0 / p.rate_hz);
}

double lateral_push_settling(const LateralLaw& law, const LoopPoint& p, double peak_deg) {
  if (!(p.payload_mass > 0.0)) throw std::invalid_argument("margins: push settling needs a payload");
  if (!(peak_deg > 2.0)) throw std::invalid_argument("margins: the push's swing peak must exceed 2 deg");
  const Eigen::MatrixXd A = lateral_loop(law, p);
  const double T = 1.0 / p.rate_hz;
  // The push: a swing rate alone, in the newest state and in the delayed copies the law reads.
  Eigen::VectorXd s = Eigen::VectorXd::Zero(A.rows());
  const int copies = 1 + std::max(ticks(p.state_latency, T), ticks(p.swing_latency, T));
  for (int l = 0; l < copies; ++l) s(l * kLateralStates + kLateralSwingRate) = 1.0;
  // Sampled every `stride` ticks (about 10 ms): the step matrix is A^stride.
  const int stride = std::max(1, static_cast<int>(std::lround(0.01 / T)));
  Eigen::MatrixXd As = Eigen::MatrixXd::Identity(A.rows(), A.cols());
  for (int i = 0; i < stride; ++i) As = As * A;
  const double Ts = stride * T;
  const auto n = static_cast<std::size_t>(std::ceil(kPushSettlingHorizon / Ts));
  std::vector<double> swing(n);
  double peak = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    s = As * s;
    swing[k] = std::abs(s(kLateralSwing));
    peak = std::max(peak, swing[k]);
  }
  // Linear: the push that makes the swing peak at peak_deg settles when |alpha| / peak stays
  // below 2 / peak_deg.
  const double threshold = peak * 2.0 / peak_deg;
  double last = 0.0;
  for (std::size_t k = 0; k < n; ++k)
    if (swing[k] > threshold) last = static_cast<double>(k + 1) * Ts;
  return last;
}

double lateral_swing_share(const LateralLaw& law, const LoopPoint& p) {
  if (!(p.payload_mass > 0.0)) return 0.0;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(lateral_loop(law, p), true);
  Eigen::Index worst = 0;
  for (Eigen::Index i = 1; i < es.eigenvalues().size(); ++i)
    if (std::abs(es.eigenvalues()(i)) > std::abs(es.eigenvalues()(worst))) worst = i;
  const Eigen::VectorXcd v = es.eigenvectors().col(worst);  // a copy: eigenvectors() is a temporary
  const double x = std::abs(v(kLateralX)), s = std::abs(v(kLateralSwing)) * p.cable_length;
  return x + s > 0.0 ? s / (x + s) : 0.0;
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
  return growth_of(closed_loop(Ad, Bd, K, {ds, ds, -1}, ticks(p.command_latency, T)), T);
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
  std::array<const LateralLaw*, 2> worst_law{&law.x, &law.y};  // the law at each lateral row's worst corner
  std::array<std::vector<LoopPoint>, 2> cable_worst;           // each lateral row's worst corner per cable
  for (auto& c : cable_worst) c.resize(cables.size());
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
                        const LateralLaw* at = a == 0 ? &laws[ci].x : &laws[ci].y;
                        Growth g = lateral_growth(*at, p);
                        // No payload: the estimate holds wherever the last swing left it, so the
                        // corner is flown with every cable's law (one corner, the worst of them).
                        for (std::size_t cj = 1; mL == 0.0 && cj < laws.size(); ++cj) {
                          const LateralLaw* other = a == 0 ? &laws[cj].x : &laws[cj].y;
                          const Growth gj = lateral_growth(*other, p);
                          if (gj.rate > g.rate) {
                            g = gj;
                            at = other;
                          }
                        }
                        if (g.rate > row.worst.rate) worst_law[static_cast<std::size_t>(a)] = at;
                        note(row, ri, g, p);
                        if (mL > 0.0 && g.rate > row.worst_by_cable[ci]) {
                          row.worst_by_cable[ci] = g.rate;
                          cable_worst[static_cast<std::size_t>(a)][ci] = p;
                        }
                      }
                    }
                  }
                }
              }
  }
  for (std::size_t a = 0; a < 2; ++a) {
    rows[a].worst.swing_share = lateral_swing_share(*worst_law[a], rows[a].worst_point);
    for (std::size_t ci = 0; ci < cables.size(); ++ci)
      rows[a].share_by_cable.push_back(lateral_swing_share(a == 0 ? laws[ci].x : laws[ci].y, cable_worst[a][ci]));
  }
  return rows;
}

control::AntiSwingParams with_lateral_row(const control::AntiSwingParams& p, const LateralRow& row) {
  control::AntiSwingParams q = p;
  q.swing_schedule.cable.clear();
  q.swing_schedule.upsilon_u.clear();
  q.swing_schedule.gamma_u.clear();
  q.swing_schedule.lambda.clear();
  q.swing_schedule.gamma_a.clear();
  for (std::size_t i = 0; i < 2; ++i) {
    q.lambda[i] = row.lambda;
    q.gamma_a[i] = row.gamma_a;
    q.upsilon_u[i] = row.upsilon_u;
    q.gamma_u[i] = row.gamma_u;
  }
  return q;
}

namespace {

/// The search box of one row (CMA-ES works in [0, 1]^4).
constexpr std::array<std::array<double, 2>, 4> kRowBox{{{0.2, 6.0}, {0.2, 8.0}, {-0.2, 0.2}, {0.0, 0.15}}};

LateralRow row_of(const std::vector<double>& u) {
  const auto at = [&](std::size_t i) { return kRowBox[i][0] + (kRowBox[i][1] - kRowBox[i][0]) * u[i]; };
  return {at(0), at(1), at(2), at(3)};
}

std::vector<double> unit_of(const LateralRow& r) {
  const std::array<double, 4> v{r.lambda, r.gamma_a, r.gamma_u, r.upsilon_u};
  std::vector<double> u(4);
  for (std::size_t i = 0; i < 4; ++i)
    u[i] = std::clamp((v[i] - kRowBox[i][0]) / (kRowBox[i][1] - kRowBox[i][0]), 0.0, 1.0);
  return u;
}

/// Uniform in [a, b] from a 64-bit generator, the same on every platform.
double uniform(std::mt19937_64& g, double a, double b) {
  return a + (b - a) * (static_cast<double>(g() >> 11) * (1.0 / 9007199254740992.0));
}

}  // namespace

RowSearchResult search_lateral_row(const control::AntiSwingParams& p, const EnvelopeConfig& tuning,
                                   const EnvelopeConfig& nominal, const EnvelopeConfig& corners,
                                   const sim::VehicleParams& vehicle, const RowSearchOptions& opt) {
  if (!(opt.cable > 0.0 && opt.plants >= 1 && opt.budget >= 1 && opt.kp_min >= 0.0))
    throw std::invalid_argument("schedule-search: cable > 0, plants >= 1, budget >= 1, kp_min >= 0");
  if (tuning.ranges.rates_hz.empty() || nominal.ranges.rates_hz.empty() || corners.ranges.rates_hz.empty())
    throw std::invalid_argument("schedule-search: every envelope needs rates_hz");
  // The plants: drawn from the tuning ranges at this cable (seeded), and the nominal ones.
  std::mt19937_64 g(opt.rng_seed);
  std::vector<LoopPoint> plants, nominals;
  const auto& t = tuning.ranges;
  for (int i = 0; i < opt.plants; ++i) {
    LoopPoint q;
    const auto ri = std::min(static_cast<std::size_t>(uniform(g, 0.0, static_cast<double>(t.rates_hz.size()))),
                             t.rates_hz.size() - 1);
    q.rate_hz = t.rates_hz[ri];
    q.vehicle_mass = vehicle.mass_vehicle * uniform(g, t.vehicle_mass_scale[0], t.vehicle_mass_scale[1]);
    q.payload_mass = uniform(g, std::max(t.payload_mass[0], 1e-3), std::max(t.payload_mass[1], 1e-3));
    q.cable_length = opt.cable;
    q.inertia = vehicle.inertia[1] * uniform(g, t.inertia_scale[0], t.inertia_scale[1]);
    q.rotor_tau = uniform(g, t.rotor_time_constant[0], t.rotor_time_constant[1]);
    q.state_latency = uniform(g, t.imu_latency[0], t.imu_latency[1]);
    q.swing_latency = uniform(g, t.swing_latency[0], t.swing_latency[1]);
    const double extra = std::floor(uniform(g, t.extra_periods[0], t.extra_periods[1] + 1.0 - 1e-9));
    q.command_latency = uniform(g, t.command_latency[0], t.command_latency[1]) + extra / q.rate_hz;
    plants.push_back(q);
  }
  const auto& n = nominal.ranges;
  for (const double rate : n.rates_hz)
    for (const double mL : {n.payload_mass[0], 0.5 * (n.payload_mass[0] + n.payload_mass[1]), n.payload_mass[1]}) {
      LoopPoint q;
      q.rate_hz = rate;
      q.vehicle_mass = vehicle.mass_vehicle * n.vehicle_mass_scale[0];
      q.payload_mass = std::max(mL, 1e-3);
      q.cable_length = opt.cable;
      q.inertia = vehicle.inertia[1] * n.inertia_scale[0];
      q.rotor_tau = n.rotor_time_constant[0];
      q.state_latency = n.imu_latency[0];
      q.swing_latency = n.swing_latency[0];
      q.command_latency = n.command_latency[0] + std::floor(n.extra_periods[0]) / rate;
      nominals.push_back(q);
    }
  // The corners: the corner envelope's ranges at this cable and its lowest rate.
  EnvelopeConfig at_cable = corners;
  at_cable.ranges.cable_length = {opt.cable, opt.cable};
  at_cable.ranges.rates_hz = {*std::min_element(corners.ranges.rates_hz.begin(), corners.ranges.rates_hz.end())};
  MarginOptions one;
  one.cable_points = 1;

  struct Figures {
    double cost, mean, nominal, growth;
  };
  int evaluations = 0;
  const auto figures = [&](const LateralRow& row) {
    ++evaluations;
    const LateralLaw law = linearise(with_lateral_row(p, row)).x;
    Figures f{0.0, 0.0, 0.0, 0.0};
    for (const auto& q : plants)
      f.mean += lateral_push_settling(law, q, opt.peak_deg) / static_cast<double>(plants.size());
    for (const auto& q : nominals) f.nominal = std::max(f.nominal, lateral_push_settling(law, q, opt.peak_deg));
    f.growth = envelope_margins(LinearisedAntiSwing{law, law, {}, {}}, at_cable, vehicle, one).front().worst.rate;
    f.cost = f.mean + 0.5 * f.nominal + 50.0 * std::max(0.0, f.growth + opt.corner_decay) +
             50.0 * std::max(0.0, opt.kp_min - law.kp);
    return f;
  };

  RowSearchResult res;
  {  // the start: the x row the controller itself uses at this cable (its schedule read there)
    control::AntiSwingController at("schedule-search", p);
    if (!p.swing_schedule.cable.empty()) at.assume_cable_length(opt.cable);
    res.start = {at.lambda()(0), at.gamma_a()(0), at.gamma_u()[0], at.upsilon_u()[0]};
  }
  const Figures f0 = figures(res.start);
  res.start_cost = f0.cost;
  res.start_mean_settling = f0.mean;
  res.start_nominal_settling = f0.nominal;
  res.start_corner_growth = f0.growth;
  CmaesOptions co;
  co.budget = opt.budget;
  co.sigma0 = 0.05;
  co.rng_seed = opt.rng_seed;
  const CmaesResult cr =
      cmaes_minimize([&](const std::vector<double>& u) { return figures(row_of(u)).cost; }, unit_of(res.start), co);
  res.best = f0.cost <= cr.best_f ? res.start : row_of(cr.best_x);
  const Figures fb = figures(res.best);
  res.best_cost = fb.cost;
  res.mean_settling = fb.mean;
  res.nominal_settling = fb.nominal;
  res.corner_growth = fb.growth;
  res.evaluations = evaluations;
  return res;
}

std::string margins_table(const std::vector<MarginRow>& rows, const std::vector<double>& rates_hz,
                          const std::vector<double>& cables) {
  std::string s =
      "| loop | corners growing | worst growth (1/s) | at (rad/s) | swing share | worst corner |\n"
      "|---|---|---|---|---|---|\n";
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
    const std::string share = r.loop.starts_with("lateral") ? fmt::format("{:.2f}", r.worst.swing_share) : "-";
    s += fmt::format("| {} | {}/{} | {:.3f} | {:.1f} | {} | {} |\n", r.loop, r.growing, r.corners, r.worst.rate,
                     r.worst.frequency, share, at);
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
  for (const auto& r : rows) {  // the same table: the swing share of each of those modes
    if (r.share_by_cable.empty()) continue;
    s += "| " + r.loop + ", swing share |";
    for (const double v : r.share_by_cable) s += fmt::format(" {:.2f} |", v);
    s += "\n";
  }
  return s;
}

}  // namespace antiswing::tools
